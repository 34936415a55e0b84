// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/hamilton.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_matrices;

TEST(Hamilton, OperatorsReproduceTheProduct_Def2_6_2_13) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 500; ++i) {
    const Quaternion a = rng.quaternion(), b = rng.quaternion();
    EXPECT_TRUE(compare_matrices((a * b).vec4(), hplus4(a) * b.vec4(), 1e-14));
    EXPECT_TRUE(compare_matrices((a * b).vec4(), hminus4(b) * a.vec4(), 1e-14));
    const DualQuaternion x = rng.dual_quaternion(), y = rng.dual_quaternion();
    EXPECT_TRUE(compare_matrices((x * y).vec8(), hplus8(x) * y.vec8(), 1e-14));
    EXPECT_TRUE(compare_matrices((x * y).vec8(), hminus8(y) * x.vec8(), 1e-14));
  }
}

TEST(Hamilton, PlusAndMinusCommute) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 200; ++i) {
    const DualQuaternion a = rng.dual_quaternion(), b = rng.dual_quaternion();
    EXPECT_TRUE(compare_matrices(hplus8(a) * hminus8(b), hminus8(b) * hplus8(a), 1e-13));
    EXPECT_TRUE(compare_matrices(hplus4(a.p) * hminus4(b.p), hminus4(b.p) * hplus4(a.p), 1e-14));
  }
}

TEST(Hamilton, UnitOperatorsAreOrthogonal_FactA8) {
  duet::testing::Rng rng;
  const Quaternion r = rng.unit_quaternion();
  EXPECT_TRUE(compare_matrices(hplus4(r).transpose() * hplus4(r), Matrix4d::Identity(), 1e-14));
  EXPECT_TRUE(compare_matrices(hminus4(r).transpose() * hminus4(r), Matrix4d::Identity(), 1e-14));
}

TEST(Hamilton, CrossOperatorGivesCrossProduct_DefA1) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 200; ++i) {
    const Quaternion a = Quaternion::pure(rng.vector3()), b = Quaternion::pure(rng.vector3());
    Vector4d expected;
    expected << 0, a.vec3().cross(b.vec3());
    EXPECT_TRUE(compare_matrices(hcross4(a) * b.vec4(), expected, 1e-14));
    EXPECT_TRUE(compare_matrices(cross(a, b).vec4(), expected, 1e-14));
    // For pure dual quaternions (lines): the dual cross product a × b = (a b − b a)/2.
    const DualQuaternion x{a, Quaternion::pure(rng.vector3())}, y{b, Quaternion::pure(rng.vector3())};
    EXPECT_TRUE(compare_matrices(hcross8(x) * y.vec8(), (0.5 * (x * y - y * x)).vec8(), 1e-14));
  }
}

}  // namespace
}  // namespace duet::dq
