// SPDX-License-Identifier: Apache-2.0
#pragma once
// The planner core's whole step on the 17-DOF ASSIST robot, from the four published states (base, torso, two arms,
// produced by their component cores from config/components/assist/): freshness, blocks from the messages, compose,
// CDTS, the task's primitives, the law, limits, commands and status — what the planner process runs per cycle
// between taking its samples and publishing. 1 ms of planner time per call (a running status every 40th, as at
// 1 kHz); the states stand still, so every 5 s of planner time a fresh planner takes over (outside the timing).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "arm_core.hpp"
#include "base_core.hpp"
#include "duet/plan/planner.hpp"
#include "duet/plan/setup.hpp"

namespace duet::bench {

/// `planner_file` and `component_dir` are absolute (or relative to the working directory).
inline void planner_step(benchmark::State& s, const std::string& planner_file, const std::string& component_dir) {
  const plan::PlannerSetup setup = plan::load_planner(planner_file);
  auto planner = std::make_unique<plan::Planner>(setup);
  plan::Inputs in = planner->make_inputs();
  plan::Outputs out = planner->make_outputs();
  const std::string& dir = component_dir;
  components::BaseCore base(components::load_base_config(dir + "base.yaml"), dir + "base.yaml");
  std::vector<std::unique_ptr<components::ArmCore>> arms;
  for (const char* a : {"torso", "arm_left", "arm_right"})
    arms.push_back(std::make_unique<components::ArmCore>(components::load_arm_config(dir + a + ".yaml"), dir + a + ".yaml", dir));
  std::int64_t now = 1000000000;
  base.step(rt::MonoTime(now), rt::WallTime(now));
  mw::KinematicState k = base.state();
  in.offer_state(0, k, "base", now);
  for (std::size_t i = 0; i < arms.size(); ++i) {
    k = *arms[i]->step(rt::MonoTime(now), rt::WallTime(now));
    in.offer_state(i + 1, k, planner->subsystems()[i + 1], now);
  }
  std::int64_t started = now;
  for (auto _ : s) {
    now += 1000000;
    if (now - started > 5000000000) {
      s.PauseTiming();
      planner = std::make_unique<plan::Planner>(setup);
      started = now;
      s.ResumeTiming();
    }
    for (auto& st : in.states) st.received_ns = now;
    in.now_ns = in.stamp_ns = now;
    planner->step(in, out);
    benchmark::DoNotOptimize(out.commands[0].msg.qdot.data());
  }
  if (planner->finished() || !out.commands[3].send) s.SkipWithError("the planner stopped stepping");
}

}  // namespace duet::bench
