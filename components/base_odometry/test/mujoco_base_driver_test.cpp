// SPDX-License-Identifier: Apache-2.0
// The `mujoco` base driver against a real world core on its bus (in process, stepped by the test on a simulated
// clock): a differential base's wheel rates follow an arc without sliding sideways (the driver never commands a
// sideways rate; the servo holds the rest), the measured inputs come back as wheel rates, a world that stops stepping
// is a fault naming it, and a world that is not there is a fault at activation.
#include "drivers/mujoco/mujoco_base_driver.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "duet/physics/world.hpp"
#include "duet/testing/paths.hpp"

namespace duet::components {
namespace {

using duet::rt::MonoTime;

constexpr std::int64_t kMs = 1000000;

TEST(MujocoBaseDriver, WheelRatesFollowAnArcWithoutSliding) {
  const std::string bus = "/duet.test_base." + std::to_string(::getpid());
  physics::World world(testing::source_path("config/worlds/mobile_pouring.yaml"), bus);  // base: r 0.1 m, b 0.2 m
  const kin::DifferentialDriveBase model(0.1, 0.2);
  config::MujocoDriverSettings s;
  s.set_bus(bus);
  MujocoBaseDriver d(s, "base", 0, 1000, &model);
  std::int64_t t = 1000 * kMs;
  world.step(t);
  ASSERT_TRUE(d.activate(MonoTime(t)).is_ok()) << d.activate(MonoTime(t)).reason;
  Vector3d pose;
  VectorXq u = VectorXq::Zero(2);
  ASSERT_TRUE(d.read(MonoTime(t), pose, u).is_ok());
  // ω_r 3, ω_l 1 rad/s: v = 0.2 m/s, φ̇ = 0.5 rad/s — a circle of radius 0.4 m; a quarter turn in π s.
  double max_side = 0;  // |measured − commanded| wheel rates
  for (int k = 0; k < static_cast<int>(M_PI * 1000); ++k) {
    t += kMs;
    ASSERT_TRUE(d.write(MonoTime(t), VectorXq(Eigen::Vector2d(3.0, 1.0))).is_ok());
    world.step(t);
    ASSERT_TRUE(d.read(MonoTime(t), pose, u).is_ok());
    // After the start: the servo catches up the position lag of the velocity step (a 0.2 m/s overshoot decaying
    // over ~1 s, what a PD on an integrated set-point does), then tracks.
    if (k > 1500) max_side = std::max(max_side, std::abs(u[0] - 3.0) + std::abs(u[1] - 1.0));
  }
  std::printf("[ measured ] quarter turn: pose (%.4f, %.4f, %.4f) vs (0.4, 0.4, pi/2); wheel-rate error after 1.5 s <= %.4f rad/s\n",
              pose[0], pose[1], pose[2], max_side);
  EXPECT_NEAR(pose[0], 0.4, 0.02);
  EXPECT_NEAR(pose[1], 0.4, 0.02);
  EXPECT_NEAR(pose[2], M_PI / 2, 0.02);
  EXPECT_LT(max_side, 0.03) << "measured wheel rates come back as commanded";
  // The world stops stepping: the driver notices within its limit (20 ms) and names the world.
  const rt::DriverStatus f = d.read(MonoTime(t + 25 * kMs), pose, u);
  EXPECT_TRUE(f.is_fault());
  EXPECT_NE(std::string(f.reason).find("silent"), std::string::npos) << f.reason;
}

TEST(MujocoBaseDriver, NoWorldIsAFaultAtActivation) {
  config::MujocoDriverSettings s;
  s.set_bus("/duet.test_none." + std::to_string(::getpid()));
  MujocoBaseDriver d(s, "base", 0, 1000, nullptr);
  const rt::DriverStatus a = d.activate(MonoTime(kMs));
  EXPECT_TRUE(a.is_fault());
  EXPECT_NE(std::string(a.reason).find("no physics world"), std::string::npos) << a.reason;
}

}  // namespace
}  // namespace duet::components
