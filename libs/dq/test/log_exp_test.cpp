// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/log_exp.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_dq;
using duet::testing::compare_matrices;
constexpr double kPi = std::numbers::pi;

TEST(LogExp, ExpOfLogIsIdentity_Prop2_1_2_2) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 500; ++i) {
    const DualQuaternion x = rng.unit_dual_quaternion(2.0);
    EXPECT_TRUE(compare_dq(exp(log(x)), x, 1e-12));
    const DualQuaternion g = log(x);
    EXPECT_EQ(g.p.w, 0.0);
    EXPECT_EQ(g.d.w, 0.0);
    // Dual part of log is half the translation.
    EXPECT_TRUE(compare_matrices(g.d.vec4(), (0.5 * translation(x)).vec4(), 1e-12));
  }
}

TEST(LogExp, LogOfExpIsIdentityInsidePrincipalDomain) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 500; ++i) {
    // ‖P(g)‖ = φ/2 < π keeps φ in [0, 2π): log(exp(g)) = g.
    const Vector3d axis = rng.unit_vector3();
    const double half_angle = rng.uniform(0.0, kPi - 1e-3);
    const DualQuaternion g{Quaternion::pure(half_angle * axis), Quaternion::pure(rng.vector3())};
    EXPECT_TRUE(compare_dq(log(exp(g)), g, 1e-9));
  }
}

TEST(LogExp, ZeroRotationBranch) {
  const DualQuaternion x = from_translation(Vector3d(0.1, -0.2, 0.3));
  const DualQuaternion g = log(x);
  EXPECT_EQ(g.p.vec4(), Vector4d::Zero());
  EXPECT_TRUE(compare_dq(exp(g), x, 1e-15));
  // exp near zero uses the series branch: still exact to rounding.
  const DualQuaternion tiny{Quaternion::pure(Vector3d(1e-9, 0, 0)), {}};
  EXPECT_NEAR(exp(tiny).p.x, 1e-9, 1e-24);
  EXPECT_TRUE(is_unit(exp(tiny)));
}

TEST(LogExp, FullTurnBranchStaysFiniteAndTheDoubleCoverDiffers) {
  // x = −1 (φ = 2π) is the identity rigid motion, but the thesis's log does not flip hemispheres.
  const DualQuaternion minus_one{{-1, 0, 0, 0}, {}};
  const DualQuaternion g = log(minus_one);
  EXPECT_TRUE(g.vec8().allFinite());
  EXPECT_NEAR(norm(g.p), kPi, 1e-15);
  EXPECT_TRUE(compare_dq(exp(g), minus_one, 1e-15));
  // Near φ = 2π the axis is still recovered from the imaginary part.
  const Vector3d n = Vector3d(0, 1, 1).normalized();
  const DualQuaternion x = dq_of(rotation(2 * kPi - 1e-7, n));
  EXPECT_TRUE(compare_matrices(rotation_axis(x).vec3(), n, 1e-8));
  EXPECT_TRUE(compare_dq(exp(log(x)), x, 1e-14));
  // x and −x are the same motion but have different logs and roots.
  const DualQuaternion y = from_rotation_translation(rotation(2.0, n), Quaternion::pure(Vector3d(1, 0, 0)));
  EXPECT_FALSE(compare_dq(log(y), log(-y), 1e-3));
}

TEST(LogExp, PowerScalesAngleAndTranslationSeparately_Eq3_6) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 300; ++i) {
    const DualQuaternion x = rng.unit_dual_quaternion(1.0);
    const double t = rng.uniform(-2.0, 2.0);
    const DualQuaternion y = pow(x, t);
    EXPECT_TRUE(is_unit(y, 1e-12));
    EXPECT_TRUE(compare_matrices(translation(y).vec4(), (t * translation(x)).vec4(), 1e-12));
    const Vector3d n = rotation_axis(x.p).vec3();
    EXPECT_TRUE(compare_matrices(y.p.vec4(), rotation(t * rotation_angle(x.p), n).vec4(), 1e-12));
    EXPECT_TRUE(compare_dq(pow(x, 1.0), x, 1e-12));
    EXPECT_TRUE(compare_dq(pow(x, 0.0), DualQuaternion::identity(), 1e-15));
  }
}

TEST(LogExp, HalfPowerSquaresBackOnlyInThePrimaryPart) {
  // Documented property of the decoupled power (docs/math-notes.md): P(s)² = P(x) but s² ≠ x in general,
  // because s² translates by r_{1/2}(p/2) + p/2 rather than p.
  const DualQuaternion x =
      from_rotation_translation(rotation(1.2, Vector3d(0, 0, 1)), Quaternion::pure(Vector3d(0.4, 0, 0)));
  const DualQuaternion s = sqrt(x);
  EXPECT_TRUE(compare_matrices((s.p * s.p).vec4(), x.p.vec4(), 1e-15));
  EXPECT_FALSE(compare_dq(s * s, x, 1e-3));
  // A pure rotation or a translation along the rotation axis does square back.
  const DualQuaternion along =
      from_rotation_translation(rotation(1.2, Vector3d(0, 0, 1)), Quaternion::pure(Vector3d(0, 0, 0.4)));
  EXPECT_TRUE(compare_dq(sqrt(along) * sqrt(along), along, 1e-14));
}

TEST(LogExp, ShortBranchRootHalvesAtMostHalfATurn) {
  const Vector3d n = Vector3d(1, 0, 0);
  const DualQuaternion x = dq_of(rotation(3.5, n));  // Re P < 0
  ASSERT_LT(x.p.w, 0.0);
  EXPECT_NEAR(rotation_angle(sqrt(x, SqrtBranch::kThesis)), 1.75, 1e-12);
  // −x has φ = 4π − 3.5 − 2π... = 2π − 3.5 about −n: half of it is the short root.
  EXPECT_NEAR(rotation_angle(sqrt(x, SqrtBranch::kShort)), (2 * kPi - 3.5) / 2, 1e-12);
  EXPECT_LE(rotation_angle(sqrt(x, SqrtBranch::kShort)), kPi / 2 + 1e-12);
}

TEST(LogExp, ExpRejectsNonPureArgument) {
  DUET_EXPECT_THROWS_MESSAGE(exp(DualQuaternion::identity()), ArgumentError, "pure dual quaternion", "Re = 1");
}

}  // namespace
}  // namespace duet::dq
