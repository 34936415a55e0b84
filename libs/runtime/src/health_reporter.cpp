// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/health_reporter.hpp"

#include "duet/rt/clock.hpp"
#include "duet/rt/log.hpp"

namespace duet::rt {

HealthReporter::HealthReporter(mw::Participant& p, const std::string& topic, std::string instance, std::string kind,
                               double rate_hz)
    : pub_(p, topic, mw::command_qos()) {
  msg_.instance = std::move(instance);
  msg_.kind = std::move(kind);
  msg_.rate_hz = rate_hz;
}

void HealthReporter::maybe_publish(std::int64_t now, const PeriodicLoop& loop, std::uint64_t accepted,
                                   std::uint64_t rejected, const std::string& state, const std::string& last_error) {
  if (!due(now)) return;
  publish(now, loop, accepted, rejected, state, last_error);
}

void HealthReporter::publish(std::int64_t now, const PeriodicLoop& loop, std::uint64_t accepted, std::uint64_t rejected,
                             const std::string& state, const std::string& last_error) {
  last_ = now;
  const LoopStats s = loop.stats();
  msg_.header.stamp_ns = wall_ns();
  ++msg_.header.seq;
  msg_.state = state;
  msg_.measured_rate_hz = s.measured_rate_hz;
  msg_.period_p50_us = s.period_p50_us;
  msg_.period_p99_us = s.period_p99_us;
  msg_.period_max_us = s.period_max_us;
  msg_.overruns = s.overruns;
  msg_.cycles = s.cycles;
  msg_.commands_accepted = accepted;
  msg_.commands_rejected = rejected;
  msg_.last_error = last_error;
  pub_.publish(msg_);
}

void HealthReporter::report_driver(std::int64_t now, const PeriodicLoop& loop, const DriverHealth& d, bool changed,
                                   std::uint64_t accepted, std::uint64_t rejected, const std::string& last_rejection,
                                   const std::string& me) {
  if (!changed && !due(now)) return;
  publish(now, loop, accepted, rejected, d.state(), d.status().is_ok() ? last_rejection : std::string(d.status().reason));
  if (!changed) return;
  if (d.in_fault()) log_error(me, std::string("fault: ") + d.status().reason + " — at rest, commands refused");
  else if (d.status().is_ok()) log_info(me, "driver ok: active");
  else log_warn(me, std::string("degraded: ") + d.status().reason);
}

}  // namespace duet::rt
