// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/driver_status.hpp"

#include <cstdarg>

namespace duet::rt {
namespace {
DriverStatus make(DriverStatus::Level level, const char* format, va_list args) {
  DriverStatus s;
  s.level = level;
  std::vsnprintf(s.reason, sizeof s.reason, format, args);
  return s;
}
}  // namespace

DriverStatus DriverStatus::degraded(const char* format, ...) {
  va_list a;
  va_start(a, format);
  DriverStatus s = make(Level::kDegraded, format, a);
  va_end(a);
  return s;
}

DriverStatus DriverStatus::fault(const char* format, ...) {
  va_list a;
  va_start(a, format);
  DriverStatus s = make(Level::kFault, format, a);
  va_end(a);
  return s;
}

bool DriverHealth::report(const DriverStatus& s, MonoTime now) {
  const bool changed = s.level != status_.level;  // a reason changing within one level is not news
  if (s.is_fault() && !status_.is_fault()) {
    ++faults_;
    fault_since_ = now;
    next_retry_ = kRetryNs;
  }
  status_ = s;
  return changed;
}

}  // namespace duet::rt
