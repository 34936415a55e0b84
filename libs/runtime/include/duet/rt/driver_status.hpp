// SPDX-License-Identifier: Apache-2.0
#pragma once
// The driver contract for real hardware (issue #13, after ros2_control's hardware interface: on_configure /
// on_activate / read / write / on_deactivate / on_error). A driver's activate, read and write report a status:
//   ok        the data is good and the command went out;
//   degraded  usable, but something is off (a late cycle, a quality drop): reported, the component goes on;
//   fault     the subsystem cannot be trusted or commanded: the component brings it to rest by the driver's own
//             means (deactivate), refuses commands, publishes no state and reports `fault` on its health topic,
//             and tries activate again (at most once a second) until it succeeds — a reconnection or the end of
//             the condition recovers.
// Fixed-size: building, copying and comparing a status never allocates (read/write run in the 1 kHz loop).
#include <cstdint>
#include <cstdio>

#include "duet/rt/clock.hpp"

namespace duet::rt {

struct DriverStatus {
  enum class Level : std::uint8_t { kOk, kDegraded, kFault };
  Level level{Level::kOk};
  char reason[160]{};

  static DriverStatus ok() { return {}; }
  /// printf-style reason.
  static DriverStatus degraded(const char* format, ...) __attribute__((format(printf, 1, 2)));
  static DriverStatus fault(const char* format, ...) __attribute__((format(printf, 1, 2)));
  bool is_ok() const { return level == Level::kOk; }
  bool is_fault() const { return level == Level::kFault; }
  /// The worse of the two (the first reason of that level).
  DriverStatus worst(const DriverStatus& other) const { return other.level > level ? other : *this; }
};

/// A component's view of its driver across cycles, on the driver's clock (rt::MonoTime): what to report and when
/// to try again.
class DriverHealth {
 public:
  static constexpr std::int64_t kRetryNs = 1000000000;  ///< re-activation attempts while in fault
  /// The outcome of this cycle's read/write (or of an activate attempt). Returns true when this is a transition
  /// (into or out of fault, or between ok and degraded): the health topic should say so at once.
  bool report(const DriverStatus& s, MonoTime now);
  bool in_fault() const { return status_.is_fault(); }
  /// In fault, whether an activate attempt is due at `now`.
  bool retry_due(MonoTime now) const { return in_fault() && now - fault_since_ >= next_retry_; }
  /// Records an activate attempt at `now` (its result goes to report()).
  void retried(MonoTime now) { next_retry_ = now - fault_since_ + kRetryNs; }
  /// The start of a component's cycle: true when it may run. Out of fault, at once; in fault, only when a
  /// re-activation is due and `activate()` (returning the driver's DriverStatus) succeeds — then `recovered` is set
  /// (a transition to report, and the component drops what it held from before the fault).
  template <typename Activate>
  bool ready(MonoTime now, Activate&& activate, bool& recovered) {
    recovered = false;
    if (!in_fault()) return true;
    if (!retry_due(now)) return false;
    retried(now);
    const DriverStatus a = activate();
    recovered = report(a, now) && !a.is_fault();  // a refused activation stays in fault, with its reason
    return !a.is_fault();
  }
  /// "active" | "degraded" | "fault" — the ComponentHealth state.
  const char* state() const { return status_.is_fault() ? "fault" : status_.is_ok() ? "active" : "degraded"; }
  const DriverStatus& status() const { return status_; }
  std::uint64_t faults() const { return faults_; }

 private:
  DriverStatus status_;
  MonoTime fault_since_;
  std::int64_t next_retry_{0};
  std::uint64_t faults_{0};
};

}  // namespace duet::rt
