// SPDX-License-Identifier: Apache-2.0
// Once warm, a Planner step allocates nothing: neither a running cycle (offer the states, compose, CDTS, two
// prioritized levels, limits, commands, status) nor a long stale spell. The broom's two-arm planner.
#include <gtest/gtest.h>

#include <fstream>

#include "duet/dq/decompositional.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "plant.hpp"

namespace duet::plan {
namespace {

using testing::Arm;
using testing::Rig;

class Allocation : public ::testing::TestWithParam<std::string> {};

// The broom's task with `law: qp` and constraints of every kind: the tips kept apart, the tools above
// a table, a point of each tool off a fixed point and off a tracked hand, an elbow frame off the hand, the forearms
// (elbow frame to tip) apart as segments, a tracked forearm, a plane on the other arm (soft, and always relaxed: the
// running status names it), the tools' axes as lines, a velocity limit and joint limits in VFI form.
PlannerSetup constrained_broom() {
  std::ifstream in(duet::testing::source_path("config/tasks/broom_qp.yaml"));
  std::string task((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  task.replace(task.find("phases:"), 7,
               "constraints:\n"
               "  - {name: apart, robot: {subsystem: arm_left}, other: {subsystem: arm_right}, d_safe: 0.05}\n"
               "  - {name: table, robot: {subsystem: arm_left, point: [0, 0, 0.05]}, other: {point: [0, 0, -2]}, shape: plane}\n"
               "  - {name: pole, robot: {subsystem: arm_right}, other: {point: [3, 0, 0]}, shape: line, d_safe: 0.1}\n"
               "  - {name: hand, robot: {subsystem: arm_right}, other: {person: human}, d_safe: 0.1}\n"
               "  - {name: elbow, robot: {subsystem: arm_left, frame: elbow}, other: {person: human}, d_safe: 0.1}\n"
               "  - {name: forearms, shape: segment, robot: {subsystem: arm_left, frame: elbow}, other: {subsystem: arm_right, frame: elbow}, d_safe: 0.02}\n"
               "  - {name: forearm, shape: segment, robot: {subsystem: arm_right}, other: {person: human, part: elbow, to_part: wrist}, d_safe: 0.1}\n"
               "  - {name: tray, robot: {subsystem: arm_left}, other: {subsystem: arm_right, axis: [1, 0, 0]}, shape: plane, d_safe: 5, soft: true, weight: 1.0e-3}\n"
               "  - {name: axes, robot: {subsystem: arm_left, axis: [0, 0, 1]}, other: {subsystem: arm_right, axis: [0, 0, 1]}, shape: line, d_safe: 0.001}\n"
               "  - {name: slow, kind: velocity_limit, subsystem: arm_left, max_velocity: 1.0}\n"
               "  - {name: limits, kind: joint_limits, eta: 10}\n"
               "phases:");
  return testing::write_setup("robot_name: broom\nsubsystems:\n  - {instance: arm_left, mount: [1, 0, 0, 0, 0, 0, 0.15, 0]}\n"
                                    "  - {instance: arm_right, mount: [1, 0, 0, 0, 0, 0, -0.15, 0]}\nleft_arm: arm_left\nright_arm: arm_right\n"
                                    "rate_hz: 500\nstale_after_periods: 25\nframe_stale_s: 100\n",
                                    task);
}

// The broom's planner with the prioritized law, with `law: qp`, and with `law: qp` and constraints.
TEST_P(Allocation, APlannerStepAllocatesNothingOnceWarm) {
  Rig r(GetParam() == "qp_constrained" ? constrained_broom() : load_planner(duet::testing::source_path("config/planner/broom_" + GetParam() + ".yaml")),
        {Arm("arm_left", {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27}), Arm("arm_right", {-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20})});
  for (Arm& a : r.arms) a.frames = {{"elbow", 4}};
  std::vector<mw::KinematicState> states;
  for (const Arm& a : r.arms) states.push_back(a.state(r.now));
  mw::HumanState hand;
  const bool person = !r.planner.frame_sources().empty();
  const auto offer_hand = [&] {
    if (!person) return;
    // Every field again: the offer swaps, and the buffer that comes back is the previous sample's.
    hand.hand = mw::DualQuaternion::from(dq::from_translation(Vector3d(2, 2, 2)));
    hand.elbow = mw::DualQuaternion::from(dq::from_translation(Vector3d(2, 2.2, 2)));
    hand.wrist = mw::DualQuaternion::from(dq::from_translation(Vector3d(2, 2.1, 2)));
    hand.has_elbow = hand.has_wrist = true;
    hand.header.stamp_ns = r.now;
    r.in.offer_frame(0, hand, r.now);  // swaps too
  };
  for (int i = 0; i < 10; ++i) offer_hand(), r.step();  // warm: phase start, first status
  ASSERT_EQ(r.planner.verdict(), plan::Verdict::kRunning);
  std::size_t running = 0, stale = 0, relaxed = 0;
  {
    duet::testing::AllocationScope scope;
    for (int i = 0; i < 200; ++i) {
      r.now += r.period;
      for (std::size_t k = 0; k < r.arms.size(); ++k) {
        states[k].header.stamp_ns = r.now;
        r.in.offer_state(k, states[k], r.arms[k].name, r.now);  // swaps: the buffers come back for the next one
      }
      offer_hand();
      r.in.now_ns = r.in.stamp_ns = r.now;
      r.planner.step(r.in, r.out);
      running += r.out.status_due && r.out.status.state == "running";  // computing, not held by a constraint
      relaxed += r.out.status_due && r.out.status.reason.find("soft constraint 'tray' relaxed by") != std::string::npos;
    }
    EXPECT_EQ(scope.allocations(), 0u) << "running steps";
    if (GetParam() == "qp_constrained") EXPECT_GT(relaxed, 0u) << "the relaxation's status was among the steps";
  }
  for (int i = 0; i < 40; ++i) {  // warm the stale path (stale after 25 periods + 2 ms here)
    r.now += r.period;
    r.in.now_ns = r.in.stamp_ns = r.now;
    r.planner.step(r.in, r.out);
  }
  {
    duet::testing::AllocationScope scope;
    for (int i = 0; i < 200; ++i) {
      r.now += r.period;
      r.in.now_ns = r.in.stamp_ns = r.now;
      r.planner.step(r.in, r.out);
      stale += r.out.status_due && r.out.status.state == "stale";
    }
    EXPECT_EQ(scope.allocations(), 0u) << "stale steps";
  }
  EXPECT_GT(running, 5u);  // the loops did publish statuses
  EXPECT_EQ(stale, 200u);
}

INSTANTIATE_TEST_SUITE_P(Laws, Allocation, ::testing::Values("prioritized", "qp", "qp_constrained"));

}  // namespace
}  // namespace duet::plan
