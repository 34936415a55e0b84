// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/rate.hpp"

#include <cmath>
#include <cstdio>

#include "duet/error.hpp"

namespace duet::rt {

double resolve_rate_hz(bool present, double value, double fallback, const std::string& origin, double max_hz) {
  if (!present) return fallback;
  char shown[32];
  std::snprintf(shown, sizeof shown, "%g", value);  // as written (1e-06), not to 17 digits
  DUET_THROW_UNLESS(ConfigError, std::isfinite(value) && value >= kMinRateHz && value <= max_hz, origin, ": rate_hz: ",
                    shown, ", expected ", kMinRateHz, " <= rate_hz <= ", max_hz, " Hz (omit it for the default ", fallback,
                    " Hz)");
  return value;
}

}  // namespace duet::rt
