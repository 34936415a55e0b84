// SPDX-License-Identifier: Apache-2.0
#pragma once
// Jacobians of quantities derived from a pose x with pose Jacobian J (8 × n): conjugate (3.13),
// translation (lemma 3.2, (3.14)), rotation (remark 3.3) and squared distance (3.59).
#include "duet/dq/hamilton.hpp"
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

}  // namespace duet::kin
