// SPDX-License-Identifier: Apache-2.0
#pragma once
// Decompositional multiplication (def. 2.16, 2.17; prop. 2.3, 2.4; facts A.10–A.13).
// h1 ⊗ h2 moves frame h1 by h2 *expressed in the reference frame*: translations add and rotations compose
// as [R2 R1, p1 + p2] (cor. 2.1), independently of h1's orientation.
#include "duet/dq/dual_quaternion.hpp"

namespace duet::dq {

/// t⁺(h) = h P(h)* — the pure translation part 1 + ε p/2 of a unit h (def. 2.16).
constexpr DualQuaternion tplus(const DualQuaternion& h) { return h * dq_of(conj(h.p)); }

/// h1 ⊗ h2 = t⁺(h2) t⁺(h1) P(h2) P(h1) (2.15). Binds tighter than the product (fact A.10): write
/// h1 * dec_mul(h2, h3) for h1 h2 ⊗ h3.
constexpr DualQuaternion dec_mul(const DualQuaternion& h1, const DualQuaternion& h2) {
  return tplus(h2) * tplus(h1) * dq_of(h2.p * h1.p);
}

/// Inverse under ⊗ (prop. 2.4): h† = t⁺_inv* h*, t⁺_inv = t⁺(h*) t⁺(h); h† ⊗ h = h ⊗ h† = 1.
constexpr DualQuaternion dec_inverse(const DualQuaternion& h) {
  const DualQuaternion hc = conj(h);
  return conj(tplus(hc) * tplus(h)) * hc;
}

}  // namespace duet::dq
