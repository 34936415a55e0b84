// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/cdts.hpp"

#include <gtest/gtest.h>

#include "duet/dq/hamilton.hpp"
#include "duet/kin/task_jacobians.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using duet::testing::kFdTolerance;
using duet::testing::numerical_jacobian;
using dq::DualQuaternion;

// Two LWR 4 arms 0.6 m apart, as in the broom set-up.
struct TwoArms {
  SerialChain left = test::lwr4(), right = test::lwr4();
  TwoArms() {
    left.set_base(dq::from_translation(Vector3d(0, 0.3, 0)));
    right.set_base(dq::from_translation(Vector3d(0, -0.3, 0)));
  }
  DualQuaternion x1(const Eigen::VectorXd& q) const { return left.fkm(q.head(7)); }
  DualQuaternion x2(const Eigen::VectorXd& q) const { return right.fkm(q.tail(7)); }
  void jacobians(const Eigen::VectorXd& q, Jacobian8& J1, Jacobian8& J2) const {
    embed_two_arms(left.pose_jacobian(q.head(7)), right.pose_jacobian(q.tail(7)), J1, J2);
  }
};

TEST(Cdts, RelativeJacobianMatchesFiniteDifferences_Eq3_15) {
  const TwoArms arms;
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(14, -3, 3);
    Jacobian8 J1, J2;
    arms.jacobians(q, J1, J2);
    const auto f = [&](const Eigen::VectorXd& v) { return relative_pose(arms.x1(v), arms.x2(v)).vec8(); };
    EXPECT_TRUE(compare_matrices(relative_pose_jacobian(arms.x1(q), J1, arms.x2(q), J2), numerical_jacobian<8>(f, q),
                                 kFdTolerance));
  }
}

TEST(Cdts, ExactAbsoluteJacobianMatchesFiniteDifferences_Eq3_16) {
  const TwoArms arms;
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (const dq::SqrtBranch branch : {dq::SqrtBranch::kThesis, dq::SqrtBranch::kShort}) {
    for (int s = 0; s < 50; ++s) {
      const Eigen::VectorXd q = rng.vector(14, -3, 3);
      Jacobian8 J1, J2;
      arms.jacobians(q, J1, J2);
      const auto f = [&](const Eigen::VectorXd& v) { return absolute_pose(arms.x1(v), arms.x2(v), branch).vec8(); };
      // Looser than kFdTolerance: near Re(s) → 0 the root amplifies rounding by 1/Re(s).
      EXPECT_TRUE(compare_matrices(absolute_pose_jacobian(arms.x1(q), J1, arms.x2(q), J2, branch),
                                   numerical_jacobian<8>(f, q), 1e-6));
    }
  }
}

TEST(Cdts, ThesisAbsoluteJacobianIsOnlyApproximate_Eq3_20) {
  // docs/math-notes.md: (3.20) assumes ṙ_r commutes with r_r^{1/2}. At generic configurations it is off by O(1).
  const TwoArms arms;
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  double worst = 0.0;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rng.vector(14, -3, 3);
    Jacobian8 J1, J2;
    arms.jacobians(q, J1, J2);
    const DualQuaternion x1 = arms.x1(q), x2 = arms.x2(q);
    worst = std::max(worst, (absolute_pose_jacobian_thesis(x1, J1, x2, J2) - absolute_pose_jacobian(x1, J1, x2, J2))
                                .cwiseAbs()
                                .maxCoeff());
  }
  EXPECT_GT(worst, 0.1);
  // Where the assumption holds — arm 1 turning about the relative rotation axis — the two agree.
  const DualQuaternion x2 = dq::from_translation(Vector3d(0, -0.3, 0.5));
  const Vector3d axis = Vector3d(0.2, 0.5, 1).normalized();
  const DualQuaternion x1 = x2 * dq::from_rotation_translation(dq::rotation(1.1, axis), {0, 0.3, 0.1, 0.2});
  // One joint: ẋ1 = ½ (axis expressed in the base) x1, arm 2 still.
  Jacobian8 J1(8, 1), J2 = Jacobian8::Zero(8, 1);
  const dq::Quaternion w = x2.p * dq::Quaternion::pure(axis) * dq::conj(x2.p);
  J1.col(0) = (0.5 * (dq::dq_of(w) * x1)).vec8();
  EXPECT_TRUE(compare_matrices(absolute_pose_jacobian_thesis(x1, J1, x2, J2), absolute_pose_jacobian(x1, J1, x2, J2),
                               1e-12));
}

