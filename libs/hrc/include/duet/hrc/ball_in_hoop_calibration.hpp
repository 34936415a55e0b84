// SPDX-License-Identifier: Apache-2.0
#pragma once
// Algorithm C.2 (appendix C.3): the one-off calibration of the ball-in-the-hoop experiment. The marker is put, in
// turn, on the robot hand, the person's elbow, wrist and the grasped object (the ball); then the ball is placed where
// it should be with respect to the hoop. From those five measures in the tracker's frame M and the robot hand's
// pose in its torso frame at the first one:
//   x_T^M     = x_R0^M (x_R0^T)*      (C.4)   where the robot's torso is for the tracker
//   x_task    = (x_R0^M)* x_Htask^M   (C.6)   the ball relative to the hoop (the robot hand)
//   x_wrist^H = (x_H0^M)* x_wrist^M   (C.5)   the wrist relative to the grasped object, constant
// and, for the human arm model (table 5, x_H = x_elbow x_wrist^elbow x_H^wrist), the elbow in the torso frame
//   x_elbow^T = (x_T^M)* x_elbow^M.
#include "duet/dq/dual_quaternion.hpp"

namespace duet::hrc {

struct BallInHoopMeasures {
  dq::DualQuaternion x_R0_M, x_elbow_M, x_wrist_M, x_H0_M, x_Htask_M;
};

struct BallInHoopCalibration {
  dq::DualQuaternion x_T_M, x_task, x_wrist_H, x_elbow_T;
};

/// Throws ArgumentError naming the measure that is not a unit dual quaternion.
BallInHoopCalibration calibrate_ball_in_hoop(const BallInHoopMeasures& m, const dq::DualQuaternion& x_R0_T);

}  // namespace duet::hrc
