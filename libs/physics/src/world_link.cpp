// SPDX-License-Identifier: Apache-2.0
#include "duet/physics/world_link.hpp"

#include <cstring>

#include <algorithm>
#include <cmath>

#include "duet/error.hpp"

namespace duet::physics {

std::int64_t link_timeout_ns(double timeout_s, double rate_hz) {
  if (timeout_s != 0) {
    DUET_THROW_UNLESS(ConfigError, std::isfinite(timeout_s) && timeout_s >= 0.001 && timeout_s <= 10, "mujoco.timeout_s: ", timeout_s,
                      ", expected 0.001..10 s");
    return static_cast<std::int64_t>(timeout_s * 1e9);
  }
  return std::max<std::int64_t>(20000000, static_cast<std::int64_t>(3e9 / rate_hz));
}

WorldLink::WorldLink(std::string bus_name, std::string instance, SlotKind kind, int dof, std::int64_t timeout_ns)
    : name_(std::move(bus_name)), instance_(std::move(instance)), kind_(kind), dof_(dof), timeout_ns_(timeout_ns) {}

WorldLink::~WorldLink() {
  if (bus_) {
    hold();
    bus_->release(slot_);
  }
}

rt::DriverStatus WorldLink::connect(std::int64_t now_ns) noexcept {
  try {
    if (bus_ && !bus_->current()) bus_.reset();  // the world restarted: its new segment replaces the old one
    std::string why;
    if (!bus_) bus_ = WorldBus::attach(name_, why);
    if (!bus_) return rt::DriverStatus::fault("%s", why.c_str());
    slot_ = bus_->find(instance_);
    if (slot_ < 0) {
      const std::string world = bus_->header().world_name;
      bus_.reset();
      return rt::DriverStatus::fault("world %s simulates no subsystem '%s' (its world file lists the components it serves)",
                                     world.c_str(), instance_.c_str());
    }
    const BusSlot& s = bus_->header().slots[slot_];
    if (s.kind != static_cast<std::uint32_t>(kind_) || static_cast<int>(s.dof) != dof_) {
      const int got = static_cast<int>(s.dof);
      bus_.reset();
      return rt::DriverStatus::fault("world's '%s' is a %s with %d joints, this component a %s with %d", instance_.c_str(),
                                     s.kind == 1 ? "planar base" : "serial chain", got,
                                     kind_ == SlotKind::kPlanarBase ? "planar base" : "serial chain", dof_);
    }
    if (!bus_->claim(slot_, why)) {
      bus_.reset();
      return rt::DriverStatus::fault("%s", why.c_str());
    }
    bus_->request_hold(slot_);
    unstable_seen_ = bus_->header().unstable_steps.load(std::memory_order_relaxed);
    const std::int64_t age = now_ns - bus_->header().heartbeat_ns.load(std::memory_order_acquire);
    if (bus_->header().steps.load() > 0 && age > timeout_ns_)
      return rt::DriverStatus::fault("world %s has not stepped for %.1f ms", bus_->header().world_name, 1e-6 * static_cast<double>(age));
    return rt::DriverStatus::ok();
  } catch (const std::exception& e) {  // attach's strings: out of memory
    return rt::DriverStatus::fault("world link: %s", e.what());
  }
}

rt::DriverStatus WorldLink::read(std::int64_t now_ns, SlotState& out) noexcept {
  if (!bus_) return rt::DriverStatus::fault("not connected to a physics world (%s)", name_.c_str());
  const BusHeader& h = bus_->header();
  const std::int64_t beat = h.heartbeat_ns.load(std::memory_order_acquire);
  const std::uint64_t steps = h.steps.load(std::memory_order_relaxed);
  if (h.world_pid.load(std::memory_order_relaxed) == 0)
    return rt::DriverStatus::fault("world %s stopped", h.world_name);
  if (steps > 0 && now_ns - beat > timeout_ns_)
    return rt::DriverStatus::fault("world %s silent for %.1f ms (limit %.1f ms): gone or stopped", h.world_name,
                                   1e-6 * static_cast<double>(now_ns - beat), 1e-6 * static_cast<double>(timeout_ns_));
  if (!bus_->read_state(slot_, out)) return rt::DriverStatus::fault("world %s: no consistent state for %s", h.world_name, instance_.c_str());
  // An unstable step was reset by MuJoCo: the subsystem jumped, whatever it was doing is void. A fault until the
  // component activates again (connect() takes the count anew).
  const std::uint64_t unstable = h.unstable_steps.load(std::memory_order_relaxed);
  if (unstable != unstable_seen_)
    return rt::DriverStatus::fault("world %s went unstable (%llu steps reset by MuJoCo): %s's state is void", h.world_name,
                                   static_cast<unsigned long long>(unstable), instance_.c_str());
  for (int k = 0; k < out.dof; ++k)
    if (!std::isfinite(out.q[k]) || !std::isfinite(out.qdot[k]))
      return rt::DriverStatus::fault("world %s: non-finite state for %s (joint %d)", h.world_name, instance_.c_str(), k + 1);
  return rt::DriverStatus::ok();
}

void WorldLink::write(std::int64_t now_ns, const double* qdot, int n) noexcept {
  if (bus_) bus_->write_command(slot_, qdot, n, now_ns + timeout_ns_);
}

void WorldLink::hold() noexcept {
  if (bus_) bus_->write_command(slot_, nullptr, 0, 0);
}

}  // namespace duet::physics
