// SPDX-License-Identifier: Apache-2.0
#include "duet/hrc/ball_in_hoop_calibration.hpp"

#include "duet/hrc/cooperation_frames.hpp"

namespace duet::hrc {

BallInHoopCalibration calibrate_ball_in_hoop(const BallInHoopMeasures& m, const dq::DualQuaternion& x_R0_T) {
  dq::require_unit(m.x_R0_M, "x_R0^M (marker on the robot hand)");
  dq::require_unit(m.x_elbow_M, "x_elbow^M (marker on the elbow)");
  dq::require_unit(m.x_wrist_M, "x_wrist^M (marker on the wrist)");
  dq::require_unit(m.x_H0_M, "x_H0^M (marker on the object, arm in its initial configuration)");
  dq::require_unit(m.x_Htask_M, "x_Htask^M (object at the desired place relative to the hoop)");
  dq::require_unit(x_R0_T, "x_R0^T (robot hand in its torso frame)");
  BallInHoopCalibration c;
  c.x_T_M = m.x_R0_M * dq::conj(x_R0_T);      // (C.4)
  c.x_task = dq::conj(m.x_R0_M) * m.x_Htask_M;  // (C.6)
  c.x_wrist_H = dq::conj(m.x_H0_M) * m.x_wrist_M;  // (C.5)
  c.x_elbow_T = dq::conj(c.x_T_M) * m.x_elbow_M;
  return c;
}

}  // namespace duet::hrc
