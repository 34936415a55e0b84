// SPDX-License-Identifier: Apache-2.0
#pragma once
// The arm/torso core: driver + command gate + kinematics → KinematicState, with no transport and no clock. The
// process (ArmComponent) feeds it DDS commands on the wall clock; duet sim feeds it commands on simulated time.
#include <memory>
#include <string>
#include <vector>

#include "drivers/arm_driver.hpp"
#include "duet/config/components.pb.h"
#include "duet/kin/serial_chain.hpp"
#include "duet/mw/messages.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/driver_status.hpp"

namespace duet::components {

/// Loads and validates an arm component file. Throws ConfigError naming the file and field.
config::ArmComponentConfig load_arm_config(const std::string& path);

class ArmCore {
 public:
  /// configure: load the robot (relative to `dir`), check initial_q, create and configure the driver.
  ArmCore(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir);
  /// Enables motion (rt::DriverStatus contract); a failed activation puts the core in fault, retried by step.
  void activate(rt::MonoTime now);
  /// A received command (the gate checks target, size, limits, validity and its single owner); refused in fault.
  /// `received`: when it arrived (validity deadlines are judged on it); `tick`: as step's.
  void offer(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer, rt::WallTime tick = {});
  /// One cycle at `now` (the driver's clock) stamped `stamp`: the gate's output to the driver, the measured
  /// state read back, x_i and J_i computed — or, in fault, the subsystem held at rest and nullptr (no measurement
  /// to publish). Allocation-free. `tick` is the instant of this cycle on the host's common tick grid, against
  /// which commands' application times are judged (zero: `stamp`).
  const mw::KinematicState* step(rt::MonoTime now, rt::WallTime stamp, rt::WallTime tick = {});
  /// Whether the last step or offer changed the driver's level (ok / degraded / fault): report it at once.
  bool health_changed() const { return health_changed_; }
  const rt::DriverHealth& driver_health() const { return health_; }
  /// Commands refused (gate rejections plus those refused in fault).
  std::uint64_t rejected() const { return gate_.rejected() + refused_in_fault_; }
  /// Brings the subsystem to rest.
  void deactivate(rt::MonoTime now);
  std::uint64_t device_rejected() const { return driver_->device_rejected(); }
  ArmDriver& driver() { return *driver_; }

  const config::ArmComponentConfig& config() const { return cfg_; }
  const kin::SerialChain& chain() const { return chain_; }
  rt::CommandGate& gate() { return gate_; }
  const mw::KinematicState& state() const { return state_; }

 private:
  config::ArmComponentConfig cfg_;
  kin::SerialChain chain_;
  std::unique_ptr<ArmDriver> driver_;
  rt::CommandGate gate_;
  mw::KinematicState state_;
  // The extra frames of the file (StateFrame): the link pose fkm(q, link) times a point in it.
  struct FrameSpec {
    int link{0};
    dq::DualQuaternion at{dq::DualQuaternion::identity()};
  };
  std::vector<FrameSpec> frames_;
  void configure_frames(const std::string& origin);
  void update_frames();
  VectorXq q_, qdot_;
  rt::DriverHealth health_;
  bool health_changed_{false};
  bool activation_changed_{false};  // activate() found a transition the next step() reports
  std::uint64_t refused_in_fault_{0};
};

}  // namespace duet::components
