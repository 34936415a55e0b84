// SPDX-License-Identifier: Apache-2.0
#pragma once
// `driver: mujoco` for a base: duet_mujoco_world simulates it as a planar joint set (x, y slides and a yaw hinge on
// the floor, with the base's mass) servoed to world-frame rates. A differential base's wheel rates [ω_r ω_l] are
// turned into (v cos φ, v sin φ, ω) here — no sideways rate is ever commanded, which is how the wheels' constraint
// (4.12) enters — and the measured rates back into wheel rates. World gone → fault, as the arm's driver.
#include "../../base_core.hpp"
#include "duet/physics/world_link.hpp"

namespace duet::components {

class MujocoBaseDriver final : public BaseDriver {
 public:
  /// `diff` null: holonomic ([ẋ ẏ φ̇] in the world).
  MujocoBaseDriver(const config::MujocoDriverSettings& s, const std::string& instance, int domain, double rate_hz,
                   const kin::DifferentialDriveBase* diff);
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& inputs) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;

 private:
  physics::WorldLink link_;
  const kin::DifferentialDriveBase* diff_;
  physics::SlotState state_;
  double phi_{0};
};

}  // namespace duet::components
