// SPDX-License-Identifier: Apache-2.0
// Planner::step driven directly on simulated time (no DDS): completion, every reference kind, limits, the
// staleness and rejection rules, timeouts, timed phases, the status cadence, determinism, and the thesis's broom
// (examples 3.4-3.5) as a unit test.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/dq/decompositional.hpp"
#include "duet/error.hpp"
#include "duet/mw/introspection.hpp"
#include "plant.hpp"

namespace duet::plan {
namespace {

using testing::Arm;
using testing::Rig;
using testing::kQ0;
using testing::kQTarget;
using testing::pose_yaml;
using testing::write_setup;

const char* kOneArm = "robot_name: t\nsubsystems:\n  - {instance: arm}\nrate_hz: 500\n";

dq::DualQuaternion pose_at(const std::vector<double>& q) {
  Arm a("arm", q);
  dq::DualQuaternion x;
  Jacobian8 J;
  a.chain.fkm_and_jacobian(a.q, x, J);
  return x;
}

std::string setpoint_task(const std::string& extra = "timeout_s: 40") {
  return "name: t\nphases:\n  - name: reach\n    levels:\n      - primitives:\n          - {variable: arm, target: " +
         pose_yaml(pose_at(kQTarget)) + ", gain: 3}\n    tolerance: 2.0e-3\n    " + extra + "\n";
}

double error_to(const Arm& a, const dq::DualQuaternion& xd) {
  dq::DualQuaternion x;
  Jacobian8 J;
  a.chain.fkm_and_jacobian(a.q, x, J);
  return (x.vec8() - xd.vec8()).norm();
}

TEST(Planner, ReachesASetPointAndSaysDone_Example3_2) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  ASSERT_EQ(r.run(40), Verdict::kDone);
  EXPECT_LT(error_to(r.arms[0], pose_at(kQTarget)), 2.1e-3);
  ASSERT_FALSE(r.statuses.empty());
  EXPECT_EQ(r.statuses.back().state, "done");
  EXPECT_EQ(r.statuses.back().reason, "all phases complete");
  EXPECT_TRUE(r.logged("phase 'reach' done"));
  EXPECT_TRUE(r.logged("phase 1/1 'reach'"));
  // The final commands are zero (the safe stop), numbered after the last moving one.
  EXPECT_TRUE(r.out.commands[0].send);
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  // One command per step, numbered without gaps (the last moving one is replaced by the stop, not followed).
  ASSERT_GT(r.command_seqs.size(), 100u);
  for (std::size_t i = 0; i < r.command_seqs.size(); ++i) ASSERT_EQ(r.command_seqs[i], i + 1) << i;
  // Stopping outside a step numbers on.
  r.planner.zero(r.now, r.out);
  EXPECT_EQ(r.out.commands[0].msg.header.seq, r.command_seqs.back() + 1);
}

TEST(Planner, RunningStatusComesAt25HzOfTheClockWhateverTheRate) {
  for (const char* rate : {"rate_hz: 100\n", "rate_hz: 1000\n"}) {
    Rig r(write_setup(std::string("robot_name: t\nsubsystems:\n  - {instance: arm}\n") + rate, setpoint_task()), {Arm("arm", kQ0)});
    const std::int64_t start = r.now;
    while (r.now - start < 1000000000) r.step();
    std::size_t running = 0;
    for (const auto& s : r.statuses) running += s.state == "running";
    EXPECT_NEAR(static_cast<double>(running), 25.0, 1.0) << rate;
    for (std::size_t i = 1; i < r.statuses.size(); ++i) EXPECT_EQ(r.statuses[i].header.seq, r.statuses[i - 1].header.seq + 1);
  }
}

TEST(Planner, VelocityLimitsBoundEveryCommand) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  const VectorXq vmax = r.arms[0].chain.velocity_limits();
  double peak_ratio = 0;
  for (int i = 0; i < 500 && !r.planner.finished(); ++i) {
    r.step();
    for (int j = 0; j < vmax.size(); ++j)
      peak_ratio = std::max(peak_ratio, std::abs(r.out.commands[0].msg.qdot[static_cast<std::size_t>(j)]) / vmax[j]);
  }
  EXPECT_LE(peak_ratio, 1.0 + 1e-9);
  EXPECT_GT(peak_ratio, 0.0);
}

