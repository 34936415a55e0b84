// SPDX-License-Identifier: Apache-2.0
#pragma once
// A test plant for driving Planner::step without DDS: LWR 4 chains that integrate the commanded velocities
// exactly and report KinematicStates, and planner files written to a temporary folder.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "duet/kin/robot_description.hpp"
#include "duet/plan/planner.hpp"
#include "duet/testing/paths.hpp"

namespace duet::plan::testing {

struct Arm {
  std::string name;
  kin::SerialChain chain;
  VectorXq q, qdot;
  std::uint64_t applied{0};       ///< the cycle of the command in force (KinematicState::applied_cycle)
  std::int64_t stamp_offset{0};   ///< measured this much after the step's instant (a late process)
  bool frozen{false};             ///< receives no commands (a lost or late command stream)
  std::vector<std::pair<std::string, int>> frames;  ///< (name, link) published as KinematicState::frames
  Arm(std::string n, const std::vector<double>& q0)
      : name(std::move(n)), chain(kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"))) {
    q = VectorXq::Map(q0.data(), static_cast<int>(q0.size()));
    qdot = VectorXq::Zero(q.size());
  }
  mw::KinematicState state(std::int64_t stamp) const {
    mw::KinematicState s;
    const int n = chain.dof();
    dq::DualQuaternion x;
    Jacobian8 J;
    chain.fkm_and_jacobian(q, x, J);
    s.header.stamp_ns = stamp + stamp_offset;
    s.applied_cycle = applied;
    s.subsystem = name;
    s.pose = mw::DualQuaternion::from(x);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < n; ++c) s.jacobian.push_back(J(r, c));
    s.q.assign(q.data(), q.data() + n);
    s.qdot.assign(qdot.data(), qdot.data() + n);
    const VectorXq lo = chain.lower_limits(), hi = chain.upper_limits(), v = chain.velocity_limits();  // by value
    s.lower_limits.assign(lo.data(), lo.data() + n);
    s.upper_limits.assign(hi.data(), hi.data() + n);
    s.velocity_limits.assign(v.data(), v.data() + n);
    for (const auto& [frame, link] : frames) {
      mw::KinematicFrame f;
      f.name = frame;
      f.pose = mw::DualQuaternion::from(chain.fkm(q, link));
      const Jacobian8 Jf = chain.pose_jacobian(q, link);
      for (int r = 0; r < 8; ++r)
        for (int c = 0; c < n; ++c) f.jacobian.push_back(Jf(r, c));
      s.frames.push_back(std::move(f));
    }
    return s;
  }
  void apply(const CommandOutput& c, double dt) {
    if (c.send && !frozen) {
      qdot = VectorXq::Map(c.msg.qdot.data(), static_cast<int>(c.msg.qdot.size()));
      applied = c.msg.cycle;
    }
    q += qdot * dt;
  }
};

/// Writes `planner` and `task` as planner.yaml / task.yaml in a fresh folder and loads them.
inline PlannerSetup write_setup(const std::string& planner, const std::string& task) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("duet_plan_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  std::ofstream((dir / "planner.yaml").string()) << planner << "task: task.yaml\n";
  std::ofstream((dir / "task.yaml").string()) << task;
  return load_planner((dir / "planner.yaml").string());
}

/// Steps a planner over arms on simulated time: each step delivers every arm's state (unless `deliver` says no),
/// steps, applies the commands. Collects what a subscriber would see.
struct Rig {
  Planner planner;
  std::vector<Arm> arms;
  Inputs in;
  Outputs out;
  std::int64_t now{1000000000};  // not 0: a clock's origin is arbitrary
  std::int64_t period;
  std::vector<mw::TaskStatus> statuses;
  std::vector<std::string> log;
  std::vector<std::uint64_t> command_seqs;  // Header.seq of the first subsystem's commands, as sent
  Rig(PlannerSetup s, std::vector<Arm> a)
      : planner(std::move(s)), arms(std::move(a)), in(planner.make_inputs()), out(planner.make_outputs()),
        period(static_cast<std::int64_t>(1e9 / planner.setup().planner.rate_hz())) {}
  void step(bool deliver = true) {
    now += period;
    if (deliver)
      for (std::size_t i = 0; i < arms.size(); ++i) {
        mw::KinematicState s = arms[i].state(now);
        in.offer_state(i, s, arms[i].name, now);
      }
    in.now_ns = now;
    in.stamp_ns = now;
    planner.step(in, out);
    for (std::size_t i = 0; i < arms.size(); ++i) arms[i].apply(out.commands[i], 1e-9 * static_cast<double>(period));
    if (out.status_due) statuses.push_back(out.status);
    if (out.commands[0].send) command_seqs.push_back(out.commands[0].msg.header.seq);
    for (std::size_t l = 0; l < out.log_count; ++l) log.push_back(out.log[l].text);
  }
  /// Steps until the task ends or `seconds` of simulated time pass; returns the verdict.
  Verdict run(double seconds) {
    for (std::int64_t end = now + static_cast<std::int64_t>(seconds * 1e9); now < end && !planner.finished();) step();
    return planner.verdict();
  }
  bool logged(const std::string& part) const {
    for (const auto& l : log) if (l.find(part) != std::string::npos) return true;
    return false;
  }
};

inline const std::vector<double> kQ0{0.1, 0.6, 0.0, -1.2, 0.2, 0.8, 0.1};
inline const std::vector<double> kQTarget{-0.6, 0.9, 0.4, -0.6, -0.5, 1.1, -0.7};

inline std::string pose_yaml(const dq::DualQuaternion& x) {
  std::string s = "[";
  char b[32];
  for (int i = 0; i < 8; ++i) {
    std::snprintf(b, sizeof b, "%.17g", x.vec8()[i]);
    s += (i ? ", " : "") + std::string(b);
  }
  return s + "]";
}

}  // namespace duet::plan::testing
