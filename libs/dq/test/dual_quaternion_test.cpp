// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/dual_quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "duet/dq/hamilton.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_dq;
using duet::testing::compare_matrices;
constexpr int kSamples = 500;
constexpr double kTol = 1e-12;  // a handful of roundings on O(1) values

TEST(DualQuaternion, ProductIsAssociativeAndConjugateReversesIt) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < kSamples; ++i) {
    const DualQuaternion a = rng.dual_quaternion(), b = rng.dual_quaternion(), c = rng.dual_quaternion();
    EXPECT_TRUE(compare_dq((a * b) * c, a * (b * c), kTol));
    EXPECT_TRUE(compare_dq(conj(a * b), conj(b) * conj(a), kTol));
  }
}

TEST(DualQuaternion, UnitTimesConjugateIsOne) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < kSamples; ++i) {
    const DualQuaternion x = rng.unit_dual_quaternion(2.0);
    EXPECT_TRUE(is_unit(x));
    EXPECT_TRUE(compare_dq(x * conj(x), DualQuaternion::identity(), kTol));
    EXPECT_TRUE(compare_dq(conj(x) * x, DualQuaternion::identity(), kTol));
    const DualNumber n = norm(x);
    EXPECT_NEAR(n.primary, 1.0, kTol);
    EXPECT_NEAR(n.dual, 0.0, kTol);
  }
}

TEST(DualQuaternion, NormIsPrimaryNormSquaredPlusTwiceDotOfParts_Def2_14) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < kSamples; ++i) {
    const DualQuaternion h = rng.dual_quaternion();
    const DualQuaternion hh = h * conj(h);
    const DualNumber n = norm(h);
    EXPECT_NEAR(hh.p.w, n.primary, kTol);
    EXPECT_NEAR(hh.d.w, n.dual, kTol);
    EXPECT_NEAR(hh.p.x, 0.0, kTol);
    EXPECT_NEAR(hh.d.z, 0.0, kTol);
  }
}

TEST(DualQuaternion, InverseOfGeneralDualQuaternion) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < kSamples; ++i) {
    DualQuaternion h = rng.dual_quaternion();
    if (squared_norm(h.p) < 0.05) continue;  // keep the condition number modest
    EXPECT_TRUE(compare_dq(h * inverse(h), DualQuaternion::identity(), 1e-10));
    EXPECT_TRUE(compare_dq(inverse(h) * h, DualQuaternion::identity(), 1e-10));
  }
  const DualQuaternion x = rng.unit_dual_quaternion();
  EXPECT_TRUE(compare_dq(inverse(x), conj(x), kTol));
}

TEST(DualQuaternion, InverseOfZeroPrimaryThrows) {
  DUET_EXPECT_THROWS_MESSAGE(inverse(DualQuaternion{{}, {1, 2, 3, 4}}), ArgumentError, "no inverse", "norm 0");
}

TEST(DualQuaternion, Vec8RoundTripsAndPartsAreOrdered) {
  const DualQuaternion h{{1, 2, 3, 4}, {5, 6, 7, 8}};
  Vector8d v;
  v << 1, 2, 3, 4, 5, 6, 7, 8;
  EXPECT_EQ(h.vec8(), v);
  EXPECT_EQ(DualQuaternion::from_vec8(v), h);
  EXPECT_EQ(h.primary().vec4(), Vector4d(1, 2, 3, 4));
  EXPECT_EQ(h.dual().vec4(), Vector4d(5, 6, 7, 8));
  EXPECT_EQ(h.re(), (DualQuaternion{{1, 0, 0, 0}, {5, 0, 0, 0}}));
  EXPECT_EQ(h.im(), (DualQuaternion{{0, 2, 3, 4}, {0, 6, 7, 8}}));
  EXPECT_EQ(h.re() + h.im(), h);
}