TEST(Planner, AJointNeverCrossesItsPositionLimit) {
  // A target beyond joint 4's upper limit: the joint stops at it (within one horizon's step), the task times out.
  Arm probe("arm", kQ0);
  std::vector<double> beyond = kQ0;
  beyond[3] = probe.chain.upper_limits()[3] + 0.3;
  const std::string task = "name: t\nphases:\n  - name: reach\n    levels:\n      - primitives:\n          - {variable: arm, target: " +
                           pose_yaml(pose_at(beyond)) + ", gain: 3}\n    timeout_s: 4\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  EXPECT_EQ(r.run(10), Verdict::kFailed);
  EXPECT_LE(r.arms[0].q[3], probe.chain.upper_limits()[3] + 1e-9);
  EXPECT_EQ(r.statuses.back().state, "failed");
  EXPECT_NE(r.statuses.back().reason.find("timed out after 4"), std::string::npos) << r.statuses.back().reason;
}

// `law: qp` in a task file: where no limit binds it commands what the prioritized law commands (within 1e-6), step for
// step, and the task completes the same way.
TEST(Planner, LawQpCommandsWhatThePrioritizedLawDoesWhereNoLimitBinds) {
  const std::string task = "name: t\nphases:\n  - name: reach\n    levels:\n      - primitives:\n          - {variable: arm, target: " +
                           pose_yaml(pose_at(kQTarget)) + ", gain: 0.5}\n    tolerance: 2.0e-3\n    timeout_s: 40\n";
  Rig prioritized(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  Rig qp(write_setup(kOneArm, task + "    law: qp\n"), {Arm("arm", kQ0)});
  double worst = 0;
  int steps = 0;
  while (!prioritized.planner.finished() && steps < 20000) {
    prioritized.step();
    qp.step();
    ++steps;
    const auto& a = prioritized.out.commands[0].msg.qdot;
    const auto& b = qp.out.commands[0].msg.qdot;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, std::abs(a[j] - b[j]));
  }
  EXPECT_LT(worst, 1e-6) << "over " << steps << " steps";
  EXPECT_TRUE(qp.planner.finished());
  EXPECT_EQ(qp.statuses.back().state, "done");
  std::printf("law: qp vs prioritized, %d steps of a set-point task: largest command difference %.2e rad/s\n", steps, worst);
}

TEST(Planner, LawQpNeverCrossesAPositionLimitAndHoldsTheVelocityLimits) {
  Arm probe("arm", kQ0);
  std::vector<double> beyond = kQ0;
  beyond[3] = probe.chain.upper_limits()[3] + 0.3;
  const std::string task = "name: t\nphases:\n  - name: reach\n    levels:\n      - primitives:\n          - {variable: arm, target: " +
                           pose_yaml(pose_at(beyond)) + ", gain: 3}\n    timeout_s: 4\n    law: qp\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  const VectorXq vmax = probe.chain.velocity_limits();
  double peak_ratio = 0, closest = 1e9;
  while (!r.planner.finished()) {
    r.step();
    for (int j = 0; j < vmax.size(); ++j)
      peak_ratio = std::max(peak_ratio, std::abs(r.out.commands[0].msg.qdot[static_cast<std::size_t>(j)]) / vmax[j]);
    ASSERT_LE(r.arms[0].q[3], probe.chain.upper_limits()[3] + 1e-9);
    closest = std::min(closest, probe.chain.upper_limits()[3] - r.arms[0].q[3]);
  }
  EXPECT_LE(peak_ratio, 1.0 + 1e-9);
  EXPECT_EQ(r.statuses.back().state, "failed");  // the target is out of reach: the timeout says so
  std::printf("law: qp, a target beyond joint 4's limit: closest %.3f rad to it, peak |q̇|/q̇_max %.3f\n", closest, peak_ratio);
}

