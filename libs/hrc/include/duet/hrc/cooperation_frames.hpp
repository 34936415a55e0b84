// SPDX-License-Identifier: Apache-2.0
#pragma once
// Algorithm C.1 (appendix C.1–C.2): the person's hand, measured by a motion tracker in its own frame F_M, as a
// reference in the robot's torso frame F_T — without measuring where the tracker stands. A virtual torso F_Tv at
// the tracker's origin, aligned with F_T, needs only the rotation r_Tv^M (C.3); the hand's motion since its first
// measure x_H0^M is applied, through the decompositional multiplication ⊗, to a virtual hand F_Hv0 that starts
// where the robot hand is (teleoperation, the person mimicking the robot: r_inv = 1) or facing it (r_inv = r_x,π):
//   x_H0^Tv = (r_Tv^M)* x_H0^M                          (C.2, line 2)
//   x_Hv0^H0 = (x_H0^Tv)* x_R0^T r_inv                  (line 4)
//   x_H^H0 = (x_H0^M)* x_H^M,  x_Hv^Tv = x_H0^Tv (x_Hv0^H0 ⊗ x_H^H0)   (lines 6–7, C.1)
// The result moves the robot's reference by the hand's translation since the start, in torso axes, and rotates it
// by the hand's rotation since the start, in torso axes: invariant to the tracker's translation.
#include "duet/dq/dual_quaternion.hpp"
#include "duet/error.hpp"

namespace duet::hrc {

enum class Posture {
  kMimicking,  ///< the person stands like the robot and mirrors nothing (teleoperation): r_inv = 1
  kFacing,     ///< the person faces the robot (water pouring, mirrored movements): r_inv = r_x,π
};

class CooperationFrames {
 public:
  /// Lines 1–4. `r_Tv_M`: rotation of the virtual torso in the tracker's frame (unit); `x_H0_M`: the hand's first
  /// measure; `x_R0_T`: the robot hand in its torso frame at that instant. Throws ArgumentError for a non-unit input.
  CooperationFrames(const dq::Quaternion& r_Tv_M, const dq::DualQuaternion& x_H0_M, const dq::DualQuaternion& x_R0_T,
                    Posture posture);
  /// Lines 6–7: the (virtual) hand in the virtual torso frame, the reference the robot law (5.2) uses with x_task.
  dq::DualQuaternion hand_in_torso(const dq::DualQuaternion& x_H_M) const;

  const dq::DualQuaternion& x_H0_Tv() const { return x_H0_Tv_; }
  const dq::DualQuaternion& x_Hv0_H0() const { return x_Hv0_H0_; }

 private:
  dq::DualQuaternion x_H0_M_, x_H0_Tv_, x_Hv0_H0_;
};

/// r_x,π: the face-to-face inversion of algorithm C.1, line 3.
dq::Quaternion r_inv(Posture p);

}  // namespace duet::hrc
