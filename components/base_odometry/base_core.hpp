// SPDX-License-Identifier: Apache-2.0
#pragma once
// The mobile-base core (section 4.2.1): driver + command gate + base model → KinematicState (the base pose
// x_base in the world, its Jacobian — (4.11) on [ẋ ẏ φ̇] or (4.12) on the wheel rates — q = [x y φ], q̇ = the
// inputs) and BaseOdometry. No transport, no clock: the process and duet sim drive it.
#include <memory>
#include <string>
#include <variant>

#include "duet/config/components.pb.h"
#include "duet/kin/mobile_base.hpp"
#include "duet/mw/messages.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/driver.hpp"

namespace duet::components {

/// Driver of a base: inputs in, configuration [x y φ] and input rates out, in the lifecycle every Duet driver follows
/// (rt/driver.hpp: configured by its constructor, activate → read/write → deactivate on rt::MonoTime). `sim` is built
/// in; hardware drivers implement the same interface. read/write: no allocation, no throw.
class BaseDriver : public rt::Driver {
 public:
  virtual rt::DriverStatus read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept = 0;
  virtual rt::DriverStatus write(rt::MonoTime now, const VectorXq& inputs) noexcept = 0;
};

/// Loads and validates a base component file. Throws ConfigError naming the file and field.
config::BaseComponentConfig load_base_config(const std::string& path);

class BaseCore {
 public:
  BaseCore(const config::BaseComponentConfig& c, const std::string& origin);
  void activate(rt::MonoTime now);
  /// A received command (the gate's checks); refused in fault.
  void offer(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer, rt::WallTime tick = {});
  /// One cycle at `now` (the driver's clock) stamped `stamp`: true when state() and odometry() hold a new
  /// measurement, false in fault (the base held at rest, nothing to publish). `tick`: as ArmCore::step.
  bool step(rt::MonoTime now, rt::WallTime stamp, rt::WallTime tick = {});
  bool health_changed() const { return health_changed_; }
  const rt::DriverHealth& driver_health() const { return health_; }
  std::uint64_t rejected() const { return gate_->rejected() + refused_in_fault_; }
  void deactivate(rt::MonoTime now);
  std::uint64_t device_rejected() const { return driver_->device_rejected(); }
  BaseDriver& driver() { return *driver_; }
  int inputs() const { return holonomic_ ? 3 : 2; }
  const config::BaseComponentConfig& config() const { return cfg_; }
  rt::CommandGate& gate() { return *gate_; }
  const mw::KinematicState& state() const { return state_; }
  const mw::BaseOdometry& odometry() const { return odom_; }

 private:
  config::BaseComponentConfig cfg_;
  bool holonomic_;
  std::variant<kin::HolonomicBase, kin::DifferentialDriveBase> model_;
  VectorXq limits_, u_;
  std::unique_ptr<BaseDriver> driver_;
  std::unique_ptr<rt::CommandGate> gate_;
  mw::KinematicState state_;
  mw::BaseOdometry odom_;
  rt::DriverHealth health_;
  bool health_changed_{false};
  bool activation_changed_{false};  // activate() found a transition the next step() reports
  std::uint64_t refused_in_fault_{0};
};

}  // namespace duet::components