TEST(PlannerSetup, ALawOtherThanPrioritizedOrQpIsRefused) {
  const std::string task = setpoint_task("law: hqp");
  EXPECT_THROW(
      {
        try {
          write_setup(kOneArm, task);
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find(".law: 'hqp', expected prioritized or qp"), std::string::npos) << e.what();
          throw;
        }
      },
      ConfigError);
}

TEST(Planner, AMissingStateZeroesEveryCommandAndNamesTheSubsystemThenResumes) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  for (int i = 0; i < 50; ++i) r.step();
  ASSERT_EQ(r.statuses.back().state, "running") << r.statuses.back().reason;
  // 500 Hz, stale after 3 periods + 2 ms = 8 ms: the fourth silent step is still fresh, the fifth is stale.
  for (int i = 0; i < 4; ++i) {
    r.step(false);
    EXPECT_FALSE(r.out.status_due && r.out.status.state == "stale") << i;
  }
  r.step(false);
  ASSERT_TRUE(r.out.status_due);
  EXPECT_EQ(r.out.status.state, "stale");
  EXPECT_EQ(r.out.status.reason, "state of 'arm' is missing or older than 3.000000 periods: all commands zero");
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  EXPECT_TRUE(r.logged("stale: state of 'arm'"));
  const std::size_t lines = r.log.size();
  for (int i = 0; i < 100; ++i) r.step(false);  // a long stale spell logs once
  EXPECT_EQ(r.log.size(), lines);
  r.step();
  EXPECT_TRUE(r.logged("states fresh again: resuming phase 1"));
  EXPECT_EQ(r.run(40), Verdict::kDone);
}

TEST(Planner, StaleTimeDoesNotCountTowardsTheTimeout) {
  Rig r(write_setup(kOneArm, setpoint_task("timeout_s: 1")), {Arm("arm", kQ0)});
  r.step();
  for (int i = 0; i < 1500; ++i) r.step(false);  // 3 s without states
  EXPECT_EQ(r.planner.verdict(), plan::Verdict::kRunning);
  for (int i = 0; i < 400; ++i) r.step();  // 0.8 s moving: still within the 1 s of phase time
  EXPECT_EQ(r.planner.verdict(), plan::Verdict::kRunning) << r.statuses.back().reason;
  r.run(1);
  EXPECT_EQ(r.planner.verdict(), plan::Verdict::kFailed);
}

TEST(Planner, ARejectedStateIsNamedCountedAndStopsTheRobot) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  for (int i = 0; i < 10; ++i) r.step();
  mw::KinematicState bad = r.arms[0].state(r.now);
  bad.jacobian.resize(13);
  r.in.offer_state(0, bad, "arm", r.now);
  r.in.now_ns = r.now += r.period;
  r.planner.step(r.in, r.out);
  ASSERT_TRUE(r.out.status_due);
  EXPECT_EQ(r.out.status.state, "stale");
  EXPECT_NE(r.out.status.reason.find("state of 'arm' rejected: jacobian"), std::string::npos) << r.out.status.reason;
  EXPECT_NE(r.out.status.reason.find("(1 rejected so far)"), std::string::npos) << r.out.status.reason;
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  // A state of another subsystem's name is rejected too; NaN in the pose as well.
  mw::KinematicState other = r.arms[0].state(r.now);
  other.subsystem = "arm_right";
  r.in.offer_state(0, other, "arm", r.now);
  mw::KinematicState nan = r.arms[0].state(r.now);
  nan.pose.w = std::nan("");
  r.in.offer_state(0, nan, "arm", r.now);
  EXPECT_EQ(r.in.states[0].rejected, 3u);
  r.step();
  EXPECT_EQ(r.out.status_due ? r.out.status.state : "running", "running");
}

