// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/primitives.hpp"

#include <gtest/gtest.h>

#include "duet/kin/robot_description.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/random.hpp"

namespace duet::ctrl {
namespace {

std::string lwr4_file() { return duet::testing::source_path("config/robots/kuka_lwr4.yaml"); }

class Primitive : public ::testing::TestWithParam<PrimitiveKind> {};

TEST_P(Primitive, JacobianMatchesFiniteDifferences_Table2) {
  const kin::SerialChain arm = kin::load_robot(lwr4_file());
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const int rows = primitive_rows(GetParam());
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd q = rng.vector(7, -2, 2);
    const MatrixXt J = primitive_jacobian(GetParam(), arm.fkm(q), arm.pose_jacobian(q));
    ASSERT_EQ(J.rows(), rows);
    const double h = duet::testing::kFdStep;
    MatrixXt fd(rows, 7);
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      fd.col(i) = (primitive_value(GetParam(), arm.fkm(qp)) - primitive_value(GetParam(), arm.fkm(qm))) / (2 * h);
    }
    EXPECT_TRUE(duet::testing::compare_matrices(J, fd, duet::testing::kFdTolerance));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, Primitive,
                         ::testing::Values(PrimitiveKind::kDualPosition, PrimitiveKind::kOrientation,
                                           PrimitiveKind::kPosition, PrimitiveKind::kDistance));

TEST(Primitives, TaskErrorIsDesiredMinusMeasuredAndStackingKeepsGains) {
  const dq::DualQuaternion x = dq::from_translation(Vector3d(0.1, 0.2, 0.3));
  const dq::DualQuaternion xd = dq::from_translation(Vector3d(0.1, 0.2, 0.5));
  const Jacobian8 J = Jacobian8::Identity(8, 8);
  const Task pos = make_task(PrimitiveKind::kPosition, x, J, xd, 2.0);
  EXPECT_NEAR(pos.error[3], 0.2, 1e-15);
  const Task dist = make_task(PrimitiveKind::kDistance, x, J, xd, 0.5);
  EXPECT_NEAR(dist.error[0], (0.01 + 0.04 + 0.25) - (0.01 + 0.04 + 0.09), 1e-15);
  const Task s = stack_tasks({&pos, &dist});
  ASSERT_EQ(s.J.rows(), 5);
  EXPECT_NEAR(s.error[3], 0.4, 1e-15);
  EXPECT_NEAR(s.error[4], 0.5 * dist.error[0], 1e-15);
}

}  // namespace
}  // namespace duet::ctrl
