// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two clocks of Duet, as distinct types so that one is never passed where the other is meant (a wall-clock
// stamp given as a driver's monotonic time, or the reverse, compiles to nothing but silently wrong timeouts):
//   MonoTime  CLOCK_MONOTONIC in a process (or the simulated time of `duet sim`): periods, timeouts, retries, a
//             driver's read/write instants. Never on the wire.
//   WallTime  ns since the Unix epoch: stamps, validity deadlines and tick-grid instants on the wire (the machines
//             of one deployment are assumed NTP/PTP-synchronised: docs/coherence.md).
// Both are an int64 of ns; differences are plain ns (std::int64_t), as everywhere in the wire types.
#include <chrono>
#include <compare>
#include <cstdint>

namespace duet::rt {

template <class Clock>
struct Instant {
  std::int64_t ns{0};
  constexpr Instant() = default;
  constexpr explicit Instant(std::int64_t n) : ns(n) {}
  friend constexpr auto operator<=>(Instant, Instant) = default;
  constexpr Instant operator+(std::int64_t d) const { return Instant(ns + d); }
  constexpr Instant operator-(std::int64_t d) const { return Instant(ns - d); }
  constexpr std::int64_t operator-(Instant o) const { return ns - o.ns; }
  /// Seconds since `origin`.
  constexpr double seconds_since(Instant origin) const { return static_cast<double>(ns - origin.ns) * 1e-9; }
};
struct MonoClockTag {};
struct WallClockTag {};
using MonoTime = Instant<MonoClockTag>;
using WallTime = Instant<WallClockTag>;

/// Wall-clock time in ns since the Unix epoch: the time base of stamps and validity deadlines on the wire.
inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
/// Monotonic time in ns, for periods and timeouts inside one process.
inline std::int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
inline WallTime wall_now() { return WallTime(wall_ns()); }
inline MonoTime mono_now() { return MonoTime(mono_ns()); }

}  // namespace duet::rt
