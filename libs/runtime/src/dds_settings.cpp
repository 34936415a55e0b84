// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/dds_settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "duet/cfg/file_paths.hpp"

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
  // The enclave by the one rule for files named in files, made absolute: the security plugins take it as a file: URI.
  if (!d.security().empty())
    o.security_enclave = std::filesystem::absolute(cfg::path_beside(origin, d.security())).lexically_normal().string();
  try {
    mw::fill_from_environment(o);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": dds: " + e.what());
  }
  return o;
}

}  // namespace duet::rt
