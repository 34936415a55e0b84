// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <ostream>
#include <string>

namespace duet::cli {

struct PouringDemoOptions {
  std::string deployment;   ///< deployments/mobile_pouring.yaml
  std::string out_dir{"out/mobile_pouring"};
  int domain{-1};           ///< < 0: the deployment's
  std::string backend;      ///< empty: the deployment's
  double timeout_s{300};
};

/// Runs the deployment to the planner's verdict; returns 0 when the task completed.
int mobile_pouring_demo(const PouringDemoOptions& o, std::ostream& out);

}  // namespace duet::cli
