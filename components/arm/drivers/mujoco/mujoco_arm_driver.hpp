// SPDX-License-Identifier: Apache-2.0
#pragma once
// `driver: mujoco` — the arm or torso is simulated by duet_mujoco_world (issue #14); this driver is the joint-level
// interface a robot controller would offer: measured q, q̇ from the world's last step, rate commands to its servo
// (libs/physics/world.hpp). World gone, stopped or restarted → fault; activate() finds it again.
#include "../arm_driver.hpp"
#include "duet/physics/world_link.hpp"

namespace duet::components {

class MujocoArmDriver final : public ArmDriver {
 public:
  /// `domain`: the component's DDS domain, which scopes the world's segment. Throws ConfigError on bad settings.
  MujocoArmDriver(const config::MujocoDriverSettings& s, const std::string& instance, int domain, double rate_hz);
  void configure(const kin::SerialChain& chain, const VectorXq& q0) override;
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& qdot) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;

 private:
  std::string bus_, instance_;
  std::int64_t timeout_ns_;
  std::unique_ptr<physics::WorldLink> link_;
  physics::SlotState state_;
};

}  // namespace duet::components
