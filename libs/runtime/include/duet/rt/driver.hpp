// SPDX-License-Identifier: Apache-2.0
#pragma once
// The lifecycle every driver in Duet follows — arm and torso, mobile base, human tracker or model — after
// ros2_control's hardware interface (on_configure / on_activate / read / write / on_deactivate):
//   configure   the driver's constructor, or ArmDriver::configure once the chain is known: throws ConfigError /
//               ModelError naming the file and field;
//   activate    enables it at `now`: opens the command path and holds the measured state (no jump);
//   read/write  once per cycle at `now`, with the subtype's data (joints, base inputs, the human's poses): no
//               allocation, no throw; each reports an rt::DriverStatus (driver_status.hpp: ok / degraded / fault);
//   deactivate  brings the subsystem to rest by the driver's own means.
// One time type for all of them: rt::MonoTime, the process's monotonic clock (simulated time under duet sim). On a
// fault the component calls deactivate(), refuses commands, and calls activate() again at most once a second.
#include <cstdint>

#include "duet/rt/clock.hpp"
#include "duet/rt/driver_status.hpp"

namespace duet::rt {

class Driver {
 public:
  virtual ~Driver() = default;
  /// Enables motion (or tracking) at `now`.
  virtual DriverStatus activate(MonoTime /*now*/) noexcept { return DriverStatus::ok(); }
  /// Brings the subsystem to rest at `now`.
  virtual void deactivate(MonoTime /*now*/) noexcept {}
  /// Datagrams or frames refused from the device so far (malformed, out of order, from a second sender): on the
  /// health topic.
  virtual std::uint64_t device_rejected() const noexcept { return 0; }
};

}  // namespace duet::rt
