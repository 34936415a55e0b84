// SPDX-License-Identifier: Apache-2.0
#pragma once
// duet sim: every component of a deployment (all hosts) in one process, on simulated time, in lockstep (issue
// #12). Each tick advances the clock by the fastest component's period; each component whose period is due runs,
// in the deployment's dependency order, through the same core its process wraps (ArmCore, BaseCore, HumanCore,
// plan::Planner); what it publishes reaches its subscribers after a transport delay (default one tick). No
// threads, no wall clock, seeded drivers: the same deployment and seed give bit-identical outputs.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "duet/launch/deployment.hpp"

namespace duet::lockstep {

/// A task event raised at a simulated time (`duet sim --event T:NAME`), as `duet task event NAME` raises it over DDS.
struct TimedEvent {
  double t_s{0};        ///< simulated seconds from the start
  std::string name;     ///< [A-Za-z0-9_]{1,64}, as a TaskEvent's
  std::string planner;  ///< the planner instance it is for; empty: every planner of the deployment
};
/// Parses "T:NAME" or "T:PLANNER/NAME" (T in 0..86400 s). Throws ConfigError naming `option` and the value.
TimedEvent parse_timed_event(const std::string& option, const std::string& value);

struct SimOptions {
  bool until_task_done{false};  ///< exit 0 only when every planner completed its task
  double duration_s{600};       ///< simulated seconds at most
  std::string out_dir;          ///< the TaskStatus stream of each planner as <out_dir>/<instance>_status.csv
  std::string record;           ///< every topic as an MCAP recording (readable by duet bag / replay / Foxglove)
  bool has_seed{false};
  std::uint32_t seed{0};        ///< added to every simulated driver's seed (noise, drops)
  int delay_ticks{1};           ///< transport delay between a publish and its delivery, in ticks (0..1000)
  bool realtime{false};         ///< pace to the wall clock and also publish on DDS
  std::vector<TimedEvent> events;  ///< raised at their times (and recorded on the planner's event topic)
};

struct SimResult {
  int exit_code{0};        ///< 0 like `duet launch --until-task-done` on success, 1 on a failed task or timeout
  double simulated_s{0}, wall_s{0};
  std::uint64_t ticks{0};
};

/// Runs the deployment. Progress lines (each component's log on simulated time, the verdict) go to `out`.
/// Throws ConfigError for a deployment, component or option it cannot simulate (naming file and field).
SimResult run_simulation(const launch::ResolvedDeployment& d, const SimOptions& o, std::ostream& out);

/// `duet sim DEPLOYMENT [--until-task-done] [--duration S] [--out DIR] [--record FILE.mcap] [--seed N]
/// [--delay-ticks K] [--realtime] [--event T:NAME]... [--domain D] [--backend B]`.
int sim_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace duet::lockstep
