// SPDX-License-Identifier: Apache-2.0
// Once warm, a Planner step allocates nothing: neither a running cycle (offer the states, compose, CDTS, two
// prioritized levels, limits, commands, status) nor a long stale spell. The broom's two-arm planner.
#include <gtest/gtest.h>

#include "duet/testing/alloc_counter.hpp"
#include "plant.hpp"

namespace duet::plan {
namespace {

using testing::Arm;
using testing::Rig;

class Allocation : public ::testing::TestWithParam<std::string> {};

// The broom's planner with the prioritized law and with `law: qp`.
TEST_P(Allocation, APlannerStepAllocatesNothingOnceWarm) {
  Rig r(load_planner(duet::testing::source_path("config/planner/broom_" + GetParam() + ".yaml")),
        {Arm("arm_left", {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27}), Arm("arm_right", {-0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20})});
  std::vector<mw::KinematicState> states;
  for (const Arm& a : r.arms) states.push_back(a.state(r.now));
  for (int i = 0; i < 10; ++i) r.step();  // warm: phase start, first status
  ASSERT_EQ(r.planner.verdict(), plan::Verdict::kRunning);
  std::size_t running = 0, stale = 0;
  {
    duet::testing::AllocationScope scope;
    for (int i = 0; i < 200; ++i) {
      r.now += r.period;
      for (std::size_t k = 0; k < r.arms.size(); ++k) {
        states[k].header.stamp_ns = r.now;
        r.in.offer_state(k, states[k], r.arms[k].name, r.now);  // swaps: the buffers come back for the next one
      }
      r.in.now_ns = r.in.stamp_ns = r.now;
      r.planner.step(r.in, r.out);
      running += r.out.status_due;
    }
    EXPECT_EQ(scope.allocations(), 0u) << "running steps";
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

INSTANTIATE_TEST_SUITE_P(Laws, Allocation, ::testing::Values("prioritized", "qp"));

}  // namespace
}  // namespace duet::plan
