// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/pseudo_inverse.hpp"

#include <gtest/gtest.h>

#include "duet/kin/robot_description.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/random.hpp"

namespace duet::ctrl {
namespace {

using duet::testing::compare_matrices;

MatrixXt random_matrix(duet::testing::Rng& rng, int m, int n) {
  MatrixXt a(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = rng.uniform(-1, 1);
  return a;
}

TEST(PseudoInverse, SatisfiesThePenroseConditions) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (const auto& [m, n] : {std::pair{8, 7}, std::pair{16, 14}, std::pair{6, 17}, std::pair{8, 3}}) {
    MatrixXt J = random_matrix(rng, m, n);
    if (m > 6) J.row(m - 1) = J.row(0) + J.row(1);  // rank-deficient, like a DQ Jacobian
    const MatrixXtT P = inverse_matrix(J, {});
    EXPECT_TRUE(compare_matrices(J * P * J, J, 1e-12));
    EXPECT_TRUE(compare_matrices(P * J * P, P, 1e-12));
    const MatrixXt JP = J * P;
    EXPECT_TRUE(compare_matrices(JP, JP.transpose(), 1e-12));
    const MatrixXn PJ = P * J;
    EXPECT_TRUE(compare_matrices(PJ, PJ.transpose(), 1e-12));
    VectorXt b(m);
    for (int i = 0; i < m; ++i) b[i] = rng.uniform(-1, 1);
    EXPECT_TRUE(compare_matrices(inverse_solve(J, b, {}), P * b, 1e-12));
  }
}

TEST(DampedLeastSquares, IsTheClosedForm_Eq4_13) {
  duet::testing::Rng rng;
  const MatrixXt J = random_matrix(rng, 8, 7);
  const InverseMethod dls{InverseKind::kDampedLeastSquares, 0.05};
  Eigen::MatrixXd A = J * J.transpose();
  A.diagonal().array() += 0.05 * 0.05;
  const Eigen::MatrixXd expected = J.transpose() * A.inverse();
  EXPECT_TRUE(compare_matrices(inverse_matrix(J, dls), expected, 1e-10));
}

TEST(DampedLeastSquares, StaysBoundedAtASingularity) {
  // LWR 4 at q = 0 is stretched straight up (singular). The pseudo-inverse of a slightly perturbed
  // configuration blows up; DLS does not.
  const kin::SerialChain arm = kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = 1e-7;
  const MatrixXt J = arm.pose_jacobian(q);
  VectorXt b = VectorXt::Zero(8);
  b[5] = 0.01;  // ask for a small sideways move of the dual part
  const InverseMethod dls{InverseKind::kDampedLeastSquares, 0.01};
  InverseMethod adaptive = dls;
  adaptive.adaptive_threshold = 0.01;
  adaptive.max_damping = 0.2;
  const double n_dls = inverse_solve(J, b, dls).norm();
  const double n_adaptive = inverse_solve(J, b, adaptive).norm();
  EXPECT_LT(n_dls, 0.01 / (2 * 0.01) + 1e-9);  // ‖J†b‖ ≤ ‖b‖/(2λ)
  EXPECT_LT(n_adaptive, n_dls);
  EXPECT_GT(damping_squared(J, adaptive), damping_squared(J, dls));
  // Far from singularities the adaptive damping adds nothing.
  const MatrixXt Jgood = arm.pose_jacobian(Eigen::VectorXd::Constant(7, 0.6));
  EXPECT_EQ(damping_squared(Jgood, adaptive), 0.01 * 0.01);
}

}  // namespace
}  // namespace duet::ctrl
