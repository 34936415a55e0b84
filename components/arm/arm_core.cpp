// SPDX-License-Identifier: Apache-2.0
#include "arm_core.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "duet/cfg/file_paths.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/jacobian_layout.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/rt/rate.hpp"
#include "duet/rt/realtime.hpp"

namespace duet::components {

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
  rt::check_realtime(c.realtime(), path);
  if (c.kind().empty()) c.set_kind("arm");
  DUET_THROW_UNLESS(ConfigError, c.kind() == "arm" || c.kind() == "torso", path, ": kind: '", c.kind(),
                    "', expected arm or torso");
  return c;
}

namespace {
std::string robot_path(const config::ArmComponentConfig& c, const std::string& dir) {
  return cfg::path_in(dir, c.robot());
}
void assign(std::vector<double>& dst, const VectorXq& v) { dst.assign(v.data(), v.data() + v.size()); }
}  // namespace

ArmCore::ArmCore(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir)
    : cfg_(c),
      chain_(kin::load_robot(robot_path(c, dir))),
      driver_(make_arm_driver(c, origin)),
      gate_(c.instance(), chain_.velocity_limits(), static_cast<std::int64_t>(c.command_timeout_s() * 1e9)) {
  const int n = chain_.dof();
  VectorXq q0 = VectorXq::Zero(n);
  if (c.initial_q_size() != 0) {
    DUET_THROW_UNLESS(ConfigError, c.initial_q_size() == n, origin, ": initial_q: has ", c.initial_q_size(),
                      " entries, expected ", n, " (the joints of ", chain_.name(), ")");
    for (int i = 0; i < n; ++i) {
      const double v = c.initial_q(i);
      DUET_THROW_UNLESS(ConfigError, v >= chain_.lower_limits()[i] && v <= chain_.upper_limits()[i], origin,
                        ": initial_q[", i, "]: ", v, " is outside the joint limits [", chain_.lower_limits()[i], ", ",
                        chain_.upper_limits()[i], "]");
      q0[i] = v;
    }
  }
  driver_->configure(chain_, q0);
  state_.subsystem = c.instance();
  state_.header.frame_id = c.mount_frame().empty() ? "mount" : c.mount_frame();
  state_.joint_names = chain_.joint_names();
  assign(state_.lower_limits, chain_.lower_limits());
  assign(state_.upper_limits, chain_.upper_limits());
  assign(state_.velocity_limits, chain_.velocity_limits());
  state_.jacobian.resize(static_cast<std::size_t>(8 * n));
  state_.q.resize(static_cast<std::size_t>(n));
  state_.qdot.resize(static_cast<std::size_t>(n));
  q_ = q0;
  qdot_ = VectorXq::Zero(n);
  configure_frames(origin);
}

// `frames:` of the file, checked against the robot's joints: each becomes one KinematicFrame of every state.
void ArmCore::configure_frames(const std::string& origin) {
  const auto& fs = cfg_.frames();
  DUET_THROW_UNLESS(ConfigError, static_cast<std::size_t>(fs.size()) <= mw::kMaxStateFrames, origin, ": frames: ", fs.size(),
                    " frames, expected at most ", mw::kMaxStateFrames);
  const std::vector<std::string> joints = chain_.joint_names();
  for (int k = 0; k < fs.size(); ++k) {
    const config::StateFrame& f = fs[k];
    const std::string where = origin + ": frames[" + std::to_string(k) + "]";
    cfg::check_name(f.name(), origin, "frames[" + std::to_string(k) + "].name");
    for (int j = 0; j < k; ++j)
      DUET_THROW_UNLESS(ConfigError, fs[j].name() != f.name(), where, ".name: '", f.name(), "' is also frames[", j, "]'s");
    const auto it = std::find(joints.begin(), joints.end(), f.joint());
    std::string known;
    for (const std::string& j : joints) known += (known.empty() ? "" : ", ") + j;
    DUET_THROW_UNLESS(ConfigError, it != joints.end(), where, ".joint: '", f.joint(), "' is not a joint of ", cfg_.robot(),
                      " (", known, ")");
    DUET_THROW_UNLESS(ConfigError, f.point_size() == 0 || f.point_size() == 3, where, ".point: ", f.point_size(),
                      " numbers, expected [x, y, z] in metres");
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < f.point_size(); ++i) {
      DUET_THROW_UNLESS(ConfigError, std::isfinite(f.point(i)) && std::abs(f.point(i)) <= 10, where, ".point[", i, "]: ",
                        f.point(i), ", expected a finite offset within 10 m");
      p[i] = f.point(i);
    }
    frames_.push_back({static_cast<int>(it - joints.begin()) + 1, dq::from_translation(p)});
    mw::KinematicFrame out;
    out.name = f.name();
    out.jacobian.resize(state_.jacobian.size());
    state_.frames.push_back(std::move(out));
  }
}

