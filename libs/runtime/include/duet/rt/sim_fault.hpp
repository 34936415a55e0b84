// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated drivers' fault knob (`sim: {fault_at_s, fault_for_s}`): a fault that starts fault_at_s after the
// first activation and lasts fault_for_s (0 = for good) — what the fault contract's tests inject.
#include <cstdint>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"

namespace duet::rt {

class SimFault {
 public:
  /// Throws ConfigError for values outside 0..86400 s (NaN fails).
  SimFault(double at_s, double for_s) : at_s_(at_s), for_s_(for_s) {
    DUET_THROW_UNLESS(ConfigError, at_s >= 0 && at_s <= 86400, "sim.fault_at_s: ", at_s, ", expected 0..86400 s");
    DUET_THROW_UNLESS(ConfigError, for_s >= 0 && for_s <= 86400, "sim.fault_for_s: ", for_s, ", expected 0..86400 s (0 = for good)");
  }
  /// The knob's clock starts at the first activation.
  void activated(MonoTime now) {
    if (!started_) start_ = now, started_ = true;
  }
  bool active(MonoTime now) const {
    if (at_s_ <= 0 || !started_) return false;
    const double t = now.seconds_since(start_);
    return t >= at_s_ && (for_s_ <= 0 || t < at_s_ + for_s_);
  }
  double at_s() const { return at_s_; }
  double for_s() const { return for_s_; }

 private:
  double at_s_, for_s_;
  MonoTime start_;
  bool started_{false};
};

}  // namespace duet::rt
