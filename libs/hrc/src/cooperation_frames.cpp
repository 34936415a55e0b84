// SPDX-License-Identifier: Apache-2.0
#include "duet/hrc/cooperation_frames.hpp"

#include "duet/dq/decompositional.hpp"

namespace duet::hrc {

dq::Quaternion r_inv(Posture p) {
  return p == Posture::kFacing ? dq::Quaternion{0, 1, 0, 0} : dq::Quaternion::identity();  // cos(π/2) + i sin(π/2)
}

CooperationFrames::CooperationFrames(const dq::Quaternion& r_Tv_M, const dq::DualQuaternion& x_H0_M,
                                     const dq::DualQuaternion& x_R0_T, Posture posture)
    : x_H0_M_(x_H0_M) {
  dq::require_unit(dq::DualQuaternion{r_Tv_M, dq::Quaternion{}}, "r_Tv^M");
  dq::require_unit(x_H0_M, "x_H0^M");
  dq::require_unit(x_R0_T, "x_R0^T");
  x_H0_Tv_ = dq::dq_of(dq::conj(r_Tv_M)) * x_H0_M;                            // line 2, (C.2)
  x_Hv0_H0_ = dq::conj(x_H0_Tv_) * x_R0_T * dq::dq_of(r_inv(posture));      // line 4
}

dq::DualQuaternion CooperationFrames::hand_in_torso(const dq::DualQuaternion& x_H_M) const {
  dq::require_unit(x_H_M, "x_H^M");
  const dq::DualQuaternion x_H_H0 = dq::conj(x_H0_M_) * x_H_M;  // line 6
  return x_H0_Tv_ * dq::dec_mul(x_Hv0_H0_, x_H_H0);            // line 7, (C.1)
}

}  // namespace duet::hrc