// Each frame at this cycle's q, from the same q as the tip: x_f = x_link · at, J_f = H⁻(at) J_link (no heap).
void ArmCore::update_frames() {
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const FrameSpec& f = frames_[k];
    const dq::DualQuaternion x = chain_.fkm(q_, f.link) * f.at;
    const Jacobian8 J = dq::hminus8(f.at) * chain_.pose_jacobian(q_, f.link);
    state_.frames[k].pose = mw::DualQuaternion::from(x);
    mw::pack_jacobian(J, state_.frames[k].jacobian);
  }
}

void ArmCore::activate(rt::MonoTime now) { activation_changed_ = health_.report(driver_->activate(now), now); }

void ArmCore::offer(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer, rt::WallTime tick) {
  if (health_.in_fault()) {
    ++refused_in_fault_;  // nothing moves a subsystem in fault; the gate keeps no command for after it
    return;
  }
  gate_.offer(c, received.ns, writer, tick.ns);
}

const mw::KinematicState* ArmCore::step(rt::MonoTime now, rt::WallTime stamp, rt::WallTime tick) {
  // activate()'s transition (a driver that refused from the start) is reported with this first cycle's.
  const bool activated = std::exchange(activation_changed_, false);
  bool recovered = false;
  const bool run = health_.ready(now, [&] { return driver_->activate(now); }, recovered);
  health_changed_ = recovered || activated;
  if (!run) return nullptr;
  if (health_changed_) gate_.reset();  // nothing from before the fault is executed after it
  const rt::DriverStatus w = driver_->write(now, gate_.output(stamp.ns, tick.ns));
  const rt::DriverStatus rd = driver_->read(now, q_, qdot_);
  rt::DriverStatus st = w.worst(rd);
  // Whatever the driver (a world gone unstable, a device's garbage): a non-finite joint value is never published.
  if (!st.is_fault() && !(q_.allFinite() && qdot_.allFinite()))
    st = rt::DriverStatus::fault("the driver returned a non-finite joint position or rate");
  health_changed_ = health_.report(st, now) || health_changed_;
  if (st.is_fault()) {
    driver_->deactivate(now);  // at rest by the driver's own means
    gate_.reset();
    return nullptr;
  }
  dq::DualQuaternion x;
  Jacobian8 J;
  chain_.fkm_and_jacobian(q_, x, J);
  state_.header.stamp_ns = stamp.ns;
  ++state_.header.seq;
  state_.pose = mw::DualQuaternion::from(x);
  mw::pack_jacobian(J, state_.jacobian);
  assign(state_.q, q_);
  assign(state_.qdot, qdot_);
  state_.applied_cycle = gate_.applied_cycle();
  update_frames();
  return &state_;
}

void ArmCore::deactivate(rt::MonoTime now) {
  driver_->write(now, VectorXq::Zero(chain_.dof()));
  driver_->deactivate(now);
}

}  // namespace duet::components
