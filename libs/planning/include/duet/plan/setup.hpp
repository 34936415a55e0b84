// SPDX-License-Identifier: Apache-2.0
#pragma once
// A planner's configuration and its task, loaded and validated once (file and field path in every error), before
// anything runs: a Planner is only ever built from a setup that passed these checks.
#include <cstdint>
#include <string>

#include "duet/config/planner.pb.h"

namespace duet::plan {

struct PlannerSetup {
  config::PlannerConfig planner;  ///< with defaults filled in (instance, rate, staleness, horizons)
  config::Task task;
  std::string origin;  ///< the configuration file, for messages
};

/// The coherence settings of a planner configuration in nanoseconds, defaults applied (docs/coherence.md).
struct CoherencePlan {
  std::string couple;  ///< pair | all | none
  std::int64_t apply_delay_ns{0}, max_skew_ns{0}, max_wait_ns{0};
};
CoherencePlan coherence_plan(const config::PlannerConfig& p);

/// Loads a planner configuration and the task file it names. Throws ConfigError naming file and field.
PlannerSetup load_planner(const std::string& path);

}  // namespace duet::plan
