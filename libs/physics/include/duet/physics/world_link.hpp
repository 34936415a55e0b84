// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driver's side of the world bus with the fault contract of rt::DriverStatus (what the `mujoco` arm and base
// drivers share): connect() on activate — the world's segment on this host and domain, the subsystem's slot with
// the expected kind and joint count, claimed for this process, the set-point reset to the measured position —
// read() checks the world's heartbeat (world gone or stopped → fault, then connect() again finds a restarted one),
// write() hands the rate over with a validity of a few of the component's cycles.
#include <memory>
#include <string>

#include "duet/physics/world_bus.hpp"
#include "duet/rt/driver_status.hpp"

namespace duet::physics {

/// The world-silence limit of a `mujoco` driver (ns): `timeout_s` when not 0 (0.001..10 s, else ConfigError naming
/// mujoco.timeout_s), else 3 cycles of the component, at least 20 ms (measured: a 1 kHz world beside three components on 2 cores
/// misses up to 7 ms now and then without anything being wrong).
std::int64_t link_timeout_ns(double timeout_s, double rate_hz);

class WorldLink {
 public:
  /// `timeout_ns`: a heartbeat older than this is a fault; commands are valid for as long.
  WorldLink(std::string bus_name, std::string instance, SlotKind kind, int dof, std::int64_t timeout_ns);
  ~WorldLink();
  WorldLink(const WorldLink&) = delete;
  WorldLink& operator=(const WorldLink&) = delete;
  /// (Re)attaches and claims the slot; fault with the reason when there is no world, no such subsystem, another
  /// driver owns it, or its kind/joint count differ from this component's.
  rt::DriverStatus connect(std::int64_t now_ns) noexcept;
  /// The newest joint state; fault when not connected, the world's last step is older than the timeout, the world
  /// went unstable since connect(), or a value is not finite (never handed on).
  rt::DriverStatus read(std::int64_t now_ns, SlotState& out) noexcept;
  /// A rate command valid until now + timeout (the world holds after that: a dead driver stops its subsystem).
  void write(std::int64_t now_ns, const double* qdot, int n) noexcept;
  /// Zero rate now (deactivate).
  void hold() noexcept;
  bool connected() const { return bus_ != nullptr; }
  std::int64_t timeout_ns() const { return timeout_ns_; }

 private:
  std::string name_, instance_;
  SlotKind kind_;
  int dof_;
  std::int64_t timeout_ns_;
  std::unique_ptr<WorldBus> bus_;
  int slot_{-1};
  std::uint64_t unstable_seen_{0};  // the world's unstable-step count at connect()
};

}  // namespace duet::physics