TEST(Planner, ASubsystemInFaultStopsTheRobotWithItsReasonAndTheTaskResumesWhenItRecovers) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  for (int i = 0; i < 20; ++i) r.step();
  mw::ComponentHealth h;
  h.instance = "arm";
  h.kind = "arm";
  h.state = "fault";
  h.last_error = "FRI quality BAD";
  r.in.offer_health(0, h);
  r.step();  // the state is still fresh: the fault alone stops it
  ASSERT_TRUE(r.out.status_due);
  EXPECT_EQ(r.out.status.state, "stale");
  EXPECT_EQ(r.out.status.reason, "'arm' reports a fault (FRI quality BAD): all commands zero");
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  h.last_error = "FRI power off";  // a new reason is shown
  r.in.offer_health(0, h);
  r.step();
  EXPECT_EQ(r.out.status.reason, "'arm' reports a fault (FRI power off): all commands zero");
  h.state = "bogus";  // a malformed report changes nothing
  r.in.offer_health(0, h);
  EXPECT_TRUE(r.in.states[0].fault);
  h.state = "active";
  h.last_error.clear();
  r.in.offer_health(0, h);
  EXPECT_FALSE(r.in.states[0].fault);
  EXPECT_EQ(r.run(40), Verdict::kDone);
  EXPECT_TRUE(r.logged("stale: 'arm' reports a fault (FRI quality BAD)"));
  EXPECT_TRUE(r.logged("states fresh again"));
}

TEST(Planner, TwoWritersOfOneStateTopicStopTheRobot) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  r.step();
  r.in.states[0].live_writers = 2;
  r.step();
  ASSERT_TRUE(r.out.status_due);
  EXPECT_EQ(r.out.status.reason.rfind("2 live writers publish the state of 'arm'", 0), 0u) << r.out.status.reason;
}

