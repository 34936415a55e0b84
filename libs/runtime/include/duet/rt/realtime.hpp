// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `realtime:` section of a component or planner file (config::RealtimeSettings), applied by the process to
// itself at start — before its DDS participant exists, so that the vendor's threads inherit the policy and the
// affinity: scheduling policy and priority (SCHED_FIFO/SCHED_RR), CPU affinity, mlockall, a pre-faulted stack.
// Each setting the system refuses (no permission, no such CPU) is reported as one line naming it; with
// `required: true` the first refusal is a ConfigError instead. As ros2_control's controller manager does for its
// update thread, but per component and from its file.
#include <string>
#include <vector>

#include "duet/config/components.pb.h"

namespace duet::rt {

/// Checks the section's values (policy name, priority range, CPU numbers, stack size): ConfigError naming
/// `origin` and the field. Nothing is applied.
void check_realtime(const config::RealtimeSettings& s, const std::string& origin);

/// What was applied ("SCHED_FIFO priority 50, CPUs 1, memory locked") and what was refused, one line each.
struct RealtimeReport {
  std::string applied;
  std::vector<std::string> refused;
};

/// Applies the section to the calling process (all its threads created from now on). Throws ConfigError on a
/// refusal when `required`.
RealtimeReport apply_realtime(const config::RealtimeSettings& s, const std::string& origin);

/// Checks, applies and logs as `me` (one info line, one warning per refusal). For a component's main().
void apply_realtime_logged(const config::RealtimeSettings& s, const std::string& origin, const std::string& me);

}  // namespace duet::rt
