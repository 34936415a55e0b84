// SPDX-License-Identifier: Apache-2.0
#pragma once
// Publishes a component's ComponentHealth at 2 Hz (reliable, keep-last 1) from its loop statistics.
#include <memory>
#include <string>

#include "duet/mw/participant.hpp"
#include "duet/rt/periodic_loop.hpp"

namespace duet::rt {

class HealthReporter {
 public:
  HealthReporter(mw::Participant& p, const std::string& topic, std::string instance, std::string kind, double rate_hz);
  /// Publishes if 0.5 s passed since the last report (cheap otherwise).
  void maybe_publish(std::int64_t now_mono_ns, const PeriodicLoop& loop, std::uint64_t accepted, std::uint64_t rejected,
                     const std::string& state, const std::string& last_error);

 private:
  mw::Publisher<mw::ComponentHealth> pub_;
  mw::ComponentHealth msg_;
  std::int64_t last_{0};
};

}  // namespace duet::rt
