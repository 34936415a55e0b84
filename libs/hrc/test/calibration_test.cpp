// SPDX-License-Identifier: Apache-2.0
// Appendix C: algorithm C.1 reproduces the operator's motion in the robot's torso frame for a tracker rotated by
// (C.3) and translated anywhere (the invariance the appendix claims); algorithm C.2 / (C.4)–(C.6) recover a known
// tracker placement and the task from synthetic measures.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/hrc/ball_in_hoop_calibration.hpp"
#include "duet/hrc/cooperation_frames.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/random.hpp"

using namespace duet;
using dq::DualQuaternion;
using dq::Quaternion;

namespace {

const double kPi = std::acos(-1.0);
// r_T^M = r_x,(−π/2): the tracker on the robot's left (C.3).
const Quaternion kRxMinusHalfPi = dq::rotation(-kPi / 2, Vector3d(1, 0, 0));

// Equal as rigid motions: x and −x are the same pose (double cover).
::testing::AssertionResult same_pose(const DualQuaternion& a, const DualQuaternion& b, double tol) {
  if (duet::testing::compare_dq(a, b, tol)) return ::testing::AssertionSuccess();
  return duet::testing::compare_dq(a, DualQuaternion::from_vec8(-b.vec8()), tol);
}

// What the robot should be told: its initial hand pose moved by the operator's hand motion since the start, both
// the translation and the rotation taken in torso axes, then the posture's inversion.
DualQuaternion expected(const DualQuaternion& x_R0_T, const DualQuaternion& x_H0_T, const DualQuaternion& x_H_T,
                        hrc::Posture posture) {
  const Quaternion dr = dq::rotation(x_H_T) * dq::conj(dq::rotation(x_H0_T));
  const Quaternion dp = dq::translation(x_H_T) - dq::translation(x_H0_T);
  return dq::from_rotation_translation(dr * dq::rotation(x_R0_T) * hrc::r_inv(posture), dq::translation(x_R0_T) + dp);
}

}  // namespace

TEST(CooperationFrames, ReproducesTheOperatorsMotionInTheTorsoFrameWhereverTheTrackerStands_AlgorithmC1) {
  duet::testing::Rng rng;
  SCOPED_TRACE(rng.describe());
  for (const hrc::Posture posture : {hrc::Posture::kMimicking, hrc::Posture::kFacing}) {
    for (int trial = 0; trial < 50; ++trial) {
      const DualQuaternion x_R0_T = rng.unit_dual_quaternion(0.6);
      const DualQuaternion x_H0_T = rng.unit_dual_quaternion(2.0);  // the person's hand, not on the robot's
      const DualQuaternion x_H_T = rng.unit_dual_quaternion(0.3) * x_H0_T;  // moved since
      // Two trackers, both rotated by (C.3), translated differently (metres apart): the same reference.
      DualQuaternion ref[2];
      for (int k = 0; k < 2; ++k) {
        const DualQuaternion x_T_M = dq::from_rotation_translation(kRxMinusHalfPi, Quaternion::pure(rng.vector3(5.0)));
        const hrc::CooperationFrames frames(kRxMinusHalfPi, x_T_M * x_H0_T, x_R0_T, posture);
        ref[k] = frames.hand_in_torso(x_T_M * x_H_T);
        ASSERT_TRUE(same_pose(ref[k], expected(x_R0_T, x_H0_T, x_H_T, posture), 1e-12)) << "trial " << trial;
        // At the start the robot is told where it already is (mimicking) or that pose turned to face the person.
        ASSERT_TRUE(same_pose(frames.hand_in_torso(x_T_M * x_H0_T), x_R0_T * dq::dq_of(hrc::r_inv(posture)), 1e-12));
      }
      EXPECT_TRUE(same_pose(ref[0], ref[1], 1e-12));
    }
  }
}

