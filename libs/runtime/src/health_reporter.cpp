// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/health_reporter.hpp"

#include "duet/rt/clock.hpp"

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
  if (last_ != 0 && now - last_ < 500000000) return;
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

}  // namespace duet::rt
