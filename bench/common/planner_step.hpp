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

/// The set-up and one step at a time, for the benchmark loop below and for per-call timing (percentiles).
/// `planner_file` and `component_dir` are absolute (or relative to the working directory).
class PlannerStepRig {
 public:
  PlannerStepRig(const std::string& planner_file, const std::string& component_dir)
      : setup_(plan::load_planner(planner_file)), planner_(std::make_unique<plan::Planner>(setup_)),
        in_(planner_->make_inputs()), out_(planner_->make_outputs()) {
    const std::string& dir = component_dir;
    components::BaseCore base(components::load_base_config(dir + "base.yaml"), dir + "base.yaml");
    std::vector<std::unique_ptr<components::ArmCore>> arms;
    for (const char* a : {"torso", "arm_left", "arm_right"})
      arms.push_back(std::make_unique<components::ArmCore>(components::load_arm_config(dir + a + ".yaml"), dir + a + ".yaml", dir));
    base.step(rt::MonoTime(now_), rt::WallTime(now_));
    mw::KinematicState k = base.state();
    in_.offer_state(0, k, "base", now_);
    for (std::size_t i = 0; i < arms.size(); ++i) {
      k = *arms[i]->step(rt::MonoTime(now_), rt::WallTime(now_));
      in_.offer_state(i + 1, k, planner_->subsystems()[i + 1], now_);
    }
    started_ = now_;
  }
  /// 1 ms later: a fresh planner is due (outside any timing) every 5 s of planner time.
  bool renew_due() const { return now_ + 1000000 - started_ > 5000000000; }
  void renew() {
    planner_ = std::make_unique<plan::Planner>(setup_);
    started_ = now_;
  }
  /// One planner cycle, 1 ms after the last.
  void step() {
    now_ += 1000000;
    for (auto& st : in_.states) st.received_ns = now_;
    in_.now_ns = in_.stamp_ns = now_;
    planner_->step(in_, out_);
    benchmark::DoNotOptimize(out_.commands[0].msg.qdot.data());
  }
  bool stepping() const { return !planner_->finished() && out_.commands[3].send; }

 private:
  plan::PlannerSetup setup_;
  std::unique_ptr<plan::Planner> planner_;
  plan::Inputs in_;
  plan::Outputs out_;
  std::int64_t now_{1000000000}, started_{0};
};

inline void planner_step(benchmark::State& s, const std::string& planner_file, const std::string& component_dir) {
  PlannerStepRig rig(planner_file, component_dir);
  for (auto _ : s) {
    if (rig.renew_due()) {
      s.PauseTiming();
      rig.renew();
      s.ResumeTiming();
    }
    rig.step();
  }
  if (!rig.stepping()) s.SkipWithError("the planner stopped stepping");
}

}  // namespace duet::bench
