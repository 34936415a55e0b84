// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ping payload: the state of one LWR 4 (7 joints, 8×7 Jacobian, names, limits).
#include <chrono>
#include <cstdint>

namespace duet::bench {
inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
constexpr int kJoints = 7;
}  // namespace duet::bench
