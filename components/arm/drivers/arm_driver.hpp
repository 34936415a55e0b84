// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driver interface of a serial subsystem (ros2_control's lifecycle: configure → activate → read/write →
// deactivate, with the status of rt::DriverStatus). A hardware driver implements this and registers in
// arm_driver_registry.cpp; the component does not change. read()/write() run in the 1 kHz loop: no allocation, no
// throw. On a fault the component calls deactivate(), refuses commands, and calls activate() again at most once a
// second until it returns ok (activate must start from the measured state: no jump).
#include <memory>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/rt/driver_status.hpp"
#include "duet/kin/serial_chain.hpp"

namespace duet::components {

class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  /// Prepares for `chain` starting at q0. Throws ConfigError / ModelError with a clear message.
  virtual void configure(const kin::SerialChain& chain, const VectorXq& q0) = 0;
  /// Enables motion at now_ns (opens the command path; holds the measured position).
  virtual rt::DriverStatus activate(std::int64_t /*now_ns*/) noexcept { return rt::DriverStatus::ok(); }
  /// Measured joint positions and velocities at monotonic time now_ns.
  virtual rt::DriverStatus read(std::int64_t now_ns, VectorXq& q, VectorXq& qdot) noexcept = 0;
  /// Commands joint velocities at now_ns (already checked by the component's command gate).
  virtual rt::DriverStatus write(std::int64_t now_ns, const VectorXq& qdot) noexcept = 0;
  /// Brings the subsystem to rest.
  virtual void deactivate() noexcept {}
  /// Datagrams/frames refused from the device so far (malformed, out of order): on the health topic.
  virtual std::uint64_t device_rejected() const noexcept { return 0; }
};

/// Names of the registered drivers ("sim", ...).
std::vector<std::string> arm_driver_names();
/// The driver named in the config. Throws ConfigError naming `origin`, the field and the known drivers.
std::unique_ptr<ArmDriver> make_arm_driver(const config::ArmComponentConfig& c, const std::string& origin);

}  // namespace duet::components
