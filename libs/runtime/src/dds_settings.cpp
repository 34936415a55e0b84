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
  // The file first, then the environment (`duet launch` passes the deployment's settings there).
  o.domain = d.domain();
  o.interface = d.interface();
  for (const auto& p : d.peers()) o.peers.push_back(p);
  if (!d.security().empty()) {
    const std::filesystem::path p = d.security();
    o.security_enclave = p.is_absolute() ? p.string() : (std::filesystem::absolute(origin).parent_path() / p).lexically_normal().string();
  }
  try {
    mw::fill_from_environment(o);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": dds: " + e.what());
  }
  return o;
}

}  // namespace duet::rt