TEST(Cdts, GeometricMeaning_Eq3_5_3_6_3_38) {
  // x_a is halfway: p_a = (p1 + p2)/2 and r_a = r2 r_r^{1/2}.
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int s = 0; s < 100; ++s) {
    const DualQuaternion x1 = rng.unit_dual_quaternion(), x2 = rng.unit_dual_quaternion();
    const DualQuaternion xa = absolute_pose(x1, x2);
    EXPECT_TRUE(compare_matrices(dq::translation(xa).vec3(),
                                 0.5 * (dq::translation(x1).vec3() + dq::translation(x2).vec3()), 1e-12));
    EXPECT_TRUE(compare_matrices(xa.p.vec4(), (x2.p * dq::pow(relative_pose(x1, x2), 0.5).p).vec4(), 1e-13));
    // x2 x_r = x1.
    EXPECT_TRUE(duet::testing::compare_dq(x2 * relative_pose(x1, x2), x1, 1e-13));
  }
}

TEST(Cdts, HemisphereFlipTurnsTheAbsoluteFrameByPi) {
  const DualQuaternion x2 = dq::DualQuaternion::identity();
  const DualQuaternion x1 = dq::dq_of(dq::rotation(2.5, Vector3d(0, 0, 1)));
  const DualQuaternion thesis = absolute_pose(x1, x2, dq::SqrtBranch::kThesis);
  const DualQuaternion shorter = absolute_pose(-x1, x2, dq::SqrtBranch::kShort);
  const DualQuaternion flipped = absolute_pose(-x1, x2, dq::SqrtBranch::kThesis);
  EXPECT_TRUE(duet::testing::compare_dq(thesis, shorter, 1e-14));  // kShort undoes the flip
  EXPECT_NEAR(dq::rotation_angle(dq::conj(thesis) * flipped), std::numbers::pi, 1e-12);
}

TEST(Cdts, ThesisBranchAtAFullRelativeTurnIsRejected) {
  const DualQuaternion x2 = dq::DualQuaternion::identity();
  const DualQuaternion x1{{-1, 0, 0, 0}, {}};  // identity motion, opposite hemisphere
  Jacobian8 J1 = Jacobian8::Identity(8, 8), J2 = Jacobian8::Zero(8, 8);
  DUET_EXPECT_THROWS_MESSAGE(absolute_pose_jacobian(x1, J1, x2, J2), ArgumentError, "relative rotation of 2π",
                             "kShort");
  EXPECT_TRUE(absolute_pose_jacobian(x1, J1, x2, J2, dq::SqrtBranch::kShort).allFinite());
}

TEST(Cdts, CombinedCallsEqualTheSeparateFunctions) {
  const TwoArms arms;
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (const dq::SqrtBranch branch : {dq::SqrtBranch::kThesis, dq::SqrtBranch::kShort}) {
    for (int s = 0; s < 30; ++s) {
      const Eigen::VectorXd q = rng.vector(14, -3, 3);
      Jacobian8 J1, J2;
      arms.jacobians(q, J1, J2);
      const DualQuaternion x1 = arms.x1(q), x2 = arms.x2(q);
      CdtsState a, b;
      cooperative_task_space(x1, J1, x2, J2, a, branch);
      two_arm_task_space(x1, arms.left.pose_jacobian(q.head(7)), x2, arms.right.pose_jacobian(q.tail(7)), b, branch);
      for (const CdtsState* c : {&a, &b}) {
        EXPECT_TRUE(duet::testing::compare_dq(c->x_r, relative_pose(x1, x2), 1e-15));
        EXPECT_TRUE(duet::testing::compare_dq(c->x_a, absolute_pose(x1, x2, branch), 1e-14));
        EXPECT_TRUE(compare_matrices(c->J_r, relative_pose_jacobian(x1, J1, x2, J2), 1e-14));
        EXPECT_TRUE(compare_matrices(c->J_a, absolute_pose_jacobian(x1, J1, x2, J2, branch), 1e-13));
      }
    }
  }
}

TEST(Cdts, MismatchedJacobiansAreErrors) {
  DUET_EXPECT_THROWS_MESSAGE(relative_pose_jacobian({}, Jacobian8::Zero(8, 3), {}, Jacobian8::Zero(8, 4)),
                             ArgumentError, "J1 has 3 columns, J2 has 4");
}

}  // namespace
}  // namespace duet::kin
