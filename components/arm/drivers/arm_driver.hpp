// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driver interface of a serial subsystem (arm or torso), in the lifecycle every Duet driver follows
// (rt/driver.hpp: configure → activate → read/write → deactivate on rt::MonoTime, statuses of rt::DriverStatus). A
// hardware driver implements this and registers in arm_driver_registry.cpp; the component does not change.
// read()/write() run in the 1 kHz loop: no allocation, no throw. activate must start from the measured state (no
// jump).
#include <memory>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/rt/driver.hpp"
#include "duet/kin/serial_chain.hpp"

namespace duet::components {

class ArmDriver : public rt::Driver {
 public:
  /// Prepares for `chain` starting at q0. Throws ConfigError / ModelError with a clear message.
  virtual void configure(const kin::SerialChain& chain, const VectorXq& q0) = 0;
  /// Measured joint positions and velocities at `now`.
  virtual rt::DriverStatus read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept = 0;
  /// Commands joint velocities at `now` (already checked by the component's command gate).
  virtual rt::DriverStatus write(rt::MonoTime now, const VectorXq& qdot) noexcept = 0;
};

/// Names of the registered drivers ("sim", ...).
std::vector<std::string> arm_driver_names();
/// The driver named in the config. Throws ConfigError naming `origin`, the field and the known drivers.
std::unique_ptr<ArmDriver> make_arm_driver(const config::ArmComponentConfig& c, const std::string& origin);

}  // namespace duet::components
