// SPDX-License-Identifier: Apache-2.0
#pragma once
// The documented range of every component loop rate (issue #11, class 5): 1 Hz to 10 kHz. Below 1 Hz a
// component's health (2 Hz) and the planner's staleness (a few periods) stop meaning anything; above 10 kHz the
// loop cannot keep its period on a general-purpose OS. `rate_hz` is optional in the schemas so that an absent
// rate (the default) and `rate_hz: 0` (an error) are told apart.
#include <string>

namespace duet::rt {

inline constexpr double kMinRateHz = 1.0;
inline constexpr double kMaxRateHz = 10000.0;

/// `value` when `present`, else `fallback`. Throws ConfigError "ORIGIN: rate_hz: V, expected MIN <= rate_hz <= MAX
/// Hz (omit it for the default D)" unless the rate is finite and within [kMinRateHz, max_hz]; NaN never passes.
double resolve_rate_hz(bool present, double value, double fallback, const std::string& origin, double max_hz = kMaxRateHz);

}  // namespace duet::rt