TEST(CooperationFrames, AWrongTrackerRotationMovesTheRobotAlongTheWrongAxes) {
  // The test above could fail: with r_Tv^M = 1 instead of (C.3) a hand moving up moves the robot sideways.
  const DualQuaternion x_T_M = dq::from_rotation_translation(kRxMinusHalfPi, Quaternion::pure(Vector3d(1, 2, 3)));
  const DualQuaternion x_H0_T = dq::from_translation(Vector3d(0.5, 0, 0));
  const DualQuaternion x_H_T = dq::from_translation(Vector3d(0.5, 0, 0.1));  // 10 cm up
  const DualQuaternion x_R0_T = dq::from_translation(Vector3d(0.3, 0.2, 0));
  const hrc::CooperationFrames right(kRxMinusHalfPi, x_T_M * x_H0_T, x_R0_T, hrc::Posture::kMimicking);
  const hrc::CooperationFrames wrong(Quaternion::identity(), x_T_M * x_H0_T, x_R0_T, hrc::Posture::kMimicking);
  const Quaternion p_right = dq::translation(right.hand_in_torso(x_T_M * x_H_T));
  const Quaternion p_wrong = dq::translation(wrong.hand_in_torso(x_T_M * x_H_T));
  EXPECT_NEAR(p_right.z, 0.1, 1e-12);
  EXPECT_NEAR(p_right.y, 0.2, 1e-12);
  EXPECT_GT(std::abs(p_wrong.y - 0.2), 0.09);  // the motion went along the tracker's own axis
}

TEST(BallInHoopCalibration, RecoversAKnownTrackerPlacementAndTheTask_AlgorithmC2) {
  duet::testing::Rng rng(7);
  SCOPED_TRACE(rng.describe());
  for (int trial = 0; trial < 50; ++trial) {
    const DualQuaternion x_T_M = rng.unit_dual_quaternion(3.0);  // the unknown the calibration finds
    const DualQuaternion x_R0_T = rng.unit_dual_quaternion(0.6);  // the robot hand, from its kinematics
    const DualQuaternion x_elbow_T = rng.unit_dual_quaternion(0.8), x_wrist_T = rng.unit_dual_quaternion(0.8);
    const DualQuaternion x_H0_T = rng.unit_dual_quaternion(0.8), x_Htask_T = rng.unit_dual_quaternion(0.8);
    hrc::BallInHoopMeasures m;
    m.x_R0_M = x_T_M * x_R0_T;
    m.x_elbow_M = x_T_M * x_elbow_T;
    m.x_wrist_M = x_T_M * x_wrist_T;
    m.x_H0_M = x_T_M * x_H0_T;
    m.x_Htask_M = x_T_M * x_Htask_T;
    const hrc::BallInHoopCalibration c = hrc::calibrate_ball_in_hoop(m, x_R0_T);
    ASSERT_TRUE(same_pose(c.x_T_M, x_T_M, 1e-12)) << trial;                           // (C.4)
    ASSERT_TRUE(same_pose(c.x_task, dq::conj(x_R0_T) * x_Htask_T, 1e-12)) << trial;   // (C.6): ball w.r.t. hoop
    ASSERT_TRUE(same_pose(c.x_wrist_H, dq::conj(x_H0_T) * x_wrist_T, 1e-12)) << trial;  // (C.5)
    ASSERT_TRUE(same_pose(c.x_elbow_T, x_elbow_T, 1e-12)) << trial;
    // The task reached: a hand at x_R0 x_task is where the ball was placed.
    ASSERT_TRUE(same_pose(x_R0_T * c.x_task, x_Htask_T, 1e-12));
  }
}

TEST(BallInHoopCalibration, AMeasureThatIsNotARigidMotionIsNamed) {
  hrc::BallInHoopMeasures m{DualQuaternion::identity(), DualQuaternion::identity(), DualQuaternion::identity(),
                            DualQuaternion::identity(), DualQuaternion::identity()};
  m.x_wrist_M.p.w = 2;  // not unit
  DUET_EXPECT_THROWS_MESSAGE(hrc::calibrate_ball_in_hoop(m, DualQuaternion::identity()), ArgumentError, "x_wrist^M", "unit");
  m.x_wrist_M = DualQuaternion::identity();
  m.x_H0_M.d.x = std::nan("");
  DUET_EXPECT_THROWS_MESSAGE(hrc::calibrate_ball_in_hoop(m, DualQuaternion::identity()), ArgumentError, "x_H0^M");
  DUET_EXPECT_THROWS_MESSAGE(hrc::CooperationFrames(Quaternion{0, 0, 0, 0}, DualQuaternion::identity(), DualQuaternion::identity(),
                                                    hrc::Posture::kMimicking),
                             ArgumentError, "r_Tv^M");
}
