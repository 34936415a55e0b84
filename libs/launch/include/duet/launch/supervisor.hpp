// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet launch`: runs one host's components (or all of them) as child processes, in dependency order (a
// component counts as up when its health topic publishes), prefixes their output with the instance name,
// restarts crashed ones per their policy with exponential backoff, stops everything in reverse order on
// SIGINT/SIGTERM, and fails (exit 1, with the reason) when a required component fails for good.
#include <atomic>
#include <iosfwd>
#include <string>

#include "duet/launch/deployment.hpp"

namespace duet::launch {

struct SupervisorOptions {
  std::string host;            ///< empty with all_hosts
  bool all_hosts{false};
  double duration_s{-1};       ///< stop everything after this long (tests, demos); < 0 = until a signal
  std::string bin_dir;         ///< where the component executables are; empty = beside/under the duet binary
  double up_timeout_s{30};     ///< how long a component may take to publish its first health sample
  int max_restarts{5};         ///< a component restarted more often has failed for good
  /// Stop everything when the planner's process ends and return its verdict (0 task done, 1 failed).
  bool until_task_done{false};
};

/// Returns the process exit status (0 stopped normally, 1 a required component failed for good).
int supervise(const ResolvedDeployment& d, const SupervisorOptions& o, const std::atomic<bool>& stop, std::ostream& out);

/// Path of a component executable: bin_dir/exe if given, else beside this binary, else the build tree
/// (<duet>/../../components/<dir>/<exe>), else the bare name (PATH).
std::string find_executable(const std::string& exe, const std::string& bin_dir);

}  // namespace duet::launch
