// SPDX-License-Identifier: Apache-2.0
#include "duet/dq/twist_wrench.hpp"

#include <gtest/gtest.h>

#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"

namespace duet::dq {
namespace {

using duet::testing::compare_matrices;

// A frame moving with constant twist (v of its origin, ω), both in the reference frame.
DualQuaternion moving_frame(const DualQuaternion& x0, const Vector3d& v, const Vector3d& w, double t) {
  const double speed = w.norm();
  const Quaternion r = rotation(speed * t, w / speed) * x0.p;
  return from_rotation_translation(r, Quaternion::pure(translation(x0).vec3() + v * t));
}

TEST(TwistWrench, GeneralizedJacobianMapsDerivativeToTwist_Prop3_1) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 200; ++i) {
    const DualQuaternion x0 = rng.unit_dual_quaternion();
    const Vector3d v = rng.vector3(), w = rng.vector3();
    const double h = duet::testing::kFdStep;
    const Vector8d xdot = (moving_frame(x0, v, w, h).vec8() - moving_frame(x0, v, w, -h).vec8()) / (2 * h);
    EXPECT_TRUE(compare_matrices(generalized_jacobian(x0) * xdot, twist(v, w).vec8(), 1e-8));
  }
}

TEST(TwistWrench, GeneralizedJacobianInverse_FactA9) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 200; ++i) {
    const DualQuaternion x = rng.unit_dual_quaternion(2.0);
    EXPECT_TRUE(compare_matrices(generalized_jacobian(x) * generalized_jacobian_inverse(x), Matrix8d::Identity(), 1e-13));
    EXPECT_TRUE(compare_matrices(generalized_jacobian_inverse(x) * generalized_jacobian(x), Matrix8d::Identity(), 1e-13));
  }
}

TEST(TwistWrench, GeneralizedForcesKeepThePower_Prop3_2) {
  // Γ = Gᵀ f, so Γ·ẋ = f·ξ (virtual work).
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion x = rng.unit_dual_quaternion();
  const Vector8d xdot = generalized_jacobian_inverse(x) * twist(rng.vector3(), rng.vector3()).vec8();
  const Vector8d f = wrench(rng.vector3(), rng.vector3()).vec8();
  const Vector8d gamma = generalized_jacobian(x).transpose() * f;
  EXPECT_NEAR(gamma.dot(xdot), f.dot(generalized_jacobian(x) * xdot), 1e-12);
}

TEST(TwistWrench, ShiftTwistMatchesRigidBodyMotion) {
  // Points a and b fixed on one rigid body; the velocity of b by finite differences must equal the
  // shifted twist. This is the test behind the erratum noted at shift_twist().
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const DualQuaternion body0 = rng.unit_dual_quaternion();
    const Vector3d v = rng.vector3(), w = rng.vector3();
    const Vector3d b_in_body = rng.vector3();  // point b in body coordinates; a is the body origin
    const auto p_b = [&](double t) {
      const DualQuaternion body = moving_frame(body0, v, w, t);
      return translation(body * from_translation(b_in_body)).vec3();
    };
    const double h = duet::testing::kFdStep;
    const Vector3d v_b = (p_b(h) - p_b(-h)) / (2 * h);
    const Quaternion p = Quaternion::pure(translation(body0).vec3() - p_b(0));  // p = p_a − p_b
    const DualQuaternion xi_b = shift_twist(twist(v, w), p);
    EXPECT_TRUE(compare_matrices(xi_b.p.vec3(), v_b, 1e-8));
    EXPECT_TRUE(compare_matrices(xi_b.d.vec3(), w, 0.0));
    // The thesis's printed sign (v + ω × p) gives the wrong velocity whenever ω × p ≠ 0.
    const Vector3d thesis_printed = v + w.cross(p.vec3());
    EXPECT_GT((thesis_printed - v_b).norm(), 1e-3);
  }
}

TEST(TwistWrench, ShiftedTwistAndWrenchKeepThePower) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 100; ++i) {
    const DualQuaternion xi = twist(rng.vector3(), rng.vector3());
    const DualQuaternion f = wrench(rng.vector3(), rng.vector3());
    const Quaternion p = Quaternion::pure(rng.vector3());
    const auto power = [](const DualQuaternion& t, const DualQuaternion& w) {
      return dot(t.p, w.p) + dot(t.d, w.d);
    };
    EXPECT_NEAR(power(shift_twist(xi, p), shift_wrench(f, p)), power(xi, f), 1e-12);
  }
}

TEST(TwistWrench, ShiftWrenchAddsTheMomentOfTheForce_Eq3_29) {
  // A force F applied at a = (1,0,0) seen about the origin b: M_b = p × F with p = a − b.
  const DualQuaternion f_a = wrench({0, 2, 0}, {0, 0, 0});
  const DualQuaternion f_b = shift_wrench(f_a, Quaternion::pure({1, 0, 0}));
  EXPECT_TRUE(compare_matrices(f_b.d.vec3(), Vector3d(0, 0, 2), 0.0));
}

}  // namespace
}  // namespace duet::dq
