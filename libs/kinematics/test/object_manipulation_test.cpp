// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/object_manipulation.hpp"

#include <gtest/gtest.h>

#include "duet/dq/twist_wrench.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "duet/testing/random.hpp"

namespace duet::kin {
namespace {

using duet::testing::compare_matrices;
using dq::DualQuaternion;

Vector16d stack(const Vector8d& a, const Vector8d& b) {
  Vector16d v;
  v << a, b;
  return v;
}

TEST(ObjectManipulation, PoseMapGivesAbsoluteAndRelativePoses_Theorem3_1) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 50; ++i) {
    const DualQuaternion s1 = rng.unit_dual_quaternion(), s2 = rng.unit_dual_quaternion();
    const Vector16d xc = cooperative_pose_map(s1, s2) * stack(s1.vec8(), s2.vec8());
    EXPECT_TRUE(compare_matrices(xc, stack(absolute_pose(s1, s2).vec8(), relative_pose(s1, s2).vec8()), 1e-13));
  }
}

TEST(ObjectManipulation, TwistAndWrenchMapsAreDual_Lemma3_3_3_4) {
  // Virtual work: ξ_cᵀ f_c = ξ_sᵀ f_s for all ξ_s, f_s  ⇔  U_ξᵀ U_f = I.
  EXPECT_TRUE(compare_matrices(cooperative_twist_map().transpose() * cooperative_wrench_map(), Matrix16d::Identity(),
                               0.0));
}

TEST(ObjectManipulation, VelocityAndGeneralizedForceMapsSatisfyUxdotTransposeEqualsUGammaInverse_Corollary3_2) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 20; ++i) {
    const DualQuaternion s1 = rng.unit_dual_quaternion(), s2 = rng.unit_dual_quaternion();
    const DualQuaternion xa = absolute_pose(s1, s2), xr = relative_pose(s1, s2);
    const Matrix16d ux = cooperative_velocity_map(xa, xr, s1, s2);
    const Matrix16d ug = cooperative_generalized_force_map(xa, xr, s1, s2);
    EXPECT_TRUE(compare_matrices(ux.transpose() * ug, Matrix16d::Identity(), 1e-11));
  }
}

TEST(ObjectManipulation, AbsoluteTwistIsTheMeanOfTheStickTipTwists_Eq3_35) {
  // Moving both stick tips, the twist of x_a equals (ξ_s1 + ξ_s2)/2 when x_r is held (rigid object).
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion s1 = rng.unit_dual_quaternion(), s2 = rng.unit_dual_quaternion();
  // Move the object rigidly: both tips are displaced by the same world motion m(t) = exp(t g).
  const DualQuaternion g{dq::Quaternion::pure(rng.vector3()), dq::Quaternion::pure(rng.vector3())};
  const auto moved = [&](const DualQuaternion& x, double t) { return dq::exp(t * g) * x; };
  const double h = duet::testing::kFdStep;
  const auto dxdt = [&](const DualQuaternion& x) -> Vector8d { return (moved(x, h).vec8() - moved(x, -h).vec8()) / (2 * h); };
  const auto xa_at = [&](double t) { return absolute_pose(moved(s1, t), moved(s2, t)); };
  const Vector8d xa_dot = (xa_at(h).vec8() - xa_at(-h).vec8()) / (2 * h);
  const Vector8d xi1 = dq::generalized_jacobian(s1) * dxdt(s1), xi2 = dq::generalized_jacobian(s2) * dxdt(s2);
  const Vector8d xi_a = dq::generalized_jacobian(absolute_pose(s1, s2)) * xa_dot;
  // Angular parts agree directly; linear parts agree once the tips' velocities are taken at x_a's origin,
  // which is where the sticks end (3.38).
  EXPECT_TRUE(compare_matrices(xi_a.tail<4>(), 0.5 * (xi1 + xi2).tail<4>(), 1e-7));
  EXPECT_TRUE(compare_matrices(xi_a.head<4>(), 0.5 * (xi1 + xi2).head<4>(), 1e-7));
}

TEST(ObjectManipulation, StickTipsMeetAtTheAbsoluteFrame_Theorem3_2) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (int i = 0; i < 50; ++i) {
    const DualQuaternion e1 = rng.unit_dual_quaternion(), e2 = rng.unit_dual_quaternion();
    const DualQuaternion xa = absolute_pose(e1, e2);
    const Vector16d xs = stick_pose_map(e1, e2, xa) * stack(e1.vec8(), e2.vec8());
    const DualQuaternion s1 = DualQuaternion::from_vec8(xs.head<8>()), s2 = DualQuaternion::from_vec8(xs.tail<8>());
    EXPECT_TRUE(compare_matrices(dq::translation(s1).vec3(), dq::translation(xa).vec3(), 1e-12));
    EXPECT_TRUE(compare_matrices(dq::translation(s2).vec3(), dq::translation(xa).vec3(), 1e-12));
    // The tips keep the effectors' orientations.
    EXPECT_TRUE(compare_matrices(s1.p.vec4(), e1.p.vec4(), 1e-14));
    // And the stick vector p_{E,a} = p_a − p_E in the reference frame.
    EXPECT_TRUE(compare_matrices(virtual_stick(e1, xa).vec3(),
                                 dq::translation(xa).vec3() - dq::translation(e1).vec3(), 1e-12));
  }
}

TEST(ObjectManipulation, StickTwistMapIsTheRigidBodyVelocityOfTheTip_Eq3_49) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion e1 = rng.unit_dual_quaternion(), e2 = rng.unit_dual_quaternion();
  const DualQuaternion xa = absolute_pose(e1, e2);
  const Vector3d v = rng.vector3(), w = rng.vector3();
  const Vector16d xi_s = stick_twist_map(e1, e2, xa) * stack(dq::twist(v, w).vec8(), Vector8d::Zero());
  const Vector3d stick = virtual_stick(e1, xa).vec3();
  EXPECT_TRUE(compare_matrices(xi_s.segment<3>(1), v + w.cross(stick), 1e-14));
  EXPECT_TRUE(compare_matrices(xi_s.segment<3>(5), w, 0.0));
}

TEST(ObjectManipulation, StickWrenchMapIsTheInverseTransposeOfTheTwistMap_ErratumEq3_49) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  const DualQuaternion e1 = rng.unit_dual_quaternion(), e2 = rng.unit_dual_quaternion();
  const DualQuaternion xa = absolute_pose(e1, e2);
  const Matrix16d vxi = stick_twist_map(e1, e2, xa), vf = stick_wrench_map(e1, e2, xa);
  // Power is the same at the effectors and at the stick tips.
  EXPECT_TRUE(compare_matrices(vxi.transpose() * vf, Matrix16d::Identity(), 1e-14));
  // The moment about the tip of a force F at the effector is M − p × F (p from effector to tip).
  const Vector3d F = rng.vector3();
  const Vector16d fs = vf * stack(dq::wrench(F, Vector3d::Zero()).vec8(), Vector8d::Zero());
  const Vector3d p = virtual_stick(e1, xa).vec3();
  EXPECT_TRUE(compare_matrices(fs.segment<3>(5), -p.cross(F), 1e-14));
  // The thesis's V_f = V_ξᵀ gives +p × F instead: wrong whenever p × F ≠ 0.
  const Vector16d thesis = vxi.transpose() * stack(dq::wrench(F, Vector3d::Zero()).vec8(), Vector8d::Zero());
  EXPECT_TRUE(compare_matrices(thesis.segment<3>(5), p.cross(F), 1e-14));
  EXPECT_GT((thesis - fs).norm(), 1e-3);
}

}  // namespace
}  // namespace duet::kin
