// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planner process: the DDS shell around duet::plan::Planner — takes the states and frames it subscribes to,
// steps the planner, publishes its commands and status — plus what only a process on a shared domain can check:
// one commander per subsystem, and the health topic.
#include <atomic>

#include "duet/plan/setup.hpp"

namespace duet::components {

/// Runs until the task ends (returns 0 done, 1 failed) or `stop` (returns 0).
int run_planner(const plan::PlannerSetup& s, const std::atomic<bool>& stop);

}  // namespace duet::components
