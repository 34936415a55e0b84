// SPDX-License-Identifier: Apache-2.0
#include "base_component.hpp"

#include <cmath>

#include "drivers/sim/sim_base_driver.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/sole_writer_guard.hpp"

namespace duet::components {

config::BaseComponentConfig load_base_config(const std::string& path) {
  config::BaseComponentConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("base");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing (the robot's name in topics)");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  DUET_THROW_UNLESS(ConfigError, c.kind() == "holonomic" || c.kind() == "differential", path, ": kind: '", c.kind(),
                    "', expected holonomic or differential");
  if (c.kind() == "differential") {
    DUET_THROW_UNLESS(ConfigError, c.wheel_radius() > 0, path, ": wheel_radius: ", c.wheel_radius(), ", expected > 0 (m)");
    DUET_THROW_UNLESS(ConfigError, c.half_track() > 0, path, ": half_track: ", c.half_track(), ", expected > 0 (m)");
  }
  DUET_THROW_UNLESS(ConfigError, c.initial_pose_size() == 0 || c.initial_pose_size() == 3, path, ": initial_pose: has ",
                    c.initial_pose_size(), " entries, expected 3 [x, y, phi]");
  const int n = c.kind() == "holonomic" ? 3 : 2;
  DUET_THROW_UNLESS(ConfigError, c.input_limits_size() == 0 || c.input_limits_size() == n, path, ": input_limits: has ",
                    c.input_limits_size(), " entries, expected ", n);
  for (int i = 0; i < c.input_limits_size(); ++i)
    DUET_THROW_UNLESS(ConfigError, c.input_limits(i) > 0, path, ": input_limits[", i, "]: ", c.input_limits(i), ", expected > 0");
  c.set_rate_hz(rt::resolve_rate_hz(c.has_rate_hz(), c.rate_hz(), 1000, path));
  if (c.command_timeout_s() == 0) c.set_command_timeout_s(0.05);
  DUET_THROW_UNLESS(ConfigError, c.driver().empty() || c.driver() == "sim", path, ": driver: unknown driver '", c.driver(),
                    "' (known: sim)");
  return c;
}

BaseComponent::BaseComponent(const config::BaseComponentConfig& c, const std::string& origin)
    : cfg_(c), kind_holonomic_(c.kind() == "holonomic"), model_(kin::HolonomicBase{}) {
  if (!kind_holonomic_) model_ = kin::DifferentialDriveBase(c.wheel_radius(), c.half_track());
  limits_ = kind_holonomic_ ? VectorXq(Vector3d(1.0, 1.0, 1.0)) : VectorXq(Eigen::Vector2d(10.0, 10.0));
  for (int i = 0; i < c.input_limits_size(); ++i) limits_[i] = c.input_limits(i);
  Vector3d pose0 = Vector3d::Zero();
  for (int i = 0; i < c.initial_pose_size(); ++i) pose0[i] = c.initial_pose(i);
  try {
    driver_ = std::make_unique<SimBaseDriver>(c.sim(), pose0,
                                              kind_holonomic_ ? nullptr : &std::get<kin::DifferentialDriveBase>(model_), limits_);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  participant_ = mw::Participant::create(rt::participant_options(c.dds(), origin));
}

void BaseComponent::run(const std::atomic<bool>& stop) {
  const std::string& me = cfg_.instance();
  const std::string base = "duet/" + cfg_.robot_name() + "/" + me + "/";
  rt::PeriodicLoop loop(cfg_.rate_hz(), &stop);
  // In phase with every other subsystem of this rate on the host: an event-driven planner gets one set of states.
  loop.align_to_clock();
  mw::Publisher<mw::KinematicState> state_pub(*participant_, base + "state", mw::state_qos(loop.period_ns()));
  mw::Publisher<mw::BaseOdometry> odom_pub(*participant_, base + "odometry", mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::JointVelocityCommand> cmd_sub(*participant_, base + "command", mw::command_reader_qos());
  rt::HealthReporter health(*participant_, base + "health", me, "base_odometry", cfg_.rate_hz());
  rt::CommandGate gate(me, limits_, static_cast<std::int64_t>(cfg_.command_timeout_s() * 1e9));
  const int n = inputs();
  mw::KinematicState s;
  s.subsystem = me;
  s.header.frame_id = "world";
  s.joint_names = kind_holonomic_ ? std::vector<std::string>{"x", "y", "phi"} : std::vector<std::string>{"wheel_right", "wheel_left"};
  s.velocity_limits.assign(limits_.data(), limits_.data() + n);
  s.lower_limits.assign(static_cast<std::size_t>(n), -INFINITY);
  s.upper_limits.assign(static_cast<std::size_t>(n), INFINITY);
  s.jacobian.resize(static_cast<std::size_t>(8 * n));
  mw::BaseOdometry odom;
  odom.header.frame_id = "world";
  mw::JointVelocityCommand cmd;
  mw::SampleInfo cmd_info;
  Vector3d pose;
  VectorXq u(n);
  rt::SoleWriterGuard<mw::KinematicState> sole(*participant_, base + "state", rt::mono_ns());
  std::string refusal;
  rt::log_info(me, std::string("active: ") + cfg_.kind() + " base at " + std::to_string(cfg_.rate_hz()) + " Hz, " +
                       mw::backend_name(participant_->backend()) + " domain " + std::to_string(participant_->domain()));
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    const std::int64_t now = rt::wall_ns();
    while (cmd_sub.take(cmd, &cmd_info)) gate.offer(cmd, now, cmd_info.writer_id);
    gate.log_rejections(me, wake);
    // One publisher per instance: a newcomer refuses, an established component reports the intruder.
    refusal = sole.component_poll(loop.cycles(), wake, me, participant_->domain());
    if (!refusal.empty()) break;
    driver_->write(wake, gate.output(now));
    driver_->read(wake, pose, u);
    dq::DualQuaternion x;
    Jacobian8 J;
    std::visit(
        [&](const auto& m) {
          x = m.fkm(pose);
          J = m.pose_jacobian(pose);
        },
        model_);
    s.header.stamp_ns = now;
    ++s.header.seq;
    s.pose = mw::DualQuaternion::from(x);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < n; ++c) s.jacobian[static_cast<std::size_t>(r * n + c)] = J(r, c);
    s.q.assign(pose.data(), pose.data() + 3);
    s.qdot.assign(u.data(), u.data() + n);
    state_pub.publish(s);
    odom.header = s.header;
    odom.x = pose[0], odom.y = pose[1], odom.phi = pose[2];
    const Vector3d rates = kind_holonomic_ ? Vector3d(u[0], u[1], u[2])
                                           : Vector3d(std::get<kin::DifferentialDriveBase>(model_).wheel_map(pose[2]) *
                                                      Eigen::Vector2d(u[0], u[1]));
    odom.vx = rates[0], odom.vy = rates[1], odom.omega = rates[2];
    if (kind_holonomic_) odom.wheel_rates.clear();
    else odom.wheel_rates.assign(u.data(), u.data() + 2);
    odom_pub.publish(odom);
    health.maybe_publish(wake, loop, gate.accepted(), gate.rejected(), "active", gate.last_rejection());
    loop.end_cycle(rt::mono_ns());
  }
  driver_->write(rt::mono_ns(), VectorXq::Zero(n));
  if (!refusal.empty()) {
    health.maybe_publish(rt::mono_ns() + 1000000000, loop, gate.accepted(), gate.rejected(), "error", refusal);
    throw ConfigError(refusal);
  }
  health.maybe_publish(rt::mono_ns() + 1000000000, loop, gate.accepted(), gate.rejected(), "stopped", gate.last_rejection());
  const rt::LoopStats st = loop.stats();
  rt::log_info(me, "stopped after " + std::to_string(st.cycles) + " cycles: rate " + std::to_string(st.measured_rate_hz) +
                       " Hz, period p50 " + std::to_string(st.period_p50_us) + " us, p99 " + std::to_string(st.period_p99_us) + " us");
}

}  // namespace duet::components
