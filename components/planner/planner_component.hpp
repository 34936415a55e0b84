// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planner (issue #5, first cut): composes whatever subsystems its configuration names — only from the x_i
// and J_i they publish and the fixed mounts between them (corollary 4.1) — into each arm's whole-body pose and
// Jacobian and, with two arms, the cooperative variables (definition 4.1); runs a task's phases with the
// primitives of table 2, augmented in a level and prioritized across levels; and publishes one
// JointVelocityCommand per subsystem and a TaskStatus. Any needed state older than a few periods → all commands
// zero and the status names the stale subsystem; the task resumes by itself when the state is fresh again.
#include <atomic>
#include <string>

#include "duet/config/planner.pb.h"

namespace duet::components {

/// Loads a planner configuration and its task file. Throws ConfigError naming file and field.
struct PlannerSetup {
  config::PlannerConfig planner;
  config::Task task;
  std::string origin;
};
PlannerSetup load_planner(const std::string& path);

/// Runs until the task ends (returns 0 done, 1 failed) or `stop` (returns 0).
int run_planner(const PlannerSetup& s, const std::atomic<bool>& stop);

}  // namespace duet::components
