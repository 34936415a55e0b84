// SPDX-License-Identifier: Apache-2.0
#include "arm_component.hpp"

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/sole_writer_guard.hpp"
#include "duet/mw/topics.hpp"

namespace duet::components {

ArmTopics arm_topics(const config::ArmComponentConfig& c) {
  const std::string base = mw::instance_prefix(c.robot_name(), c.instance());
  return {base + "state", base + "command", base + "health"};
}

ArmComponent::ArmComponent(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir)
    : core_(c, origin, dir), participant_(mw::Participant::create(rt::participant_options(c.dds(), origin))), topics_(arm_topics(c)) {}

void ArmComponent::run(const std::atomic<bool>& stop) {
  const config::ArmComponentConfig& cfg = core_.config();
  const std::string& me = cfg.instance();
  rt::PeriodicLoop loop(cfg.rate_hz(), &stop);
  // In phase with every other subsystem of this rate on the host: an event-driven planner gets one set of states.
  loop.align_to_clock();
  // State: best effort keep-last 1 with a deadline of 3 periods and a lease of 10 (mw::state_qos).
  mw::Publisher<mw::KinematicState> state_pub(*participant_, topics_.state, mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::JointVelocityCommand> cmd_sub(*participant_, topics_.command, mw::command_reader_qos());
  rt::HealthReporter health(*participant_, topics_.health, me, cfg.kind(), cfg.rate_hz());
  rt::CommandGate& gate = core_.gate();
  mw::JointVelocityCommand cmd;
  mw::SampleInfo cmd_info;
  rt::SoleWriterGuard<mw::KinematicState> sole(*participant_, topics_.state, rt::mono_ns());
  std::string refusal;
  // Health at 2 Hz, and at once when the driver's level changes (a fault is on the health topic in the cycle
  // that finds it, with the driver's reason).
  const auto report = [&](std::int64_t at) {
    if (core_.health_changed() || health.due(at)) health.set_device_rejected(core_.device_rejected());
    health.report_driver(at, loop, core_.driver_health(), core_.health_changed(), gate.accepted(), core_.rejected(),
                         gate.last_rejection(), me);
  };

  core_.activate(rt::mono_now());
  rt::log_info(me, "active: " + core_.chain().name() + " (" + std::to_string(core_.chain().dof()) + " joints) at " +
                       std::to_string(cfg.rate_hz()) + " Hz, driver " + (cfg.driver().empty() ? "sim" : cfg.driver()) + ", " +
                       mw::backend_name(participant_->backend()) + " domain " + std::to_string(participant_->domain()) +
                       ", state on " + topics_.state);
  while (!stop) {
    const rt::MonoTime wake(loop.wait_next());
    const rt::WallTime now = rt::wall_now();
    // This cycle's instant on the host's tick grid, in wall time: every aligned subsystem of the host judges a
    // command's application time against the same instant, however late its own process woke.
    const rt::WallTime tick(loop.scheduled_ns() + (now.ns - rt::mono_ns()));
    while (cmd_sub.take(cmd, &cmd_info)) core_.offer(cmd, now, cmd_info.writer_id, tick);
    gate.log_rejections(me, wake.ns);
    // One publisher per instance: a newcomer refuses, an established component reports the intruder.
    refusal = sole.component_poll(loop.cycles(), wake.ns, me, participant_->domain());
    if (!refusal.empty()) break;
    if (const mw::KinematicState* s = core_.step(wake, now, tick)) state_pub.publish(*s);
    report(wake.ns);
    loop.end_cycle(rt::mono_ns());
  }
  core_.deactivate(rt::mono_now());
  if (!refusal.empty()) {
    health.publish(rt::mono_ns(), loop, gate.accepted(), core_.rejected(), "error", refusal);
    throw ConfigError(refusal);
  }
  health.publish(rt::mono_ns(), loop, gate.accepted(), core_.rejected(), "stopped", gate.last_rejection());
  const rt::LoopStats st = loop.stats();
  rt::log_info(me, "stopped after " + std::to_string(st.cycles) + " cycles: rate " + std::to_string(st.measured_rate_hz) +
                       " Hz, period p50 " + std::to_string(st.period_p50_us) + " us, p99 " + std::to_string(st.period_p99_us) +
                       " us, overruns " + std::to_string(st.overruns) + "; commands applied late " + std::to_string(gate.late()) +
                       " (worst " + std::to_string(static_cast<double>(gate.worst_lateness_ns()) * 1e-6) + " ms after their time)");
}

}  // namespace duet::components
