// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/dds_settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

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
  if (!d.security().empty()) {
    const std::filesystem::path p = d.security();
    o.security_enclave = p.is_absolute() ? p.string() : (std::filesystem::absolute(origin).parent_path() / p).lexically_normal().string();
  } else if (const char* env = std::getenv("DUET_SECURITY"); env && *env) {  // from `duet launch` of a secure deployment
    o.security_enclave = env;
  }
  return o;
}

}  // namespace duet::rt
