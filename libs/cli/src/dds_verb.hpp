// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the DDS-facing verbs (record, replay, view) share: stop on SIGINT/SIGTERM, numbers from flags, the DDS flags
// (--backend/--domain/--interface/--peer, defaults from DUET_DDS/DUET_DOMAIN) and the exit status of a verb (2 for
// bad input, 1 for a runtime failure). Internal to libs/cli.
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <functional>
#include <ostream>
#include <string>

#include "duet/error.hpp"
#include "duet/mw/participant.hpp"

namespace duet::cli::detail {

inline std::atomic<bool> g_stop{false};

inline void install_signals() {
  g_stop = false;
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
}

inline double number(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return d;
  } catch (const std::exception&) {
  }
  throw ConfigError(flag + ": expected a number, got '" + v + "'");
}

// The environment (DUET_DDS, DUET_DOMAIN, DUET_INTERFACE, DUET_PEERS, DUET_SECURITY), then the verb's flags.
inline mw::ParticipantOptions dds_defaults() { return mw::options_from_environment(); }

// --backend/--domain/--interface/--peer/--identity; true when `a` was one of them. --identity is an enclave directory
// of a keystore (`duet keys issue` writes KEYSTORE/enclaves/<deployment>/{recorder,view,...}) for a secure domain.
inline bool dds_flag(const std::string& a, const std::string& v, mw::ParticipantOptions& p) {
  if (a == "--backend") p.backend = mw::parse_backend(v);
  else if (a == "--domain") p.domain = static_cast<int>(number(a, v));
  else if (a == "--interface") p.interface = v;
  else if (a == "--peer") p.peers.push_back(v);
  else if (a == "--identity") p.security_enclave = v;
  else return false;
  return true;
}

inline int guarded(std::ostream& err, const char* verb, const std::function<int()>& f) {
  try {
    return f();
  } catch (const ConfigError& e) {
    err << "duet " << verb << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet " << verb << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::cli::detail
