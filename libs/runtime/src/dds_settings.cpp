// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/dds_settings.hpp"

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
  for (const auto& p : d.peers()) o.peers.push_back(p);
  return o;
}

}  // namespace duet::rt
