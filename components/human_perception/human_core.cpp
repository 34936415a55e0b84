// SPDX-License-Identifier: Apache-2.0
#include "human_core.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "duet/cfg/file_paths.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/rate.hpp"

namespace duet::components {

config::HumanComponentConfig load_human_config(const std::string& path) {
  config::HumanComponentConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("human");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing (the robot's name in topics)");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  if (c.frame_id().empty()) c.set_frame_id("world");
  c.set_rate_hz(rt::resolve_rate_hz(c.has_rate_hz(), c.rate_hz(), 10, path, 2000));
  if (c.command_timeout_s() == 0) c.set_command_timeout_s(0.5);
  return c;
}

HumanCore::HumanCore(const config::HumanComponentConfig& c, const std::string& origin, const std::string& dir)
    : cfg_(c), driver_(make_human_driver(c, origin, dir)), rng_(c.tracker().seed()) {
  if (c.driver().empty() || c.driver() == "sim") {
    watched_ = c.sim().react().planner();
    if (!watched_.empty()) cfg::check_name(watched_, origin, "sim.react.planner");  // it becomes a topic name
  } else {
    DUET_THROW_UNLESS(ConfigError, !c.sim().has_react(), origin, ": sim.react: only for driver sim (this is '", c.driver(), "')");
  }
  DUET_THROW_UNLESS(ConfigError, c.tracker().noise_std() >= 0 && c.tracker().noise_std() <= 0.1, origin, ": tracker.noise_std: ",
                    c.tracker().noise_std(), ", expected 0..0.1 m");
  DUET_THROW_UNLESS(ConfigError, c.tracker().calibration().empty() || c.tracker().x_t_m_size() == 0, origin,
                    ": tracker: give calibration or x_t_m, not both");
  if (!c.tracker().calibration().empty() || c.tracker().x_t_m_size() > 0) {
    DUET_THROW_UNLESS(ConfigError, c.driver() != "fes_arm" && c.driver() != "natnet", origin, ": tracker.",
                      c.tracker().calibration().empty() ? "x_t_m" : "calibration", ": not for driver '", c.driver(),
                      "' (fes_arm models the arm in the robot's frame; natnet has natnet.tracker_pose)");
    dq::DualQuaternion x_t_m;
    if (!c.tracker().calibration().empty()) {
      const std::string f = cfg::path_in(dir, c.tracker().calibration());
      config::BallInHoopCalibrationFile cal;
      cfg::load_yaml_file(f, cal);
      x_t_m = kin::frame_from_config(cal.x_t_m(), f, "x_T_M");
    } else {
      x_t_m = kin::frame_from_config(c.tracker().x_t_m(), origin, "tracker.x_t_m");
    }
    in_m_ = true;
    m_to_robot_ = dq::conj(x_t_m);
  }
  for (int i = 0; i < c.tracker().dropouts_size(); ++i) {
    const auto& d = c.tracker().dropouts(i);
    DUET_THROW_UNLESS(ConfigError, std::isfinite(d.at_s()) && d.at_s() >= 0 && std::isfinite(d.for_s()) && d.for_s() > 0 && d.for_s() <= 3600,
                      origin, ": tracker.dropouts[", i, "]: at_s ", d.at_s(), ", for_s ", d.for_s(), ", expected at_s >= 0 and 0 < for_s <= 3600 s");
  }
  state_.header.frame_id = c.frame_id();
  const int n = driver_->dof();
  VectorXq lower, upper, velocity;
  driver_->limits(lower, upper, velocity);
  gate_ = std::make_unique<rt::CommandGate>(c.instance(), n > 0 ? velocity : VectorXq(), static_cast<std::int64_t>(c.command_timeout_s() * 1e9));
  hand_.header.frame_id = c.frame_id();
  hand_.subsystem = c.instance();
  hand_.q.assign(static_cast<std::size_t>(n), 0.0);
  hand_.qdot.assign(static_cast<std::size_t>(n), 0.0);
  hand_.jacobian.assign(static_cast<std::size_t>(8 * n), 0.0);
  for (int i = 0; i < n; ++i) {
    hand_.joint_names.push_back(n == 1 ? "elbow" : "joint" + std::to_string(i));
    hand_.lower_limits.push_back(lower[i]);
    hand_.upper_limits.push_back(upper[i]);
    hand_.velocity_limits.push_back(velocity[i]);
  }
}

void HumanCore::activate(rt::MonoTime now) {
  activated_at_ = now;
  activation_changed_ = health_.report(driver_->activate(now), now);  // reported with the first step's
}

void HumanCore::offer_rates(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer) {
  if (gate_->offer(c, received.ns, writer) != rt::CommandVerdict::kAccepted) last_error_ = gate_->last_rejection();
}

std::string HumanCore::offer_fes(const mw::FesCommand& c, rt::WallTime received, std::uint64_t writer) {
  const std::int64_t now = received.ns;
  if (owned_ && writer != owner_ && now - owner_last_ > rt::CommandGate::kOwnerReleaseNs) owned_ = false;
  if (owned_ && writer != owner_) {
    ++rejected_;
    last_error_ = "FesCommand " + std::to_string(c.header.seq) + " rejected: from a second commander — the owner's command goes on";
    return rejected_ % 1000 == 1 ? last_error_ : "";
  }
  cmd_ = c;
  hand_changed_ = false;
  if (cmd_.valid_until_ns >= now && std::isfinite(cmd_.elbow_flexion_angle)) {
    hand_changed_ = cmd_.hand_open != hand_open_;
    hand_open_ = cmd_.hand_open;
    ++accepted_;
    owned_ = true;
    owner_ = writer;
    owner_last_ = now;
    cmd_until_ = std::min(cmd_.valid_until_ns, now + static_cast<std::int64_t>(cfg_.command_timeout_s() * 1e9));
    return "";
  }
  ++rejected_;
  cmd_until_ = 0;
  last_error_ = "FesCommand " + std::to_string(cmd_.header.seq) + " rejected: " +
                (std::isfinite(cmd_.elbow_flexion_angle) ? "past its validity deadline" : "not finite") + " — stimulation off";
  return last_error_;
}

bool HumanCore::step(rt::MonoTime now, rt::WallTime stamp) {
  const double t = now.seconds_since(activated_at_);  // the dropouts' time line
  const std::int64_t stamp_ns = stamp.ns;
  // A tracker dropout: no pose, so no closed loop on the arm — stimulation off, nothing published.
  bool silent = false;
  for (const auto& d : cfg_.tracker().dropouts()) silent = silent || (t >= d.at_s() && t < d.at_s() + d.for_s());
  rt::DriverStatus st = rt::DriverStatus::ok();
  if (!silent && driver_->dof() > 0 && gate_->in_force(stamp_ns)) st = driver_->write(now, gate_->output(stamp_ns));
  driver_->stimulate(now, cmd_, !silent && stamp_ns <= cmd_until_);
  bool fresh = false;
  st = st.worst(driver_->read(now, state_, fresh));
  health_changed_ = health_.report(silent ? rt::DriverStatus::fault("tracker dropout: no pose") : st, now) || std::exchange(activation_changed_, false);
  if (silent && !in_dropout_) last_error_ = "tracker dropout at t = " + std::to_string(t) + " s: nothing published, stimulation off";
  in_dropout_ = silent;
  if (!fresh || silent) return false;
  if (in_m_) {  // the tracker's measures, in M, into the robot's frame
    state_.hand = mw::DualQuaternion::from(m_to_robot_ * state_.hand.to_dq());
    state_.wrist = mw::DualQuaternion::from(m_to_robot_ * state_.wrist.to_dq());
    state_.elbow = mw::DualQuaternion::from(m_to_robot_ * state_.elbow.to_dq());
  }
  if (cfg_.tracker().noise_std() > 0) {
    const Vector3d n(noise_(rng_), noise_(rng_), noise_(rng_));
    state_.hand = mw::DualQuaternion::from(dq::from_translation(cfg_.tracker().noise_std() * n) * state_.hand.to_dq());
  }
  state_.header.stamp_ns = stamp_ns;
  ++state_.header.seq;
  // The hand as a subsystem: x_H, J_H = ∂vec x_H/∂θ_H, θ_H and its rate (difference of the modelled angle).
  hand_.applied_cycle = gate_->applied_cycle();
  hand_.header = state_.header;
  hand_.pose = state_.hand;
  const double dt = last_t_ < 0 ? 0.0 : t - last_t_;
  last_t_ = t;
  for (std::size_t i = 0; i < hand_.q.size() && i < state_.arm_q.size(); ++i) {
    hand_.qdot[i] = dt > 0 ? (state_.arm_q[i] - hand_.q[i]) / dt : 0.0;
    hand_.q[i] = state_.arm_q[i];
  }
  for (std::size_t k = 0; k < hand_.jacobian.size() && k < state_.arm_jacobian.size(); ++k) hand_.jacobian[k] = state_.arm_jacobian[k];
  return true;
}

}  // namespace duet::components
