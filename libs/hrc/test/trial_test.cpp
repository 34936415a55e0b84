// SPDX-License-Identifier: Apache-2.0
// Table 7's criteria and the ballistic drop against cases computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/error.hpp"
#include "duet/hrc/ball_in_hoop_trial.hpp"

namespace duet::hrc {
namespace {

dq::DualQuaternion at(double x, double y, double z) { return dq::from_translation(Vector3d(x, y, z)); }

// The hoop at the origin, x_task = the ball 0.1 m above it: the person's hand approaches from 10 cm away.
std::vector<TrialSample> approach(double final_offset_x, double vx_at_end = 0) {
  std::vector<TrialSample> v;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i, s = std::max(0.0, 1.0 - i / 10.0);
    double x = final_offset_x + 0.1 * s;
    if (i == 20) x += vx_at_end * 0.1;
    v.push_back({t, at(x, 0, 0.1), at(0, 0, 0)});
  }
  return v;
}

TEST(BallInHoopTrial, ABallDroppedAboveTheHoopIsAccomplishedAndTheCooperationEffective) {
  const TrialScore s = score_trial(approach(0.0), 2.0, at(0, 0, 0.1));
  EXPECT_TRUE(s.opened);
  EXPECT_TRUE(s.accomplished);
  EXPECT_NEAR(s.miss, 0.0, 1e-12);
  EXPECT_TRUE(s.robot_role);
  EXPECT_TRUE(s.human_good);
  EXPECT_TRUE(s.effective);
  EXPECT_NEAR(s.t_enter, 0.7, 1e-9);  // 0.1·(1 − i/10) < 0.04 first at i = 7
}

TEST(BallInHoopTrial, TheDropCarriesTheHandsVelocity) {
  // Released 0.1 m above the hoop moving at 0.5 m/s along x: t = √(2·0.1/9.81) = 0.1428 s, 7.14 cm further.
  const TrialScore s = score_trial(approach(0.0, 0.5), 2.0, at(0, 0, 0.1));
  const double t = std::sqrt(2 * 0.1 / 9.81);
  EXPECT_NEAR(s.miss, 0.05 + 0.5 * t, 1e-9);  // it was 5 cm off at the opening, then flew on
  EXPECT_FALSE(s.accomplished);               // 0.121 m > 0.06 + 0.02
}

TEST(BallInHoopTrial, OnTheBorderCountsBelowTheHoopDoesNot) {
  EXPECT_TRUE(score_trial(approach(0.079), 2.0, at(0, 0, 0.1)).accomplished);   // hits the border
  EXPECT_FALSE(score_trial(approach(0.081), 2.0, at(0, 0, 0.1)).accomplished);  // misses
  std::vector<TrialSample> low = approach(0.0);
  for (auto& m : low) m.x_H = at(dq::translation(m.x_H).vec3().x(), 0, -0.05);
  const TrialScore s = score_trial(low, 2.0, at(0, 0, 0.1));
  EXPECT_FALSE(s.accomplished);
  EXPECT_EQ(s.miss, -1);
}

TEST(BallInHoopTrial, LeavingTheZoneIsNotAGoodPerformanceAndARobotFarOffIsNotItsRole) {
  std::vector<TrialSample> v = approach(0.0);
  v[15].x_H = at(0.06, 0, 0.1);  // out of the zone once, after entering
  const TrialScore out = score_trial(v, 2.0, at(0, 0, 0.1));
  EXPECT_FALSE(out.human_good);
  EXPECT_DOUBLE_EQ(out.t_left, v[15].t);  // where and how far, for a failing scenario's message
  EXPECT_NEAR(out.farthest, 0.06, 1e-12);
  EXPECT_GT(out.entry_gap, 0);
  EXPECT_LT(out.entry_gap, 0.04);
  // A hoop 10 cm sideways of where x_task wants it (error ½·0.1 = 0.05 > 0.02): not its role, nor effective.
  std::vector<TrialSample> w = approach(0.0);
  for (auto& m : w) m.x_R = at(0, 0.1, 0);
  const TrialScore s = score_trial(w, 2.0, at(0, 0, 0.1));
  EXPECT_FALSE(s.robot_role);
  EXPECT_FALSE(s.effective);
  // Never opened: no drop, not accomplished.
  const TrialScore n = score_trial(approach(0.0), -1, at(0, 0, 0.1));
  EXPECT_FALSE(n.opened);
  EXPECT_FALSE(n.accomplished);
  EXPECT_TRUE(n.effective);
  EXPECT_EQ(n.t_left, -1);  // it stayed
  EXPECT_LT(n.farthest, 0.04);
}

TEST(BallInHoopTrial, NaNAndBadTimesNeverScore) {
  std::vector<TrialSample> v = approach(0.0);
  for (auto& m : v) m.x_H = dq::DualQuaternion::from_vec8(Vector8d::Constant(std::nan("")));
  const TrialScore s = score_trial(v, 2.0, at(0, 0, 0.1));
  EXPECT_FALSE(s.robot_role);
  EXPECT_FALSE(s.human_good);
  EXPECT_FALSE(s.accomplished);
  std::vector<TrialSample> back = approach(0.0);
  back[3].t = back[2].t;
  EXPECT_THROW(score_trial(back, 2.0, at(0, 0, 0.1)), ArgumentError);
  EXPECT_THROW(score_trial({}, 2.0, at(0, 0, 0.1)), ArgumentError);
}

}  // namespace
}  // namespace duet::hrc
