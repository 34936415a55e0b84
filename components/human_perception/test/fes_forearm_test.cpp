// SPDX-License-Identifier: Apache-2.0
// The simulated FES subject's forearm (drivers/fes_forearm.hpp), one test per mechanism the thesis names for its
// subjects' failures (§5.5.4), each of which would fail without that mechanism: flexion only, recruitment dead zone,
// saturation, dead time, fatigue, passive extension against friction (the return limit: a forearm flexed past it
// never comes back), involuntary motion in and out of the plane.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/fes_forearm.hpp"

using duet::components::FesForearm;
using duet::components::FesForearmParams;

namespace {

// Runs `s` seconds at 100 Hz under constant stimulation u from time t0; returns the time reached.
double run(FesForearm& f, double t0, double s, double u) {
  double t = t0;
  f.step(t, u);  // at t0 (no duration: it starts the clock, or continues it)
  for (int i = 0; i < static_cast<int>(std::lround(s * 100)); ++i) f.step(t += 0.01, u);
  return t;
}

TEST(FesForearm, StimulationOnlyFlexesAndExtensionIsPassive) {
  FesForearmParams p;
  p.relaxation_rate = 0.5;
  FesForearm a(p, 1.0), b(p, 1.0), c(p, 1.0);
  run(a, 0, 1, 0.5);
  run(b, 0, 1, -5.0);  // a "negative" stimulation does not exist: as none
  run(c, 0, 1, 0.0);
  EXPECT_GT(a.theta(), 1.0);
  EXPECT_DOUBLE_EQ(b.theta(), c.theta());
  EXPECT_NEAR(c.theta(), std::exp(-0.5), 1e-2);  // relaxing towards full extension at 0.5 (θ − θ_min) per s
}

TEST(FesForearm, BelowTheRecruitmentThresholdNothingFlexes) {
  FesForearmParams p;
  p.relaxation_rate = 0;
  p.recruitment_threshold = 0.3;
  FesForearm below(p, 0.5), above(p, 0.5);
  run(below, 0, 1, 0.25);
  run(above, 0, 1, 0.65);  // a = (0.65 − 0.3) / 0.7 = 0.5: 1 rad/s at gain 2
  EXPECT_DOUBLE_EQ(below.theta(), 0.5);
  EXPECT_NEAR(above.theta(), 1.5, 1e-9);
  p.recruitment_threshold = 0;
  FesForearm no_threshold(p, 0.5);
  run(no_threshold, 0, 1, 0.25);
  EXPECT_GT(no_threshold.theta(), 0.9);
}

TEST(FesForearm, TheStimulationSaturatesAtTheTolerableLevel) {
  FesForearmParams p;
  p.relaxation_rate = 0;
  p.max_stimulation = 0.4;
  FesForearm at_max(p, 0), beyond(p, 0);
  run(at_max, 0, 1, 0.4);
  run(beyond, 0, 1, 10.0);
  EXPECT_DOUBLE_EQ(at_max.theta(), beyond.theta());
  EXPECT_NEAR(beyond.theta(), 0.8, 1e-9);
}

TEST(FesForearm, TheMuscleAnswersAfterItsDeadTime) {
  FesForearmParams p;
  p.relaxation_rate = 0;
  p.dead_time_s = 0.2;
  FesForearm f(p, 0);
  run(f, 0, 0.19, 1.0);
  EXPECT_DOUBLE_EQ(f.theta(), 0.0);
  run(f, 0.19, 0.31, 1.0);
  EXPECT_GT(f.theta(), 0.5);
}

TEST(FesForearm, TheGainFatiguesWhileStimulatedOnly) {
  FesForearmParams p;
  p.fatigue_per_s = 0.05;
  p.relaxation_rate = 2;  // so that the reach limit lies inside the joint range: θ_min + gain · a_max / relaxation
  FesForearm f(p, 0);
  const double t = run(f, 0, 10, 1.0);
  EXPECT_NEAR(f.gain(), 2.0 * std::pow(1 - 0.05 * 0.01, 1000), 1e-9);
  const double tired = f.gain();
  run(f, t, 10, 0.0);
  EXPECT_DOUBLE_EQ(f.gain(), tired);
  EXPECT_LT(f.reach_limit(), FesForearm(p, 0).reach_limit()) << "a fatigued muscle holds the forearm lower";
}

// The thesis: "whenever the human arm left the cooperation zone, it was impossible to return". The forearm on the
// surface: passive extension stops at θ_min + friction / relaxation. Flexed past it, it stays there; without the
// friction it relaxes back down.
TEST(FesForearm, FlexedPastItsReturnLimitTheForearmNeverComesBack) {
  FesForearmParams p;
  p.relaxation_rate = 0.3;
  p.extension_friction = 0.36;
  FesForearm f(p, 1.6);
  EXPECT_NEAR(f.return_limit(), 1.2, 1e-12);
  run(f, 0, 60, 0.0);
  EXPECT_NEAR(f.theta(), 1.2, 1e-3) << "down to the return limit, no lower";
  FesForearm stuck(p, 1.1);
  run(stuck, 0, 60, 0.0);
  EXPECT_DOUBLE_EQ(stuck.theta(), 1.1) << "below it, passive extension cannot move the forearm at all";
  p.extension_friction = 0;
  FesForearm free(p, 1.6);
  run(free, 0, 60, 0.0);
  EXPECT_LT(free.theta(), 0.01);
}

TEST(FesForearm, InvoluntaryMotionMovesTheElbowAndTiltsTheForearmOutOfItsPlane) {
  FesForearmParams p;
  p.relaxation_rate = 0;
  FesForearm still(p, 0.8);
  run(still, 0, 5, 0.0);
  EXPECT_DOUBLE_EQ(still.theta(), 0.8);
  EXPECT_DOUBLE_EQ(still.tilt(), 0.0);
  p.involuntary_std = 0.3;
  p.out_of_plane_std = 0.1;
  p.seed = 4;
  FesForearm moving(p, 0.8), again(p, 0.8);
  double worst = 0;
  for (double t = 0.01; t <= 20; t += 0.01) moving.step(t, 0.0), again.step(t, 0.0), worst = std::max(worst, std::abs(moving.tilt()));
  EXPECT_NE(moving.theta(), 0.8);
  EXPECT_GT(worst, 0.01);
  EXPECT_LE(worst, 0.5);
  EXPECT_DOUBLE_EQ(moving.tilt(), again.tilt()) << "seeded";
}

}  // namespace
