// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hamilton operators (def. 2.6, 2.13): vec(h h') = H⁺(h) vec h' = H⁻(h') vec h. H⁺ and H⁻ commute.
#include "duet/dq/dual_quaternion.hpp"

namespace duet::dq {

/// H⁺(h), 4×4: vec4(h a) = H⁺(h) vec4(a).
inline Matrix4d hplus4(const Quaternion& h) {
  Matrix4d m;
  m << h.w, -h.x, -h.y, -h.z,
       h.x,  h.w, -h.z,  h.y,
       h.y,  h.z,  h.w, -h.x,
       h.z, -h.y,  h.x,  h.w;
  return m;
}
/// H⁻(h), 4×4: vec4(a h) = H⁻(h) vec4(a).
inline Matrix4d hminus4(const Quaternion& h) {
  Matrix4d m;
  m << h.w, -h.x, -h.y, -h.z,
       h.x,  h.w,  h.z, -h.y,
       h.y, -h.z,  h.w,  h.x,
       h.z,  h.y, -h.x,  h.w;
  return m;
}
/// H⁺(h) = [H⁺(P) 0; H⁺(D) H⁺(P)], 8×8.
inline Matrix8d hplus8(const DualQuaternion& h) {
  Matrix8d m;
  const Matrix4d pp = hplus4(h.p);
  m << pp, Matrix4d::Zero(), hplus4(h.d), pp;
  return m;
}
/// H⁻(h) = [H⁻(P) 0; H⁻(D) H⁻(P)], 8×8.
inline Matrix8d hminus8(const DualQuaternion& h) {
  Matrix8d m;
  const Matrix4d pp = hminus4(h.p);
  m << pp, Matrix4d::Zero(), hminus4(h.d), pp;
  return m;
}
/// H×(h) = (H⁺(h) − H⁻(h))/2: vec4(a × b) = H×(a) vec4(b) for pure a, b (def. A.1).
inline Matrix4d hcross4(const Quaternion& h) { return 0.5 * (hplus4(h) - hminus4(h)); }
/// 8×8 cross-product operator of a dual quaternion, (H⁺(h) − H⁻(h))/2.
inline Matrix8d hcross8(const DualQuaternion& h) { return 0.5 * (hplus8(h) - hminus8(h)); }

}  // namespace duet::dq
