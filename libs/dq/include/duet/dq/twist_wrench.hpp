// SPDX-License-Identifier: Apache-2.0
#pragma once
// Twists ξ = v + ε ω and wrenches f = F + ε M as dual quaternions (section 3.3.1), reference-point shifts,
// and the generalized Jacobian G (prop. 3.1, 3.2; (3.26)–(3.28); fact A.9).
#include "duet/dq/hamilton.hpp"

namespace duet::dq {

/// ξ = v + ε ω (linear velocity of the reference point, angular velocity; both pure).
inline DualQuaternion twist(const Vector3d& v, const Vector3d& w) {
  return {Quaternion::pure(v), Quaternion::pure(w)};
}
/// f = F + ε M (force, moment about the reference point; both pure).
inline DualQuaternion wrench(const Vector3d& force, const Vector3d& moment) {
  return {Quaternion::pure(force), Quaternion::pure(moment)};
}
/// Twist at point b from the twist at point a, with p = p_a − p_b: ξ_b = (v + p × ω) + ε ω.
/// Thesis erratum: section 3.3.1 prints v + ω × p, which has the wrong sign — for a rigid body
/// v_b = v_a + ω × (p_b − p_a) = v_a + p × ω. TwistWrench.ShiftTwistMatchesRigidBodyMotion shows it by
/// finite differences, and the shifted pair keeps the power v·F + ω·M invariant only with this sign.
constexpr DualQuaternion shift_twist(const DualQuaternion& xi_a, const Quaternion& p) {
  return {xi_a.p + cross(p, xi_a.d), xi_a.d};
}
/// Wrench about point b from the wrench about point a, with p = p_a − p_b: F + ε (M + p × F) (3.29).
constexpr DualQuaternion shift_wrench(const DualQuaternion& f_a, const Quaternion& p) {
  return {f_a.p, f_a.d + cross(p, f_a.p)};
}

/// Generalized Jacobian G(x), 8×8, of a unit dual quaternion x (3.26)–(3.28):
/// vec ξ = G vec ẋ with ξ = v + ε ω of frame x expressed in the reference frame; vec Γ = Gᵀ vec f.
/// G = 2 [Ψ_L Ψ_R; Ω_L 0] with Ψ_L = H⁺(D) C4, Ψ_R = Ω_L = H⁻(P*) — from v = d(2 D P*)/dt, ω = 2 Ṗ P*.
inline Matrix8d generalized_jacobian(const DualQuaternion& x) {
  Matrix8d g;
  const Matrix4d omega_l = hminus4(conj(x.p));
  const Matrix4d psi_l = hplus4(x.d) * c4();
  g << 2.0 * psi_l, 2.0 * omega_l, 2.0 * omega_l, Matrix4d::Zero();
  return g;
}
/// G⁻¹ in closed form (fact A.9): ½ [0 Ω_Lᵀ; Ω_Lᵀ −Ω_Lᵀ Ψ_L Ω_Lᵀ] (Ω_L is orthogonal, fact A.8).
inline Matrix8d generalized_jacobian_inverse(const DualQuaternion& x) {
  Matrix8d gi;
  const Matrix4d omega_t = hminus4(conj(x.p)).transpose();
  const Matrix4d psi_l = hplus4(x.d) * c4();
  gi << Matrix4d::Zero(), 0.5 * omega_t, 0.5 * omega_t, -0.5 * omega_t * psi_l * omega_t;
  return gi;
}

}  // namespace duet::dq