TEST(Planner, AFailureFoundOutsideEndsTheTask) {
  Rig r(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  r.step();
  r.planner.fail("another commander writes duet/t/arm/command", r.now, r.out);
  EXPECT_EQ(r.planner.verdict(), plan::Verdict::kFailed);
  EXPECT_EQ(r.out.status.state, "failed");
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  r.step();
  EXPECT_FALSE(r.out.status_due);
  EXPECT_FALSE(r.out.commands[0].send);
}

TEST(Planner, HoldKeepsAndMotionMovesFromThePoseAtPhaseStart) {
  const std::string task =
      "name: t\nphases:\n  - name: hold\n    levels:\n      - primitives:\n          - {variable: arm, hold: true, gain: 5}\n"
      "    duration_s: 0.5\n  - name: up\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, motion: "
      "[1, 0, 0, 0, 0, 0, 0, 0.05], gain: 5}\n    tolerance: 1.0e-3\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  const dq::DualQuaternion x0 = pose_at(kQ0);
  for (int i = 0; i < 200; ++i) r.step();
  EXPECT_LT(error_to(r.arms[0], x0), 1e-9);  // hold from rest: nothing moves
  ASSERT_EQ(r.run(30), Verdict::kDone);
  EXPECT_TRUE(r.logged("phase 'hold' done in 0.5"));
  dq::DualQuaternion x;
  Jacobian8 J;
  r.arms[0].chain.fkm_and_jacobian(r.arms[0].q, x, J);
  const Vector3d moved = dq::translation(x).vec3() - dq::translation(x0).vec3();
  EXPECT_NEAR(moved.z(), 0.1, 2e-3);  // motion [1,0,0,0, 0,0,0,0.05] is a 0.1 m translation along z
  EXPECT_NEAR(moved.x(), 0.0, 2e-3);
}

TEST(Planner, HoldJointsAndMoveRemoveColumns) {
  const std::string planner = "robot_name: t\nsubsystems:\n  - {instance: left}\n  - {instance: right, mount: [1, 0, 0, 0, 0, 0, 0.2, 0]}\nrate_hz: 500\n";
  const std::string task = "name: t\nphases:\n  - name: p\n    levels:\n      - primitives:\n          - {variable: left, target: " +
                           pose_yaml(pose_at(kQTarget)) + ", gain: 3}\n    move: [left]\n    hold_joints: [left:0]\n    timeout_s: 2\n";
  Rig r(write_setup(planner, task), {Arm("left", kQ0), Arm("right", kQ0)});
  for (int i = 0; i < 100; ++i) r.step();
  EXPECT_EQ(r.arms[0].q[0], kQ0[0]);
  EXPECT_NE(r.arms[0].q[1], kQ0[1]);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(r.arms[1].q[j], kQ0[static_cast<std::size_t>(j)]);
}

TEST(Planner, HoldingAJointTheSubsystemLacksFailsWithTheReason) {
  const std::string task = "name: t\nphases:\n  - name: p\n    levels:\n      - primitives:\n          - {variable: arm, hold: true}\n"
                           "    hold_joints: [arm:9]\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  r.step();
  EXPECT_EQ(r.planner.verdict(), plan::Verdict::kFailed);
  EXPECT_EQ(r.out.status.reason, "phase 'p': hold_joints arm:9 (the subsystem has 7 joints)");
}

TEST(Planner, AFrameReferenceFollowsTheTrackerAndGoesStaleWithoutIt) {
  const std::string task = "name: t\nphases:\n  - name: follow\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, "
                           "from: {instance: human}, gain: 5}\n    tolerance: 1.0e-3\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  ASSERT_EQ(r.planner.frame_sources(), std::vector<std::string>{"human"});
  r.step();
  EXPECT_EQ(r.out.status.reason, "frame of 'human' is missing or older than 0.500000 s: all commands zero");
  const dq::DualQuaternion goal = pose_at(kQTarget);
  mw::HumanState h;
  h.hand = mw::DualQuaternion::from(goal);
  for (int i = 0; i < 15000 && !r.planner.finished(); ++i) {  // a tracker at the planner's rate
    mw::HumanState copy = h;
    copy.header.stamp_ns = r.now;
    r.in.offer_frame(0, copy, r.now);
    r.step();
  }
  ASSERT_EQ(r.planner.verdict(), plan::Verdict::kDone) << r.statuses.back().reason;
  dq::DualQuaternion x;
  Jacobian8 J;
  r.arms[0].chain.fkm_and_jacobian(r.arms[0].q, x, J);
  EXPECT_LT((dq::translation(x).vec3() - dq::translation(goal).vec3()).norm(), 2e-3);
}

TEST(Planner, AFramePartTheTrackerLacksIsNamed) {
  const std::string task = "name: t\nphases:\n  - name: follow\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, "
                           "from: {instance: human, part: wrist}, gain: 5}\n";
  Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  mw::HumanState h;
  h.hand = mw::DualQuaternion::from(pose_at(kQ0));
  r.in.offer_frame(0, h, r.now);
  r.step();
  EXPECT_EQ(r.out.status.reason, "frame 'human.wrist' is not provided by its tracker: all commands zero");
}

TEST(Planner, OrientationAndDistancePrimitivesReachTheirOwnValueOnly) {
  // Orientation of the target pose; squared distance of the target's origin — each from another start, each
  // must converge on its own quantity (what the others are is free).
  const dq::DualQuaternion goal = pose_at(kQTarget);
  for (const char* kind : {"orientation", "distance"}) {
    const std::string task = "name: t\nphases:\n  - name: p\n    levels:\n      - primitives:\n          - {variable: arm, kind: " +
                             std::string(kind) + ", target: " + pose_yaml(goal) + ", gain: 4}\n    tolerance: 1.0e-4\n    timeout_s: 30\n";
    Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
    ASSERT_EQ(r.run(30), Verdict::kDone) << kind << ": " << r.statuses.back().reason;
    dq::DualQuaternion x;
    Jacobian8 J;
    r.arms[0].chain.fkm_and_jacobian(r.arms[0].q, x, J);
    if (std::string(kind) == "orientation") {
      EXPECT_LT((x.p.vec4() - goal.p.vec4()).norm(), 2e-4) << kind;
    } else {
      const double d = dq::translation(x).vec3().squaredNorm(), dg = dq::translation(goal).vec3().squaredNorm();
      EXPECT_NEAR(d, dg, 2e-4) << kind;
    }
    EXPECT_EQ(r.statuses.back().errors.at(0).name, std::string("arm:") + kind);
    EXPECT_EQ(r.statuses.back().errors.at(0).value.size(), std::string(kind) == "orientation" ? 4u : 1u);
  }
}

TEST(Planner, FeedforwardFollowsAMovingFrameCloserThanFeedbackAlone) {
  // The hand moves at 5 cm/s along y; tracked with and without u̇_d of (3.53): the lag shrinks with feed-forward.
  const auto lag = [](bool ff) {
    const std::string task = "name: t\nphases:\n  - name: follow\n    levels:\n      - primitives:\n          - {variable: arm, kind: position, "
                             "from: {instance: human}, gain: 2, feedforward: " + std::string(ff ? "true" : "false") + "}\n    timeout_s: 60\n";
    Rig r(write_setup(kOneArm, task), {Arm("arm", kQ0)});
    const dq::DualQuaternion start = pose_at(kQ0);
    double worst_late = 0;
    for (int i = 0; i < 1500; ++i) {  // 3 s at 500 Hz, a tracker sample every 10 ms
      const double t = 1e-9 * static_cast<double>(r.now - 1000000000);
      if (i % 5 == 0) {
        mw::HumanState h;
        h.hand = mw::DualQuaternion::from(dq::from_translation(Vector3d(0, 0.05 * t, 0)) * start);
        h.header.stamp_ns = r.now;
        r.in.offer_frame(0, h, r.now);
      }
      r.step();
      if (i > 1000) worst_late = std::max(worst_late, r.statuses.empty() ? 0.0 : r.statuses.back().errors.at(0).error_norm);
    }
    return worst_late;
  };
  const double without = lag(false), with = lag(true);
  EXPECT_GT(without, 0.01) << "feedback alone lags by v/K = 2.5 cm";
  std::printf("position error 2-3 s into a 5 cm/s motion: feedback only %.4f m, with feed-forward %.5f m\n", without, with);
  EXPECT_LT(with, 0.3 * without);
}

TEST(Planner, TheSameInputsGiveBitIdenticalOutputs) {
  Rig a(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  Rig b(write_setup(kOneArm, setpoint_task()), {Arm("arm", kQ0)});
  for (int i = 0; i < 300; ++i) {
    a.step();
    b.step();
    ASSERT_EQ(a.out.commands[0].msg, b.out.commands[0].msg) << i;
    ASSERT_EQ(a.out.status, b.out.status) << i;
  }
}

TEST(Planner, PrioritizedKeepsTheGraspWhileTheAbsolutePoseTurns_Examples3_4_3_5) {
  // The broom deployment's own planner and task files, its arms' initial configurations.
  const auto run = [](const std::string& law) {
    Rig r(load_planner(duet::testing::source_path("config/planner/broom_" + law + ".yaml")),
          {Arm("arm_left", {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27}), Arm("arm_right", {-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20})});
    EXPECT_EQ(r.run(10), Verdict::kDone);
    double peak = 0;
    const Vector3d p0 = dq::translation(r.statuses.front().x_r.to_dq()).vec3();
    for (const auto& s : r.statuses) peak = std::max(peak, (dq::translation(s.x_r.to_dq()).vec3() - p0).norm());
    return peak;
  };
  const double aug = run("augmented"), pri = run("prioritized"), qp = run("qp");
  EXPECT_GT(aug, 0.005);
  EXPECT_GE(aug, 10 * pri) << "augmented " << aug << " m, prioritized " << pri << " m";
  EXPECT_NEAR(qp, pri, 1e-6) << "law: qp is the prioritized law while no joint bound binds";
}

// Coherent execution: the broom's pair is coupled; a cycle is computed only from two states under the same cycle,
// measured within max_skew; a straggler makes the planner send nothing (both arms go on with their last common
// cycle), and one out of step for longer than max_wait stops everything, named.
TEST(Planner, CommandsOfACycleShareItsNumberAndApplicationTimeAndAStragglerHoldsTheNextCycle) {
  Rig r(load_planner(duet::testing::source_path("config/planner/broom_prioritized.yaml")),
        {Arm("arm_left", {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27}), Arm("arm_right", {-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20})});
  EXPECT_EQ(r.planner.coupled(), (std::vector<int>{0, 1}));
  for (int i = 0; i < 20; ++i) r.step();
  ASSERT_TRUE(r.out.commands[0].send && r.out.commands[1].send);
  EXPECT_EQ(r.out.commands[0].msg.cycle, r.out.commands[1].msg.cycle);
  EXPECT_GT(r.out.commands[0].msg.cycle, 0u);
  // Default application time: one period (2 ms at 500 Hz) after the step, the same on both.
  EXPECT_EQ(r.out.commands[0].msg.apply_at_ns, r.now + 2000000);
  EXPECT_EQ(r.out.commands[1].msg.apply_at_ns, r.out.commands[0].msg.apply_at_ns);
  // arm_right stops receiving: its state still says the last cycle, arm_left's says newer ones.
  r.arms[1].frozen = true;
  r.step();  // arm_left applies this cycle, arm_right does not
  const std::uint64_t waited = r.planner.waited_steps();
  r.step();
  EXPECT_FALSE(r.out.commands[0].send) << "computed from a pair under two different cycles";
  EXPECT_FALSE(r.out.commands[1].send);
  EXPECT_EQ(r.planner.waited_steps(), waited + 1);
  // Out of step for longer than the stale limit (25 periods + 2 ms): all zero, and the straggler named.
  for (int i = 0; i < 30 && !(r.out.status_due && r.out.status.state == "stale"); ++i) r.step();
  ASSERT_EQ(r.out.status.state, "stale");
  EXPECT_NE(r.out.status.reason.find("'arm_right' is out of step"), std::string::npos) << r.out.status.reason;
  for (double v : r.out.commands[0].msg.qdot) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(r.out.commands[0].msg.apply_at_ns, 0);  // a stop takes effect at once
  // It receives again: both apply the stop, the pair is in step, the task resumes and completes.
  r.arms[1].frozen = false;
  EXPECT_EQ(r.run(10), Verdict::kDone) << r.statuses.back().reason;
  // The end of the motion stops the pair together (one application time), and the process may leave once both
  // report that stop's cycle.
  EXPECT_EQ(r.out.commands[0].msg.apply_at_ns, r.now + 2000000);
  EXPECT_EQ(r.out.commands[1].msg.apply_at_ns, r.out.commands[0].msg.apply_at_ns);
  EXPECT_FALSE(r.planner.applied_everywhere(r.in));  // the states delivered before the stop
  for (std::size_t i = 0; i < 2; ++i) {
    mw::KinematicState st = r.arms[i].state(r.now);
    r.in.offer_state(i, st, r.arms[i].name, r.now);
  }
  EXPECT_TRUE(r.planner.applied_everywhere(r.in));
}

TEST(Planner, StatesMeasuredTooFarApartAreNotComputedFrom) {
  Rig r(load_planner(duet::testing::source_path("config/planner/broom_prioritized.yaml")),
        {Arm("arm_left", {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27}), Arm("arm_right", {-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20})});
  for (int i = 0; i < 10; ++i) r.step();
  r.arms[0].stamp_offset = 600000;  // 0.6 ms later than its partner: more than a quarter period (0.5 ms)
  r.step();
  EXPECT_FALSE(r.out.commands[0].send);
  r.arms[0].stamp_offset = 400000;  // within
  r.step();
  EXPECT_TRUE(r.out.commands[0].send);
}

TEST(PlannerSetup, CoherenceSettingsAreCheckedWithFileAndField) {
  try {
    write_setup(std::string(kOneArm) + "coherence: {couple: sometimes}\n", setpoint_task());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("coherence.couple: 'sometimes', expected pair, all or none"), std::string::npos) << e.what();
  }
  try {
    write_setup(std::string(kOneArm) + "coherence: {apply_delay_s: .nan}\n", setpoint_task());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("coherence.apply_delay_s"), std::string::npos) << e.what();
  }
}

