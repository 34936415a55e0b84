// SPDX-License-Identifier: Apache-2.0
#include "arm_component.hpp"

#include <filesystem>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/sole_writer_guard.hpp"

namespace duet::components {

ArmTopics arm_topics(const config::ArmComponentConfig& c) {
  const std::string base = "duet/" + c.robot_name() + "/" + c.instance() + "/";
  return {base + "state", base + "command", base + "health"};
}

config::ArmComponentConfig load_arm_config(const std::string& path) {
  config::ArmComponentConfig c;
  cfg::load_yaml_file(path, c);
  DUET_THROW_UNLESS(ConfigError, !c.instance().empty(), path, ": instance: missing (e.g. arm_left)");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing (the robot's name in topics)");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  DUET_THROW_UNLESS(ConfigError, !c.robot().empty(), path, ": robot: missing (a file in config/robots/)");
  c.set_rate_hz(rt::resolve_rate_hz(c.has_rate_hz(), c.rate_hz(), 1000, path));
  if (c.command_timeout_s() == 0) c.set_command_timeout_s(0.05);
  DUET_THROW_UNLESS(ConfigError, c.command_timeout_s() > 0 && c.command_timeout_s() <= 10, path,
                    ": command_timeout_s: ", c.command_timeout_s(), ", expected 0 < t <= 10 s");
  if (c.kind().empty()) c.set_kind("arm");
  DUET_THROW_UNLESS(ConfigError, c.kind() == "arm" || c.kind() == "torso", path, ": kind: '", c.kind(),
                    "', expected arm or torso");
  return c;
}


ArmComponent::ArmComponent(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir)
    : cfg_(c),
      origin_(origin),
      chain_(kin::load_robot(std::filesystem::path(c.robot()).is_absolute() ? c.robot()
                                                                              : (std::filesystem::path(dir) / c.robot()).string())),
      driver_(make_arm_driver(c, origin)),
      topics_(arm_topics(c)) {
  const int n = chain_.dof();
  q0_ = VectorXq::Zero(n);
  if (c.initial_q_size() != 0) {
    DUET_THROW_UNLESS(ConfigError, c.initial_q_size() == n, origin, ": initial_q: has ", c.initial_q_size(),
                      " entries, expected ", n, " (the joints of ", chain_.name(), ")");
    for (int i = 0; i < n; ++i) {
      const double v = c.initial_q(i);
      DUET_THROW_UNLESS(ConfigError, v >= chain_.lower_limits()[i] && v <= chain_.upper_limits()[i], origin,
                        ": initial_q[", i, "]: ", v, " is outside the joint limits [", chain_.lower_limits()[i], ", ",
                        chain_.upper_limits()[i], "]");
      q0_[i] = v;
    }
  }
  driver_->configure(chain_, q0_);
  participant_ = mw::Participant::create(rt::participant_options(c.dds(), origin));
}

void ArmComponent::run(const std::atomic<bool>& stop) {
  const std::string& me = cfg_.instance();
  const int n = chain_.dof();
  rt::PeriodicLoop loop(cfg_.rate_hz(), &stop);
  // In phase with every other subsystem of this rate on the host: an event-driven planner gets one set of states.
  loop.align_to_clock();
  // State: best effort keep-last 1 with a deadline of 3 periods and a lease of 10 (mw::state_qos).
  mw::Publisher<mw::KinematicState> state_pub(*participant_, topics_.state, mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::JointVelocityCommand> cmd_sub(*participant_, topics_.command, mw::command_reader_qos());
  rt::HealthReporter health(*participant_, topics_.health, me, cfg_.kind(), cfg_.rate_hz());
  rt::CommandGate gate(me, chain_.velocity_limits(), static_cast<std::int64_t>(cfg_.command_timeout_s() * 1e9));

  mw::KinematicState s;
  s.subsystem = me;
  s.header.frame_id = cfg_.mount_frame().empty() ? "mount" : cfg_.mount_frame();
  s.joint_names = chain_.joint_names();
  const auto assign = [](std::vector<double>& dst, const VectorXq& v) { dst.assign(v.data(), v.data() + v.size()); };
  assign(s.lower_limits, chain_.lower_limits());
  assign(s.upper_limits, chain_.upper_limits());
  assign(s.velocity_limits, chain_.velocity_limits());
  s.jacobian.resize(static_cast<std::size_t>(8 * n));
  VectorXq q(n), qdot(n);
  dq::DualQuaternion x;
  Jacobian8 J;
  mw::JointVelocityCommand cmd;
  mw::SampleInfo cmd_info;
  rt::SoleWriterGuard<mw::KinematicState> sole(*participant_, topics_.state, rt::mono_ns());
  std::string refusal;

  driver_->activate();
  rt::log_info(me, "active: " + chain_.name() + " (" + std::to_string(n) + " joints) at " + std::to_string(cfg_.rate_hz()) +
                       " Hz, driver " + (cfg_.driver().empty() ? "sim" : cfg_.driver()) + ", " +
                       mw::backend_name(participant_->backend()) + " domain " + std::to_string(participant_->domain()) +
                       ", state on " + topics_.state);
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    const std::int64_t now = rt::wall_ns();
    while (cmd_sub.take(cmd, &cmd_info)) gate.offer(cmd, now, cmd_info.writer_id);
    gate.log_rejections(me, wake);
    // One publisher per instance: a newcomer refuses, an established component reports the intruder.
    refusal = sole.component_poll(loop.cycles(), wake, me, participant_->domain());
    if (!refusal.empty()) break;
    driver_->write(wake, gate.output(now));
    driver_->read(wake, q, qdot);
    chain_.fkm_and_jacobian(q, x, J);
    s.header.stamp_ns = now;
    ++s.header.seq;
    s.pose = mw::DualQuaternion::from(x);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < n; ++c) s.jacobian[static_cast<std::size_t>(r * n + c)] = J(r, c);
    assign(s.q, q);
    assign(s.qdot, qdot);
    state_pub.publish(s);
    health.maybe_publish(wake, loop, gate.accepted(), gate.rejected(), "active", gate.last_rejection());
    loop.end_cycle(rt::mono_ns());
  }
  driver_->write(rt::mono_ns(), VectorXq::Zero(n));
  driver_->deactivate();
  if (!refusal.empty()) {
    health.maybe_publish(rt::mono_ns() + 1000000000, loop, gate.accepted(), gate.rejected(), "error", refusal);
    throw ConfigError(refusal);
  }
  health.maybe_publish(rt::mono_ns() + 1000000000, loop, gate.accepted(), gate.rejected(), "stopped", gate.last_rejection());
  const rt::LoopStats st = loop.stats();
  rt::log_info(me, "stopped after " + std::to_string(st.cycles) + " cycles: rate " + std::to_string(st.measured_rate_hz) +
                       " Hz, period p50 " + std::to_string(st.period_p50_us) + " us, p99 " + std::to_string(st.period_p99_us) +
                       " us, overruns " + std::to_string(st.overruns));
}

}  // namespace duet::components
