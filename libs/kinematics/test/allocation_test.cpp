// SPDX-License-Identifier: Apache-2.0
// The hot calls allocate nothing (Drake's LimitMalloc idea): fkm, pose Jacobian, task Jacobians, the two-arm
// CDTS, the corollary-4.1 composer and the 17-DOF whole-body evaluation.
#include <gtest/gtest.h>

#include "duet/kin/cdts.hpp"
#include "duet/kin/task_jacobians.hpp"
#include "duet/kin/whole_body.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

TEST(Allocation, CounterSeesAllocations) {
  duet::testing::AllocationScope scope;
  std::vector<double> v(100);
  v[3] = 1.0;
  volatile double sink = v[3];
  (void)sink;
  EXPECT_GE(scope.allocations(), 1u);  // proves the counter is live in this binary
}

TEST(Allocation, SerialChainHotCallsAllocateNothing) {
  const SerialChain arm = test::lwr4();
  duet::testing::Rng rng;
  const VectorXq q = rng.vector(7, -2, 2);
  dq::DualQuaternion x;
  Jacobian8 J;
  Jacobian4 Jp;
  Jacobian1 Jd;
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    x = arm.fkm(q);
    arm.fkm_and_jacobian(q, x, J);
    J = arm.pose_jacobian(q);
    Jp = translation_jacobian(J, x);
    Jd = distance_jacobian(J, x);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(Allocation, TwoArmCdtsAllocatesNothing) {
  const SerialChain arm = test::lwr4();
  duet::testing::Rng rng;
  const VectorXq q1 = rng.vector(7, -2, 2), q2 = rng.vector(7, -2, 2);
  dq::DualQuaternion x1, x2, xr, xa;
  Jacobian8 Ja, Jb, J1, J2, Jr, JA;
  CdtsState state;
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    arm.fkm_and_jacobian(q1, x1, Ja);
    arm.fkm_and_jacobian(q2, x2, Jb);
    embed_two_arms(Ja, Jb, J1, J2);
    xr = relative_pose(x1, x2);
    xa = absolute_pose(x1, x2);
    Jr = relative_pose_jacobian(x1, J1, x2, J2);
    JA = absolute_pose_jacobian(x1, J1, x2, J2);
    two_arm_task_space(x1, Ja, x2, Jb, state);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(Allocation, WholeBodyEvaluationAllocatesNothing) {
  const WholeBody body = load_body(test::robot_file("assist_robot.yaml"));
  duet::testing::Rng rng;
  BodyConfiguration c;
  c.base = rng.vector(3, -1, 1);
  c.torso = rng.vector(1, -1, 1);
  c.left = rng.vector(7, -1, 1);
  c.right = rng.vector(7, -1, 1);
  BodyKinematics k;
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) body.evaluate(c, k);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace duet::kin
