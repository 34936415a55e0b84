// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet deploy render`: per host, one systemd unit per component (Restart=, After=/Requires= on its
// dependencies, an environment file, PartOf a target that groups the host's units) and a compose file (host
// networking) using the image built from docker/Dockerfile.
#include <string>
#include <vector>

#include "duet/launch/deployment.hpp"

namespace duet::launch {

struct RenderOptions {
  std::string out_dir;
  std::string bin_dir{"/usr/local/bin"};  ///< where the executables are installed on the robot's machines
  std::string root{"/opt/duet"};          ///< where the checkout's config/ and deployments/ are copied
  std::string image{"duet:latest"};
};

/// Writes <out>/<host>/{duet-<deployment>-<instance>.service, duet-<deployment>.target, env/<instance>.env,
/// compose.yaml, containers.sh}; returns the files written. Config paths are rewritten relative to `root` (the parent of the
/// deployments/ folder maps to root).
std::vector<std::string> render(const ResolvedDeployment& d, const RenderOptions& o);

}  // namespace duet::launch