TEST(PlannerSetup, ATriggerOtherThanStatesOrTimerIsRefused) {
  EXPECT_EQ(write_setup(kOneArm, setpoint_task()).planner.trigger(), "states");
  try {
    write_setup(std::string(kOneArm) + "trigger: sometimes\n", setpoint_task());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trigger: 'sometimes', expected states or timer"), std::string::npos) << e.what();
  }
}


// The planner's state is a value: a snapshot restored into another planner of the same files (and the same
// plant) steps exactly as the original — every command bit for bit, every status — through a phase change.
TEST(Planner, ASnapshotOfItsStateRestoresTheRunExactly) {
  const std::string task = "name: t\nphases:\n  - name: reach\n    levels:\n      - primitives:\n          - {variable: arm, target: " +
                           pose_yaml(pose_at(kQTarget)) + ", gain: 3}\n    tolerance: 2.0e-3\n  - name: back\n    levels:\n" +
                           "      - primitives:\n          - {variable: arm, target: " + pose_yaml(pose_at(kQ0)) + ", gain: 3}\n" +
                           "    tolerance: 2.0e-3\n";
  Rig a(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  for (int i = 0; i < 200; ++i) a.step();
  ASSERT_EQ(a.planner.phase(), 0u);
  const PlannerState snapshot = a.planner.state();
  Rig b(write_setup(kOneArm, task), {Arm("arm", kQ0)});
  b.planner.restore(snapshot);
  b.arms = a.arms;
  b.in = a.in;
  b.now = a.now;
  std::size_t compared = 0;
  bool changed_phase = false;
  while (!a.planner.finished() && compared < 20000) {
    a.step();
    b.step();
    ASSERT_EQ(a.out.commands[0].send, b.out.commands[0].send) << "step " << compared;
    ASSERT_EQ(a.out.commands[0].msg.qdot, b.out.commands[0].msg.qdot) << "step " << compared;
    ASSERT_EQ(a.out.commands[0].msg.header.seq, b.out.commands[0].msg.header.seq);
    ASSERT_EQ(a.out.commands[0].msg.cycle, b.out.commands[0].msg.cycle);
    ASSERT_EQ(a.out.status_due, b.out.status_due);
    if (a.out.status_due) {
      ASSERT_EQ(mw::dump(a.out.status), mw::dump(b.out.status));
    }
    changed_phase = changed_phase || a.planner.phase() > 0;
    ++compared;
  }
  EXPECT_TRUE(changed_phase);
  EXPECT_EQ(a.planner.verdict(), Verdict::kDone);
  EXPECT_EQ(b.planner.verdict(), Verdict::kDone);
  // A state of another task's planner does not fit.
  Rig two(write_setup("robot_name: t\nsubsystems:\n  - {instance: arm}\n  - {instance: other}\nrate_hz: 500\n", task),
          {Arm("arm", kQ0), Arm("other", kQ0)});
  EXPECT_THROW(two.planner.restore(snapshot), ConfigError);
}

}  // namespace
}  // namespace duet::plan
