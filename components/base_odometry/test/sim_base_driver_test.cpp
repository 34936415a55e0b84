// SPDX-License-Identifier: Apache-2.0
#include "drivers/sim/sim_base_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "duet/error.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "duet/testing/compare.hpp"

namespace duet::components {
namespace {

using duet::rt::MonoTime;

constexpr std::int64_t kMs = 1000000;

TEST(SimBaseDriver, DifferentialBaseFollowsAnArcAndNeverSlides) {
  const kin::DifferentialDriveBase model(0.1, 0.2);
  SimBaseDriver d(config::SimBaseSettings{}, Vector3d::Zero(), &model, VectorXq(Eigen::Vector2d(10, 10)));
  Vector3d pose;
  VectorXq u;
  d.read(MonoTime(1000 * kMs), pose, u);
  d.write(MonoTime(1000 * kMs), VectorXq(Eigen::Vector2d(6.0, 2.0)));  // v = 0.4 m/s, φ̇ = 1 rad/s: a circle of radius 0.4
  d.read(MonoTime(1000 * kMs + static_cast<std::int64_t>(M_PI * 1e9)), pose, u);  // half a turn
  EXPECT_NEAR(pose[0], 0.0, 1e-6);
  EXPECT_NEAR(pose[1], 0.8, 1e-6);
  EXPECT_NEAR(pose[2], M_PI, 1e-6);
}

// The fault knob of the driver contract: faults from fault_at_s after the first activation for fault_for_s;
// activation is refused inside the window and succeeds after it, from the measured pose at rest; bad values refused.
TEST(SimBaseDriver, TheFaultKnobFaultsReadWriteAndActivationInItsWindowOnly) {
  config::SimBaseSettings s;
  s.set_fault_at_s(1.0);
  s.set_fault_for_s(0.5);
  SimBaseDriver d(s, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1)));
  Vector3d pose;
  VectorXq u;
  EXPECT_TRUE(d.activate(MonoTime(100 * kMs)).is_ok());
  EXPECT_TRUE(d.write(MonoTime(100 * kMs), VectorXq(Vector3d(0.5, 0, 0))).is_ok());
  EXPECT_TRUE(d.read(MonoTime(900 * kMs), pose, u).is_ok());
  const rt::DriverStatus f = d.read(MonoTime(1100 * kMs), pose, u);
  EXPECT_TRUE(f.is_fault());
  EXPECT_NE(std::string(f.reason).find("simulated fault"), std::string::npos) << f.reason;
  EXPECT_TRUE(d.write(MonoTime(1100 * kMs), VectorXq(Vector3d(0.5, 0, 0))).is_fault());
  d.deactivate(MonoTime(1100 * kMs));
  const double x_stopped = pose[0];
  EXPECT_TRUE(d.activate(MonoTime(1400 * kMs)).is_fault());
  EXPECT_TRUE(d.activate(MonoTime(1600 * kMs)).is_ok());
  EXPECT_TRUE(d.read(MonoTime(2000 * kMs), pose, u).is_ok());
  EXPECT_NEAR(pose[0], x_stopped, 1e-9) << "at rest since the fault";
  EXPECT_EQ(u.norm(), 0.0);
  config::SimBaseSettings bad;
  bad.set_fault_at_s(std::nan(""));
  EXPECT_THROW(SimBaseDriver(bad, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1))), ConfigError);
}

TEST(SimBaseDriver, LimitsLatencyAndDropsAct) {
  config::SimBaseSettings s;
  s.set_latency_s(0.1);
  SimBaseDriver d(s, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1)));
  Vector3d pose;
  VectorXq u;
  d.read(MonoTime(1000 * kMs), pose, u);
  d.write(MonoTime(1000 * kMs), VectorXq(Vector3d(5.0, 0, 0)));  // clamped to 1 m/s, applied after 100 ms
  d.read(MonoTime(1050 * kMs), pose, u);
  EXPECT_EQ(pose[0], 0.0);
  d.read(MonoTime(1600 * kMs), pose, u);
  EXPECT_NEAR(pose[0], 0.5, 1e-3);
  config::SimBaseSettings lossy;
  lossy.set_drop_probability(1.0);
  SimBaseDriver l(lossy, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1)));
  l.read(MonoTime(0), pose, u);
  l.write(MonoTime(0), VectorXq(Vector3d(1, 0, 0)));
  l.read(MonoTime(1000 * kMs), pose, u);
  EXPECT_EQ(pose[0], 0.0);
  config::SimBaseSettings bad;
  bad.set_noise_std(-1);
  DUET_EXPECT_THROWS_MESSAGE(SimBaseDriver(bad, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1))), ConfigError,
                             "sim.noise_std: -1");
  // Issue #11, class 3: a noise that turns the pose into inf/NaN is refused.
  bad.set_noise_std(1e308);
  DUET_EXPECT_THROWS_MESSAGE(SimBaseDriver(bad, Vector3d::Zero(), nullptr, VectorXq(Vector3d(1, 1, 1))), ConfigError,
                             "sim.noise_std: 1e+308, expected 0..0.1 m");
}

TEST(SimBaseDriver, TheLoopAllocatesNothing) {
  const kin::DifferentialDriveBase model(0.1, 0.2);
  config::SimBaseSettings s;
  s.set_noise_std(1e-3);
  SimBaseDriver d(s, Vector3d::Zero(), &model, VectorXq(Eigen::Vector2d(10, 10)));
  Vector3d pose;
  VectorXq u(2), cmd(Eigen::Vector2d(1, 2));
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 5000; ++i) {
    d.write(MonoTime(i * kMs), cmd);
    d.read(MonoTime(i * kMs), pose, u);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace duet::components
