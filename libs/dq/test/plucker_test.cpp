// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/plucker.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_matrices;

TEST(Plucker, MomentIsIndependentOfThePointOnTheLine) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const Quaternion l = Quaternion::pure(rng.unit_vector3());
    const Quaternion p = Quaternion::pure(rng.vector3());
    const DualQuaternion a = plucker_line(l, p);
    const DualQuaternion b = plucker_line(l, p + rng.uniform(-3, 3) * l);
    EXPECT_TRUE(compare_matrices(a.vec8(), b.vec8(), 1e-14));
    EXPECT_NEAR(dot(line_direction(a), line_moment(a)), 0.0, 1e-14);
    // The closest point lies on the line and is orthogonal to the direction.
    const Quaternion c = line_closest_point(a);
    EXPECT_NEAR(dot(c, l), 0.0, 1e-14);
    EXPECT_TRUE(compare_matrices(cross(c, l).vec4(), line_moment(a).vec4(), 1e-14));
  }
}

TEST(Plucker, TransformMatchesTransformingTwoPoints_EqA16) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const DualQuaternion x_AB = rng.unit_dual_quaternion();
    const Vector3d l = rng.unit_vector3(), p = rng.vector3();
    const DualQuaternion line_B = plucker_line(Quaternion::pure(l), Quaternion::pure(p));
    const auto to_A = [&](const Vector3d& q) { return translation(x_AB * from_translation(q)); };
    const Quaternion pa = to_A(p), qa = to_A(p + l);
    const DualQuaternion expected = plucker_line(qa - pa, pa);
    EXPECT_TRUE(compare_matrices(transform_line(x_AB, line_B).vec8(), expected.vec8(), 1e-12));
    // And back: l^B = x_AB* l^A x_AB (A.16).
    EXPECT_TRUE(compare_matrices(transform_line(conj(x_AB), expected).vec8(), line_B.vec8(), 1e-12));
  }
}

TEST(Plucker, RejectsNonUnitDirection) {
  DUET_EXPECT_THROWS_MESSAGE(plucker_line(Quaternion::pure({0, 0, 2}), {}), ArgumentError, "pure unit quaternion");
}

}  // namespace
}  // namespace duet::dq
