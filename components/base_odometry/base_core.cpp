// SPDX-License-Identifier: Apache-2.0
#include "base_core.hpp"

#include <utility>
#include <cmath>

#include "drivers/kobuki/kobuki_base_driver.hpp"
#include "drivers/mujoco/mujoco_base_driver.hpp"
#include "drivers/sim/sim_base_driver.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/mw/jacobian_layout.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/realtime.hpp"

namespace duet::components {

config::BaseComponentConfig load_base_config(const std::string& path) {
  config::BaseComponentConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("base");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing (the robot's name in topics)");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  rt::check_realtime(c.realtime(), path);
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
  DUET_THROW_UNLESS(ConfigError, c.driver().empty() || c.driver() == "sim" || c.driver() == "kobuki" || c.driver() == "mujoco",
                    path, ": driver: unknown driver '", c.driver(), "' (known: sim, kobuki, mujoco)");
  if (c.driver() == "kobuki") {
    // The driver speaks in the Kobuki's own constants; a component file that says otherwise is a mistake.
    DUET_THROW_UNLESS(ConfigError, c.kind() == "differential", path, ": kind: '", c.kind(), "', a Kobuki is differential");
    DUET_THROW_UNLESS(ConfigError, std::abs(c.wheel_radius() - 0.035) < 1e-9 && std::abs(c.half_track() - 0.115) < 1e-9,
                      path, ": wheel_radius ", c.wheel_radius(), " / half_track ", c.half_track(),
                      ": the Kobuki's are 0.035 m and 0.115 m (wheelbase 0.23 m)");
  }
  return c;
}

BaseCore::BaseCore(const config::BaseComponentConfig& c, const std::string& origin)
    : cfg_(c), holonomic_(c.kind() == "holonomic"), model_(kin::HolonomicBase{}) {
  if (!holonomic_) model_ = kin::DifferentialDriveBase(c.wheel_radius(), c.half_track());
  limits_ = holonomic_ ? VectorXq(Vector3d(1.0, 1.0, 1.0)) : VectorXq(Eigen::Vector2d(10.0, 10.0));
  for (int i = 0; i < c.input_limits_size(); ++i) limits_[i] = c.input_limits(i);
  Vector3d pose0 = Vector3d::Zero();
  for (int i = 0; i < c.initial_pose_size(); ++i) pose0[i] = c.initial_pose(i);
  try {
    if (c.driver() == "kobuki")
      driver_ = std::make_unique<KobukiBaseDriver>(c.kobuki(), pose0, origin);
    else if (c.driver() == "mujoco")
      driver_ = std::make_unique<MujocoBaseDriver>(c.mujoco(), c.instance(), rt::participant_options(c.dds(), origin).domain, c.rate_hz(),
                                                   holonomic_ ? nullptr : &std::get<kin::DifferentialDriveBase>(model_));
    else
      driver_ = std::make_unique<SimBaseDriver>(c.sim(), pose0,
                                                holonomic_ ? nullptr : &std::get<kin::DifferentialDriveBase>(model_), limits_);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  gate_ = std::make_unique<rt::CommandGate>(c.instance(), limits_, static_cast<std::int64_t>(c.command_timeout_s() * 1e9));
  const int n = inputs();
  state_.subsystem = c.instance();
  state_.header.frame_id = "world";
  state_.joint_names = holonomic_ ? std::vector<std::string>{"x", "y", "phi"} : std::vector<std::string>{"wheel_right", "wheel_left"};
  state_.velocity_limits.assign(limits_.data(), limits_.data() + n);
  state_.lower_limits.assign(static_cast<std::size_t>(n), -INFINITY);
  state_.upper_limits.assign(static_cast<std::size_t>(n), INFINITY);
  state_.jacobian.resize(static_cast<std::size_t>(8 * n));
  state_.q.resize(3);
  state_.qdot.resize(static_cast<std::size_t>(n));
  odom_.header.frame_id = "world";
  u_ = VectorXq::Zero(n);
}

void BaseCore::activate(rt::MonoTime now) { activation_changed_ = health_.report(driver_->activate(now), now); }

void BaseCore::offer(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer, rt::WallTime tick) {
  if (health_.in_fault()) {
    ++refused_in_fault_;
    return;
  }
  gate_->offer(c, received.ns, writer, tick.ns);
}

bool BaseCore::step(rt::MonoTime now, rt::WallTime stamp, rt::WallTime tick) {
  const int n = inputs();
  // activate()'s transition (a driver that refused from the start) is reported with this first cycle's.
  const bool activated = std::exchange(activation_changed_, false);
  bool recovered = false;
  const bool run = health_.ready(now, [&] { return driver_->activate(now); }, recovered);
  health_changed_ = recovered || activated;
  if (!run) return false;
  if (health_changed_) gate_->reset();  // nothing from before the fault is executed after it
  const rt::DriverStatus w = driver_->write(now, gate_->output(stamp.ns, tick.ns));
  Vector3d pose;
  const rt::DriverStatus rd = driver_->read(now, pose, u_);
  const rt::DriverStatus st = w.worst(rd);
  health_changed_ = health_.report(st, now) || health_changed_;
  if (st.is_fault()) {
    driver_->deactivate(now);
    gate_->reset();
    return false;
  }
  dq::DualQuaternion x;
  Jacobian8 J;
  std::visit(
      [&](const auto& m) {
        x = m.fkm(pose);
        J = m.pose_jacobian(pose);
      },
      model_);
  state_.header.stamp_ns = stamp.ns;
  ++state_.header.seq;
  state_.pose = mw::DualQuaternion::from(x);
  mw::pack_jacobian(J, state_.jacobian);
  state_.q.assign(pose.data(), pose.data() + 3);
  state_.qdot.assign(u_.data(), u_.data() + n);
  state_.applied_cycle = gate_->applied_cycle();
  odom_.header = state_.header;
  odom_.x = pose[0], odom_.y = pose[1], odom_.phi = pose[2];
  const Vector3d rates = holonomic_ ? Vector3d(u_[0], u_[1], u_[2])
                                    : Vector3d(std::get<kin::DifferentialDriveBase>(model_).wheel_map(pose[2]) *
                                               Eigen::Vector2d(u_[0], u_[1]));
  odom_.vx = rates[0], odom_.vy = rates[1], odom_.omega = rates[2];
  if (holonomic_) odom_.wheel_rates.clear();
  else odom_.wheel_rates.assign(u_.data(), u_.data() + 2);
  return true;
}

void BaseCore::deactivate(rt::MonoTime now) { driver_->deactivate(now); }

}  // namespace duet::components
