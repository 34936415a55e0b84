// SPDX-License-Identifier: Apache-2.0
#pragma once
// The broom task of examples 3.1 and 3.4–3.5: two KUKA LWR 4 holding a broom keep their relative pose fixed
// while the absolute pose goes x_a0 → x_a0 ⊗ x_motion → x_a0, x_motion = cos(π/16) + j sin(π/16)
// (a π/8 turn about the torso's y axis, applied with the decompositional product so that it is expressed in
// the torso frame whatever the grasp). Run once with the augmented law (3.56) and once with the prioritized
// law (3.57, relative first); the thesis reports relative-translation transients of 2.7 cm vs ~1 mm and
// relative-angle transients of 0.4° vs 0.025°.
#include <string>
#include <vector>

#include "duet/ctrl/task_solver.hpp"
#include "duet/kin/whole_body.hpp"

namespace duet::scen {

enum class BroomLaw { kAugmented, kPrioritized };

struct BroomOptions {
  std::string body_file;  ///< a two-arm body (config/robots/broom_two_lwr4.yaml)
  VectorXq q_left;        ///< initial configurations (empty = Duet's default grasp)
  VectorXq q_right;
  /// λ of both laws. The thesis uses 0.5 (example 3.5) without saying how its discrete law was sampled; with
  /// (3.55) applied literally, 0.5 moves 11° per step and second-order effects dominate both laws, so Duet's
  /// default is 0.1 (still converging in ~100 steps).
  double gain{0.1};
  int steps_per_phase{200};   ///< control steps towards each of the two absolute references
  /// Use the thesis's approximate absolute Jacobian (3.20) instead of the exact one (for comparison).
  bool thesis_absolute_jacobian{false};
  /// Joints of each arm the controller may move (the rest are held still). 7 = the thesis set-up. With fewer
  /// than 6 per arm the 12 task constraints exceed the 2·n DOF and the two laws really differ (see README).
  int active_joints_per_arm{7};
};

struct BroomSample {
  int step;
  Vector8d x_r, x_a, x_a_desired;
  Vector3d relative_translation;      ///< p_r in arm 2's effector frame (m)
  double relative_angle;              ///< rotation angle of x_r (rad)
  double translation_deviation;       ///< ‖p_r − p_r0‖ (m)
  Vector3d translation_deviation_xyz; ///< per axis (m)
  double angle_deviation;             ///< angle of r_r0* r_r (rad)
  double absolute_error;              ///< ‖vec8(x_a,d − x_a)‖
};

struct BroomRun {
  BroomLaw law;
  std::vector<BroomSample> samples;
  double peak_translation_deviation{0};  ///< m
  double peak_angle_deviation{0};        ///< rad
  double final_absolute_error{0};
};

/// Runs the task with one law. Throws ConfigError/ModelError for a bad body file or configuration sizes.
BroomRun run_broom(const BroomOptions& options, BroomLaw law);

/// Duet's default initial grasp for broom_two_lwr4.yaml (documented in the README).
void default_broom_configuration(VectorXq& q_left, VectorXq& q_right);

/// Writes <dir>/broom_<law>.csv for both runs and, if gnuplot is on the PATH, PNG plots like figures 26–29.
/// Returns the list of files written. Throws duet::Error when the directory cannot be written.
std::vector<std::string> write_broom_report(const BroomRun& augmented, const BroomRun& prioritized,
                                            const std::string& dir);

}  // namespace duet::scen
