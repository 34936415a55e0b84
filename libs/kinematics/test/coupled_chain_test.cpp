// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/coupled_chain.hpp"

#include <gtest/gtest.h>

#include "duet/dq/hamilton.hpp"
#include "duet/kin/mobile_base.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using dq::DualQuaternion;

TEST(CoupledChain, ComposedPoseAndJacobianMatchFiniteDifferences_Corollary4_1) {
  // base (holonomic, 3) → torso (mixed D-H chain, 5) → arm (LWR 4, 7), with fixed mounts and a tip.
  const HolonomicBase base;
  const SerialChain torso = test::mixed_chain(DhConvention::kStandard), arm = test::lwr4();
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion m_base = rng.unit_dual_quaternion(), m_torso = rng.unit_dual_quaternion(),
                       m_arm = rng.unit_dual_quaternion(), tip = rng.unit_dual_quaternion();
  const auto pose = [&](const Eigen::VectorXd& q) {
    return m_base * base.fkm(q.head(3)) * m_torso * torso.fkm(q.segment(3, 5)) * m_arm * arm.fkm(q.tail(7)) * tip;
  };
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd q = rng.vector(15, -2, 2);
    const Jacobian8 Jb = base.pose_jacobian(q.head(3)), Jt = torso.pose_jacobian(q.segment(3, 5)),
                    Ja = arm.pose_jacobian(q.tail(7));
    const SubsystemBlock blocks[] = {{m_base, base.fkm(q.head(3)), &Jb, 0},
                                     {m_torso, torso.fkm(q.segment(3, 5)), &Jt, 3},
                                     {m_arm, arm.fkm(q.tail(7)), &Ja, 8}};
    DualQuaternion x;
    Jacobian8 J;
    compose_chain(blocks, 15, x, J, tip);
    EXPECT_TRUE(duet::testing::compare_dq(x, pose(q), 1e-13));
    const auto f = [&](const Eigen::VectorXd& v) { return pose(v).vec8(); };
    EXPECT_TRUE(compare_matrices(J, duet::testing::numerical_jacobian<8>(f, q), duet::testing::kFdTolerance));
  }
}

TEST(CoupledChain, BlocksOffThePathLeaveZeroColumnsAndRigidBlocksHaveNone) {
  const SerialChain arm = test::lwr4();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  const Jacobian8 Ja = arm.pose_jacobian(q);
  const SubsystemBlock blocks[] = {{DualQuaternion::identity(), dq::from_translation(Vector3d(1, 0, 0)), nullptr, 0},
                                   {DualQuaternion::identity(), arm.fkm(q), &Ja, 5}};
  DualQuaternion x;
  Jacobian8 J;
  compose_chain(blocks, 12, x, J);
  EXPECT_EQ(J.cols(), 12);
  EXPECT_TRUE(J.leftCols(5).isZero(0.0));
  EXPECT_TRUE(compare_matrices(J.rightCols(7), dq::hplus8(dq::from_translation(Vector3d(1, 0, 0))) * Ja, 1e-15));
}

TEST(CoupledChain, ColumnsOutsideTheBodyAreErrors) {
  const Jacobian8 J7 = Jacobian8::Zero(8, 7);
  const SubsystemBlock blocks[] = {{DualQuaternion::identity(), DualQuaternion::identity(), &J7, 3}};
  DualQuaternion x;
  Jacobian8 J;
  DUET_EXPECT_THROWS_MESSAGE(compose_chain(blocks, 8, x, J), ArgumentError, "block 0", "[3, 10)", "[0, 8)");
}

}  // namespace
}  // namespace duet::kin
