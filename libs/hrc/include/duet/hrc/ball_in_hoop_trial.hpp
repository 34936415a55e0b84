// SPDX-License-Identifier: Apache-2.0
#pragma once
// One trial of the ball in the hoop (thesis §5.5.4.1) judged by table 7's four criteria, from what the tracker and
// the robot reported: the ball (the person's hand) and the hoop (the robot's hand) over time, and the instant the
// hand opened. The ball then falls: a ballistic drop from the hand's position and velocity at that instant to the
// hoop's horizontal plane.
//   accomplished     the ball hits the border or enters: it lands within hoop_radius + ball_radius of the centre
//   robot's role     the robot hand reached the human hand in a suitable pose: ‖vec(x_H x_task* − x_R)‖ < robot_tolerance
//   human's good     the hand entered the cooperation zone ‖p_Hd − p_H‖ < d_coll (5.8) and stayed in it until it opened
//   effective        both of the last two
#include <vector>

#include "duet/dq/dual_quaternion.hpp"

namespace duet::hrc {

struct TrialSample {
  double t{0};                 ///< s
  dq::DualQuaternion x_H, x_R;  ///< the ball (person's hand) and the hoop (robot's hand), in the robot's frame
};

struct HoopGeometry {
  double hoop_radius{0.06};      ///< m (a miniature basketball hoop)
  double ball_radius{0.02};      ///< m
  double robot_tolerance{0.02};  ///< the robot's role: task-space error at or before the opening
  double d_coll{0.04};           ///< m, (5.8)
  double gravity{9.81};
};

struct TrialScore {
  bool opened{false}, accomplished{false}, robot_role{false}, human_good{false}, effective{false};
  double t_open{-1};       ///< s, -1 when the hand never opened
  double t_enter{-1};      ///< s, first entry into the cooperation zone
  double t_left{-1};       ///< s, the first sample after the entry outside the zone (-1: it stayed)
  double entry_gap{-1};    ///< m, ‖p_Hd − p_H‖ at the entry
  double farthest{-1};     ///< m, the largest ‖p_Hd − p_H‖ after the entry sample, up to the opening (-1: none)
  double miss{-1};         ///< m, landing point to the hoop's centre (-1: no drop, or the ball below the hoop)
  double robot_error{-1};  ///< the smallest ‖vec(x_H x_task* − x_R)‖ up to the opening
};

/// `samples` in time order; `t_open` < 0 when the hand never opened. Throws ArgumentError for fewer than two samples
/// or times that do not increase.
TrialScore score_trial(const std::vector<TrialSample>& samples, double t_open, const dq::DualQuaternion& x_task,
                       const HoopGeometry& g = {});

}  // namespace duet::hrc