TEST(DualQuaternion, TranslationAndRotationRoundTrip_Eq2_10_2_11) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < kSamples; ++i) {
    const Quaternion r = rng.unit_quaternion();
    const Quaternion p = Quaternion::pure(rng.vector3(3.0));
    const DualQuaternion x = from_rotation_translation(r, p);
    EXPECT_TRUE(is_unit(x));
    EXPECT_TRUE(compare_matrices(translation(x).vec4(), p.vec4(), kTol));
    EXPECT_TRUE(compare_matrices(rotation(x).vec4(), r.vec4(), 0.0));
    const Quaternion p2 = Quaternion::pure(rng.vector3());
    EXPECT_TRUE(compare_matrices(translation(set_translation(x, p2)).vec4(), p2.vec4(), kTol));
    const Quaternion r2 = rng.unit_quaternion();
    const DualQuaternion y = set_rotation(x, r2);
    EXPECT_TRUE(compare_matrices(translation(y).vec4(), p.vec4(), kTol));
    EXPECT_TRUE(compare_matrices(rotation(y).vec4(), r2.vec4(), 0.0));
    // Composition (2.14): translations compose as p_02 = p_01 + r_01 p_12 r_01*.
    const DualQuaternion z = x * y;
    const Quaternion expected = p + r * p * conj(r);
    EXPECT_TRUE(compare_matrices(translation(z).vec4(), expected.vec4(), 1e-11));
  }
}

TEST(DualQuaternion, RotationAngleAndAxisSpecialCases) {
  const Vector3d n = Vector3d(1, 2, 3).normalized();
  for (double phi : {0.3, 1.0, std::numbers::pi, 5.0, 2 * std::numbers::pi - 1e-6}) {
    const Quaternion r = rotation(phi, n);
    EXPECT_NEAR(rotation_angle(r), phi, 1e-12) << phi;
    EXPECT_TRUE(compare_matrices(rotation_axis(r).vec3(), n, 1e-9)) << phi;
  }
  // φ = 0: angle 0, axis defaults to k.
  EXPECT_EQ(rotation_angle(Quaternion::identity()), 0.0);
  EXPECT_EQ(rotation_axis(Quaternion::identity()).vec4(), Vector4d(0, 0, 0, 1));
  // φ = 2π: r = −1, same rotation as identity (double cover), angle reported in [0, 2π].
  EXPECT_NEAR(rotation_angle(Quaternion{-1, 0, 0, 0}), 2 * std::numbers::pi, 1e-15);
  // w = −0.0 with a zero vector is still φ = 2π? No: atan2(0, −0) = π, so φ = 2π.
  EXPECT_NEAR(rotation_angle(Quaternion{-0.0, 0, 0, 0}), 2 * std::numbers::pi, 1e-15);
  // Rounding can push Re past 1; the angle stays finite (a bare acos would return NaN).
  EXPECT_TRUE(std::isfinite(rotation_angle(Quaternion{1.0 + 1e-15, 1e-9, 0, 0})));
  EXPECT_FALSE(std::isnan(std::acos(std::clamp(1.0 + 1e-15, -1.0, 1.0))));
}

TEST(DualQuaternion, IsUnitToleranceAndNormalize) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion x = rng.unit_dual_quaternion();
  EXPECT_TRUE(is_unit(x));
  DualQuaternion off = x;
  off.p.w += 1e-7;
  EXPECT_FALSE(is_unit(off));
  EXPECT_TRUE(is_unit(off, kConfigUnitTolerance));
  DualQuaternion nan = x;
  nan.d.y = std::nan("");
  EXPECT_FALSE(is_unit(nan, 1.0));
  for (int i = 0; i < kSamples; ++i) {
    const DualQuaternion h = rng.dual_quaternion();
    if (squared_norm(h.p) < 0.01) continue;
    const DualQuaternion u = normalize(h);
    EXPECT_TRUE(is_unit(u, 1e-12));
    EXPECT_TRUE(compare_dq(normalize(u), u, 1e-14));
  }
  DUET_EXPECT_THROWS_MESSAGE(normalize(nan), ArgumentError, "cannot normalise");
  DUET_EXPECT_THROWS_MESSAGE(require_unit(off, "reference_frame"), ArgumentError, "reference_frame",
                             "expected a unit dual quaternion");
}

TEST(DualQuaternion, ConjugateMatrixC8) {
  duet::testing::Rng rng;
  const DualQuaternion h = rng.dual_quaternion();
  EXPECT_EQ(c8() * h.vec8(), conj(h).vec8());
  EXPECT_EQ(c4() * h.p.vec4(), conj(h.p).vec4());
}

}  // namespace
}  // namespace duet::dq
