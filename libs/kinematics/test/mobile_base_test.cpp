// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/mobile_base.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using duet::testing::kFdTolerance;

TEST(MobileBase, HolonomicPoseIsEq4_10) {
  const HolonomicBase b;
  const dq::DualQuaternion x = b.fkm(Eigen::Vector3d(1.0, -2.0, 0.7));
  EXPECT_TRUE(compare_matrices(dq::translation(x).vec3(), Vector3d(1.0, -2.0, 0.0), 1e-15));
  EXPECT_NEAR(dq::rotation_angle(x), 0.7, 1e-15);
  // Explicit form of (4.10): dual = ½[i(x c + y s) + j(−x s + y c)], c, s of φ/2.
  const double c = std::cos(0.35), s = std::sin(0.35);
  EXPECT_NEAR(x.d.x, 0.5 * (1.0 * c - 2.0 * s), 1e-15);
  EXPECT_NEAR(x.d.y, 0.5 * (-1.0 * s - 2.0 * c), 1e-15);
}

TEST(MobileBase, HolonomicJacobianMatchesFiniteDifferences_Eq4_11) {
  const HolonomicBase b;
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd q = rng.vector(3, -4, 4);
    const auto f = [&](const Eigen::VectorXd& v) { return b.fkm(v).vec8(); };
    EXPECT_TRUE(compare_matrices(b.pose_jacobian(q), duet::testing::numerical_jacobian<8>(f, q), kFdTolerance));
  }
}

TEST(MobileBase, DifferentialJacobianMatchesFiniteDifferencesAlongWheelMotion_Eq4_12) {
  const DifferentialDriveBase b(0.1, 0.2);
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d q = rng.vector(3, -4, 4);
    const Jacobian8 J = b.pose_jacobian(q);
    ASSERT_EQ(J.cols(), 2);
    for (int w = 0; w < 2; ++w) {
      // A wheel rate moves the configuration along column w of the wheel map.
      const Eigen::Vector3d dir = b.wheel_map(q[2]).col(w);
      const double h = duet::testing::kFdStep;
      const Vector8d fd = (b.fkm(q + h * dir).vec8() - b.fkm(q - h * dir).vec8()) / (2 * h);
      EXPECT_TRUE(compare_matrices(J.col(w), fd, kFdTolerance));
    }
  }
}

TEST(MobileBase, DifferentialBaseCannotMoveSideways) {
  const DifferentialDriveBase b(0.1, 0.2);
  const double phi = 0.4;
  const Eigen::Matrix<double, 3, 2> n = b.wheel_map(phi);
  const Eigen::Vector2d lateral(-std::sin(phi), std::cos(phi));
  EXPECT_NEAR(lateral.dot(n.col(0).head<2>()), 0.0, 1e-16);
  EXPECT_NEAR(lateral.dot(n.col(1).head<2>()), 0.0, 1e-16);
  // Equal wheel rates drive straight; opposite rates turn on the spot at r/b.
  EXPECT_NEAR((n * Eigen::Vector2d(1, -1))[2], 0.1 / 0.2, 1e-15);
  EXPECT_NEAR((n * Eigen::Vector2d(1, 1))[2], 0.0, 1e-16);
}

TEST(MobileBase, BadInputsAreErrors) {
  DUET_EXPECT_THROWS_MESSAGE(DifferentialDriveBase(0.0, 0.2), ModelError, "wheel_radius is 0");
  DUET_EXPECT_THROWS_MESSAGE(DifferentialDriveBase(0.1, -1), ModelError, "half_track is -1");
  DUET_EXPECT_THROWS_MESSAGE(HolonomicBase{}.fkm(Eigen::VectorXd::Zero(2)), ArgumentError, "expected 3");
}

}  // namespace
}  // namespace duet::kin
