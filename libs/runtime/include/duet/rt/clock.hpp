// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <chrono>
#include <cstdint>

namespace duet::rt {
/// Wall-clock time in ns since the Unix epoch: the time base of stamps and validity deadlines on the wire
/// (machines of one deployment are assumed NTP/PTP-synchronised).
inline std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
/// Monotonic time in ns, for periods and timeouts inside one process.
inline std::int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace duet::rt
