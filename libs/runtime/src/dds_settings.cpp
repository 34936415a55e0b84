// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/dds_settings.hpp"

#include <algorithm>
#include <cstdlib>

namespace duet::rt {

mw::ParticipantOptions participant_options(const config::DdsSettings& d, const std::string& origin) {
  mw::ParticipantOptions o;
  try {
    o.backend = d.backend().empty() ? mw::backend_from_env() : mw::parse_backend(d.backend());
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": dds: " + e.what());
  }
  o.domain = d.domain();
  if (const char* env = std::getenv("DUET_DOMAIN"); env && o.domain == 0) o.domain = std::atoi(env);
  o.interface = d.interface();
  if (const char* env = std::getenv("DUET_INTERFACE"); env && o.interface.empty()) o.interface = env;
  for (const auto& p : d.peers()) o.peers.push_back(p);
  if (const char* env = std::getenv("DUET_PEERS"); env && o.peers.empty()) {  // comma-separated, from `duet launch`
    std::string s = env;
    for (std::size_t at = 0; at <= s.size();) {
      const std::size_t comma = std::min(s.find(',', at), s.size());
      if (comma > at) o.peers.push_back(s.substr(at, comma - at));
      at = comma + 1;
    }
  }
  return o;
}

}  // namespace duet::rt
