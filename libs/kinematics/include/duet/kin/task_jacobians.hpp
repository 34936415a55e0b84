// SPDX-License-Identifier: Apache-2.0
#pragma once
// Jacobians of quantities derived from a pose x with pose Jacobian J (8 × n): conjugate (3.13),
// translation (lemma 3.2, (3.14)), rotation (remark 3.3), squared distance (3.59), and the Plücker line of one of the
// frame's axes (section 3.3.1's lines; DQ Robotics' line_jacobian).
#include "duet/dq/hamilton.hpp"
#include "duet/dq/plucker.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

/// J_{x*} = C8 J (3.13), 8 × n.
inline Jacobian8 conjugate_jacobian(const Jacobian8& J) { return dq::c8() * J; }

/// J_p (4 × n) with vec4(ṗ) = J_p q̇, p = 2 D(x) P(x)*: J_p = 2 H⁻(P(x)*) J_D + 2 H⁺(D(x)) C4 J_P (3.14).
inline Jacobian4 translation_jacobian(const Jacobian8& J, const dq::DualQuaternion& x) {
  return 2.0 * dq::hminus4(dq::conj(x.p)) * J.bottomRows<4>() + 2.0 * dq::hplus4(x.d) * dq::c4() * J.topRows<4>();
}

/// J_r (4 × n) with vec4(ṙ) = J_r q̇: the upper four rows of J (remark 3.3).
inline Jacobian4 rotation_jacobian(const Jacobian8& J) { return J.topRows<4>(); }

/// Jacobian (1 × n) of the squared distance c = ‖p‖² of the origin of x: J_d = 2 vec4(p)ᵀ J_p (3.59).
inline Jacobian1 distance_jacobian(const Jacobian8& J, const dq::DualQuaternion& x) {
  return 2.0 * dq::translation(x).vec4().transpose() * translation_jacobian(J, x);
}

/// The Plücker line l + ε (p × l) through the origin of x along its axis `axis` (a unit vector in x's own frame):
/// l = r a r*, p the translation of x.
inline dq::DualQuaternion frame_line(const dq::DualQuaternion& x, const Vector3d& axis) {
  const dq::Quaternion l = x.p * dq::Quaternion::pure(axis) * dq::conj(x.p);
  return {l, dq::cross(dq::translation(x), l)};
}

/// Jacobian (8 × n) of frame_line(x, axis): vec8(l̇ + ε ṁ) = J_line q̇, with
///   J_l = H⁻(a r*) J_r + H⁺(r a) C4 J_r                      (l̇ = ṙ a r* + r a ṙ*),
///   J_m = ½ [(H⁻(l) − H⁺(l)) J_p + (H⁺(p) − H⁻(p)) J_l]     (ṁ = ṗ × l + p × l̇, a × b = ½(ab − ba)).
inline Jacobian8 line_jacobian(const Jacobian8& J, const dq::DualQuaternion& x, const Vector3d& axis) {
  const dq::Quaternion a = dq::Quaternion::pure(axis), r = x.p;
  const dq::Quaternion l = r * a * dq::conj(r), p = dq::translation(x);
  const Jacobian4 Jr = rotation_jacobian(J);
  const Jacobian4 Jl = dq::hminus4(a * dq::conj(r)) * Jr + dq::hplus4(r * a) * dq::c4() * Jr;
  Jacobian8 out(8, J.cols());
  out.topRows<4>() = Jl;
  out.bottomRows<4>() = 0.5 * ((dq::hminus4(l) - dq::hplus4(l)) * translation_jacobian(J, x) + (dq::hplus4(p) - dq::hminus4(p)) * Jl);
  return out;
}

}  // namespace duet::kin
