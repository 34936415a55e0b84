// SPDX-License-Identifier: Apache-2.0
#include "drivers/sim/sim_arm_driver.hpp"

#include <gtest/gtest.h>

#include "duet/kin/robot_description.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"

namespace duet::components {
namespace {

using duet::rt::MonoTime;

constexpr std::int64_t kMs = 1000000;
kin::SerialChain lwr4() { return kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml")); }

TEST(SimArmDriver, IntegratesRatesAndRespectsVelocityAndPositionLimits) {
  const kin::SerialChain arm = lwr4();
  SimArmDriver d(config::SimArmSettings{});
  d.configure(arm, VectorXq::Zero(7));
  VectorXq v = VectorXq::Zero(7), q, qd;
  v[0] = 0.5;
  v[1] = 100.0;  // far above the 1.92 rad/s limit: clamped
  d.write(MonoTime(1000 * kMs), v);
  d.read(MonoTime(1000 * kMs), q, qd);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  d.read(MonoTime(1200 * kMs), q, qd);
  EXPECT_NEAR(q[0], 0.1, 1e-9);
  EXPECT_NEAR(qd[1], 1.92, 1e-12);
  d.read(MonoTime(3000 * kMs), q, qd);
  EXPECT_NEAR(q[1], 2.094, 1e-12);  // stopped at the upper limit
  EXPECT_EQ(qd[1], 0.0);
  d.deactivate({});
  d.read(MonoTime(3100 * kMs), q, qd);
  EXPECT_TRUE(qd.isZero());
}

TEST(SimArmDriver, LatencyDelaysCommandsAndDropsLoseThem) {
  const kin::SerialChain arm = lwr4();
  config::SimArmSettings s;
  s.set_latency_s(0.05);
  SimArmDriver d(s);
  d.configure(arm, VectorXq::Zero(7));
  VectorXq v = VectorXq::Zero(7), q, qd;
  v[0] = 1.0;
  d.write(MonoTime(1000 * kMs), v);
  d.read(MonoTime(1040 * kMs), q, qd);
  EXPECT_EQ(q[0], 0.0);  // not yet applied
  d.read(MonoTime(1150 * kMs), q, qd);
  EXPECT_NEAR(q[0], 0.1, 1e-9);  // applied from 1050 ms on
  config::SimArmSettings lossy;
  lossy.set_drop_probability(1.0);
  SimArmDriver l(lossy);
  l.configure(arm, VectorXq::Zero(7));
  l.write(MonoTime(1000 * kMs), v);
  l.read(MonoTime(2000 * kMs), q, qd);
  EXPECT_EQ(q[0], 0.0);
}

TEST(SimArmDriver, BadKnobsAreConfigErrorsAndTheLoopAllocatesNothing) {
  config::SimArmSettings s;
  s.set_drop_probability(1.5);
  DUET_EXPECT_THROWS_MESSAGE(SimArmDriver{s}, ConfigError, "sim.drop_probability", "1.5");
  // Issue #11, class 3: a noise that turns joint angles into inf/NaN is refused.
  config::SimArmSettings huge;
  huge.set_noise_std(1e308);
  DUET_EXPECT_THROWS_MESSAGE(SimArmDriver{huge}, ConfigError, "sim.noise_std: 1e+308, expected 0..0.1 rad");
  const kin::SerialChain arm = lwr4();
  config::SimArmSettings noisy;
  noisy.set_noise_std(1e-3);
  noisy.set_latency_s(0.01);
  SimArmDriver d(noisy);
  d.configure(arm, VectorXq::Zero(7));
  VectorXq v = VectorXq::Constant(7, 0.1), q(7), qd(7);
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 5000; ++i) {
    d.write(MonoTime(i * kMs), v);
    d.read(MonoTime(i * kMs), q, qd);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace duet::components
