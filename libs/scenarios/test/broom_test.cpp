// SPDX-License-Identifier: Apache-2.0
#include "duet/scenarios/broom.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>

#include "duet/testing/paths.hpp"

namespace duet::scen {
namespace {

BroomOptions options() {
  BroomOptions o;
  o.body_file = duet::testing::source_path("config/robots/broom_two_lwr4.yaml");
  return o;
}

TEST(Broom, PrioritizedLawKeepsTheRelativePoseTenTimesBetterWhenTasksCompete_Example3_4_3_5) {
  // Wrists held (5 joints per arm): the 12 task constraints exceed the 10 DOF, so the augmented law (3.56)
  // trades relative accuracy for absolute tracking while the prioritized law (3.57) protects x_r. The thesis
  // reports 2.7 cm vs ~1 mm and 0.4° vs 0.025°; Duet asserts the 10× ordering.
  BroomOptions o = options();
  o.active_joints_per_arm = 5;
  const BroomRun aug = run_broom(o, BroomLaw::kAugmented);
  const BroomRun pri = run_broom(o, BroomLaw::kPrioritized);
  EXPECT_GT(aug.peak_translation_deviation, 10.0 * pri.peak_translation_deviation)
      << "augmented " << aug.peak_translation_deviation << " m, prioritized " << pri.peak_translation_deviation;
  EXPECT_GT(aug.peak_angle_deviation, 10.0 * pri.peak_angle_deviation)
      << "augmented " << aug.peak_angle_deviation << " rad, prioritized " << pri.peak_angle_deviation;
  EXPECT_GT(aug.peak_translation_deviation, 1e-2);  // a real centimetre-scale transient, like the thesis's
  EXPECT_LT(pri.peak_translation_deviation, 2e-3);
  // Both still end the cycle back near x_a0 (the prioritized law only as far as the null space allows).
  EXPECT_LT(aug.final_absolute_error, 0.05);
}

TEST(Broom, WithSevenJointsPerArmBothLawsKeepTheRelativePoseAlike_Example3_4) {
  // 14 DOF ≥ 12 constraints and exact Jacobians: the augmented least-squares solution decouples into the two
  // tasks (range [J_a; J_r] = range J_a × range J_r), so to first order it keeps x_r exactly like the
  // prioritized law. What is left are second-order effects of finite steps, of the same size for both.
  const BroomRun aug = run_broom(options(), BroomLaw::kAugmented);
  const BroomRun pri = run_broom(options(), BroomLaw::kPrioritized);
  EXPECT_LT(aug.final_absolute_error, 1e-6);
  EXPECT_LT(pri.final_absolute_error, 1e-2);  // slower: the thesis notes it too (fig. 27)
  EXPECT_LT(aug.peak_translation_deviation, 5e-3);
  EXPECT_LT(pri.peak_translation_deviation, 5e-3);
  const BroomSample& mid = aug.samples[static_cast<std::size_t>(options().steps_per_phase - 1)];
  EXPECT_LT((mid.x_a - mid.x_a_desired).norm(), 1e-6);  // x_a reached x_a0 ⊗ x_motion: a real π/8 turn
}

TEST(Broom, BadBodyFileIsAConfigError) {
  BroomOptions o = options();
  o.body_file = "/nonexistent.yaml";
  EXPECT_THROW(run_broom(o, BroomLaw::kAugmented), ConfigError);
}

}  // namespace
}  // namespace duet::scen
