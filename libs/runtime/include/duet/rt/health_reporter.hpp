// SPDX-License-Identifier: Apache-2.0
#pragma once
// Publishes a component's ComponentHealth at 2 Hz (reliable, keep-last 1) from its loop statistics.
#include <memory>
#include <string>

#include "duet/mw/participant.hpp"
#include "duet/rt/driver_status.hpp"
#include "duet/rt/periodic_loop.hpp"

namespace duet::rt {

class HealthReporter {
 public:
  HealthReporter(mw::Participant& p, const std::string& topic, std::string instance, std::string kind, double rate_hz);
  /// Publishes if 0.5 s passed since the last report (cheap otherwise).
  void maybe_publish(std::int64_t now_mono_ns, const PeriodicLoop& loop, std::uint64_t accepted, std::uint64_t rejected,
                     const std::string& state, const std::string& last_error);
  /// Whether maybe_publish would publish at `now` (0.5 s since the last report).
  bool due(std::int64_t now_mono_ns) const { return last_ == 0 || now_mono_ns - last_ >= 500000000; }
  /// Publishes now (a state change: a fault, stopping), and counts the next 0.5 s from here.
  void publish(std::int64_t now_mono_ns, const PeriodicLoop& loop, std::uint64_t accepted, std::uint64_t rejected,
               const std::string& state, const std::string& last_error);
  /// Datagrams or frames the driver refused from its device (carried by every later report).
  void set_device_rejected(std::uint64_t n) { msg_.device_rejected = n; }
  /// A subsystem component's report: at 2 Hz, and at once when `changed` (its driver's level changed), with the
  /// driver's state and reason — or the last command rejection while the driver is ok; logs the transitions as
  /// `me`. Builds no string in the cycles where it does not publish.
  void report_driver(std::int64_t now_mono_ns, const PeriodicLoop& loop, const DriverHealth& driver, bool changed,
                     std::uint64_t accepted, std::uint64_t rejected, const std::string& last_rejection, const std::string& me);

 private:
  mw::Publisher<mw::ComponentHealth> pub_;
  mw::ComponentHealth msg_;
  std::int64_t last_{0};
};

}  // namespace duet::rt
