// SPDX-License-Identifier: Apache-2.0
// The three human drivers: sim (scripted person and hand), replay (tracker CSV), fes_arm (chapter 5 arm model).
#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../human_driver.hpp"
#include "natnet_human_driver.hpp"
#include "duet/cfg/file_paths.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/kin/serial_chain.hpp"
#include "fes_forearm.hpp"
#include "hand_script.hpp"

namespace duet::components {
namespace {

using dq::DualQuaternion;

DualQuaternion frame_or(const google::protobuf::RepeatedField<double>& v, const std::string& origin, const std::string& field,
                        const DualQuaternion& fallback) {
  return v.empty() ? fallback : kin::frame_from_config(v, origin, field);
}

// A person modelled or replayed on its own time line: seconds since the driver's first activation (a
// re-activation does not restart the script). The subclasses say what happens at time t.
class ScriptedHuman : public HumanDriver {
 public:
  rt::DriverStatus activate(rt::MonoTime now) noexcept override {
    if (!started_) t0_ = now, started_ = true;
    return rt::DriverStatus::ok();
  }
  rt::DriverStatus read(rt::MonoTime now, mw::HumanState& out, bool& fresh) noexcept final {
    fresh = read_at(seconds(now), out);
    return rt::DriverStatus::ok();
  }
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& qdot) noexcept final {
    rates_at(seconds(now), qdot);
    return rt::DriverStatus::ok();
  }
  void stimulate(rt::MonoTime now, const mw::FesCommand& c, bool valid) noexcept final { stimulate_at(seconds(now), c, valid); }
  void observe(rt::MonoTime now, const mw::TaskStatus& s) noexcept final { observe_at(seconds(now), s); }

 protected:
  virtual bool read_at(double t, mw::HumanState& out) noexcept = 0;
  virtual void rates_at(double /*t*/, const VectorXq& /*qdot*/) noexcept {}
  virtual void stimulate_at(double /*t*/, const mw::FesCommand& /*c*/, bool /*valid*/) noexcept {}
  virtual void observe_at(double /*t*/, const mw::TaskStatus& /*s*/) noexcept {}

 private:
  double seconds(rt::MonoTime now) const noexcept { return started_ ? now.seconds_since(t0_) : 0.0; }
  rt::MonoTime t0_;
  bool started_{false};
};

class SimHuman final : public ScriptedHuman {
 public:
  SimHuman(const config::SimHumanSettings& s, const std::string& origin) : s_(s), script_(s, origin), rng_(s.seed()) {
    DUET_THROW_UNLESS(ConfigError, s.start_size() == 0 || s.start_size() == 3, origin, ": sim.start: has ", s.start_size(),
                      " entries, expected 3 [x, y, phi]");
    DUET_THROW_UNLESS(ConfigError, s.goal_size() == 0 || s.goal_size() == 2, origin, ": sim.goal: has ", s.goal_size(),
                      " entries, expected 2 [x, y]");
    // Bounded like every simulated quantity: a person walks at most 3 m/s, tracker noise is at most 10 cm.
    DUET_THROW_UNLESS(ConfigError, s.walk_speed() >= 0 && s.walk_speed() <= 3, origin, ": sim.walk_speed: ", s.walk_speed(),
                      ", expected 0..3 m/s");
    DUET_THROW_UNLESS(ConfigError, s.noise_std() >= 0 && s.noise_std() <= 0.1, origin, ": sim.noise_std: ", s.noise_std(),
                      ", expected 0..0.1 m");
    DUET_THROW_UNLESS(ConfigError, s.hand_circle_radius() >= 0 && s.hand_circle_radius() <= 1, origin,
                      ": sim.hand_circle_radius: ", s.hand_circle_radius(), ", expected 0..1 m");
    DUET_THROW_UNLESS(ConfigError, std::isfinite(s.walk_after_s()) && s.walk_after_s() >= 0, origin, ": sim.walk_after_s: ",
                      s.walk_after_s(), ", expected >= 0 s");
    DUET_THROW_UNLESS(ConfigError, s.hand_circle_radius() == 0 || s.hand_circle_period_s() > 0, origin,
                      ": sim.hand_circle_period_s: ", s.hand_circle_period_s(), ", expected > 0 with a hand circle");
    start_ = s.start_size() ? Vector3d(s.start(0), s.start(1), s.start(2)) : Vector3d(2.0, 0.0, M_PI);
    goal_ = s.goal_size() ? Eigen::Vector2d(s.goal(0), s.goal(1)) : start_.head<2>();
    speed_ = s.walk_speed() > 0 ? s.walk_speed() : 0.5;
    hand_ = frame_or(s.hand_offset(), origin, "sim.hand_offset", dq::from_translation(Vector3d(0.3, 0.0, 1.0)));
    elbow_ = frame_or(s.elbow_offset(), origin, "sim.elbow_offset", dq::from_translation(Vector3d(0.1, 0.0, 1.1)));
  }
  bool read_at(double t, mw::HumanState& out) noexcept override {
    if (!script_.empty()) return read_spots(t, out);
    // Stand for walk_after_s, walk in a straight line to the goal, then stand.
    const Eigen::Vector2d d = goal_ - start_.head<2>();
    const double len = d.norm(), travelled = std::clamp(speed_ * (t - s_.walk_after_s()), 0.0, len);
    const Eigen::Vector2d p = len > 0 ? Eigen::Vector2d(start_.head<2>() + d * (travelled / len)) : Eigen::Vector2d(start_.head<2>());
    const DualQuaternion person = dq::from_rotation_translation(dq::rotation(start_[2], Vector3d::UnitZ()), {0, p.x(), p.y(), 0});
    DualQuaternion hand = person * hand_;
    if (s_.hand_circle_radius() > 0) {
      const double a = 2 * M_PI * t / s_.hand_circle_period_s();
      const Vector3d c(0, s_.hand_circle_radius() * std::cos(a), s_.hand_circle_radius() * std::sin(a));
      hand = person * dq::from_translation(c) * hand_;
    }
    if (s_.noise_std() > 0) {
      const Vector3d n(noise_(rng_), noise_(rng_), noise_(rng_));
      hand = dq::from_translation(s_.noise_std() * n) * hand;
    }
    out.hand = mw::DualQuaternion::from(hand);
    out.wrist = out.hand;
    out.elbow = mw::DualQuaternion::from(person * elbow_);
    out.has_wrist = true;
    out.has_elbow = true;
    out.arm_q.clear();
    out.arm_jacobian.clear();
    return true;
  }

 private:
  void observe_at(double t, const mw::TaskStatus& s) noexcept override { script_.observe(t, s); }

  // The scripted hand (hand_script.hpp), with the tracker-side noise of the sim person.
  bool read_spots(double t, mw::HumanState& out) noexcept {
    DualQuaternion hand = script_.pose(t);
    if (s_.noise_std() > 0) {
      const Vector3d n(noise_(rng_), noise_(rng_), noise_(rng_));
      hand = dq::from_translation(s_.noise_std() * n) * hand;
    }
    out.hand = mw::DualQuaternion::from(hand);
    out.wrist = out.hand;
    out.elbow = out.hand;
    out.has_wrist = true;
    out.has_elbow = false;
    out.arm_q.clear();
    out.arm_jacobian.clear();
    return true;
  }

  config::SimHumanSettings s_;
  HandScript script_;
  Vector3d start_;
  Eigen::Vector2d goal_;
  double speed_;
  DualQuaternion hand_, elbow_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

class ReplayHuman final : public ScriptedHuman {
 public:
  ReplayHuman(const config::ReplayHumanSettings& s, const std::string& origin, const std::string& dir) : loop_(s.loop()) {
    DUET_THROW_UNLESS(ConfigError, !s.file().empty(), origin, ": replay.file: missing (a CSV tracker log)");
    const std::string path = cfg::path_in(dir, s.file());
    std::ifstream in(path);
    DUET_THROW_UNLESS(ConfigError, in.good(), origin, ": replay.file: ", path, ": cannot open");
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) continue;  // comments, header
      std::stringstream ss(line);
      std::string cell;
      std::vector<double> v;
      while (std::getline(ss, cell, ',')) {
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        DUET_THROW_UNLESS(ConfigError, end != cell.c_str() && std::isfinite(x), path, ":", line_no, ": '", cell,
                          "' is not a finite number");
        v.push_back(x);
      }
      DUET_THROW_UNLESS(ConfigError, v.size() == 9, path, ":", line_no, ": has ", v.size(),
                        " values, expected 9 (t, w, x, y, z, dw, dx, dy, dz)");
      DUET_THROW_UNLESS(ConfigError, samples_.empty() || v[0] > samples_.back().first, path, ":", line_no, ": time ", v[0],
                        " does not increase");
      Vector8d q;
      q << v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
      const DualQuaternion x = DualQuaternion::from_vec8(q);
      DUET_THROW_UNLESS(ConfigError, dq::is_unit(x, 1e-6), path, ":", line_no, ": the pose is not a unit dual quaternion");
      samples_.emplace_back(v[0], dq::normalize(x));
    }
    DUET_THROW_UNLESS(ConfigError, !samples_.empty(), path, ": no samples");
  }
  bool read_at(double t, mw::HumanState& out) noexcept override {
    if (i_ >= samples_.size()) {
      if (!loop_) return false;  // the log is over: publish nothing more (the planner sees the data go stale)
      cycle_start_ = t;
      i_ = 0;
    }
    const double tl = samples_.front().first + (t - cycle_start_);
    if (samples_[i_].first > tl) return false;  // between two samples of the log: its own rate
    while (i_ + 1 < samples_.size() && samples_[i_ + 1].first <= tl) ++i_;  // skip what we were too late for
    out.hand = mw::DualQuaternion::from(samples_[i_].second);
    out.has_wrist = out.has_elbow = false;
    out.arm_q.clear();
    out.arm_jacobian.clear();
    ++i_;
    return true;
  }

 private:
  std::vector<std::pair<double, DualQuaternion>> samples_;
  bool loop_;
  std::size_t i_{0};
  double cycle_start_{0};
};

class FesArm final : public ScriptedHuman {
 public:
  FesArm(const config::FesArmSettings& s, const std::string& origin, const std::string& dir)
      : forearm_(kin::SerialChain::from_dh("fes_forearm", {kin::DhRow{0.0, 0.0, 0.3, 0.0, kin::JointType::kRevolute}},
                                           kin::DhConvention::kStandard, elbow_of(s, origin, dir))),
        model_(params_of(s, origin), s.initial_angle()) {
    kp_ = s.kp() != 0 ? s.kp() : 4.0;
    ki_ = s.ki() != 0 ? s.ki() : 2.0;
    DUET_THROW_UNLESS(ConfigError, kp_ > 0 && ki_ >= 0 && kp_ <= 1e3 && ki_ <= 1e3, origin, ": fes_arm: kp and ki must be positive and at most 1000");
    lo_ = model_.params().min_angle;
    hi_ = model_.params().max_angle;
  }
  void stimulate_at(double t, const mw::FesCommand& c, bool valid) noexcept override {
    if (last_rate_ >= 0 && t - last_rate_ < 1e-9) return;  // this cycle's rate command owns the set-point
    active_ = valid;
    target_ = std::clamp(c.elbow_flexion_angle, lo_, hi_);
  }
  // (5.5): the planner's θ̇_H moves the PI's set-point; the set-point stays within the joint range and at most
  // kLead ahead of (or behind) the measured angle — anti-windup of the integration, as a muscle slower than the
  // command must not accumulate a debt it would pay back later as a jump.
  void rates_at(double t, const VectorXq& qdot) noexcept override {
    const bool fresh = last_rate_ < 0 || t - last_rate_ > 0.1;  // not continuing the last cycles' commands
    const double dt = fresh ? 0.0 : t - last_rate_;
    last_rate_ = t;
    if (fresh) target_ = model_.theta();  // from where the arm is
    active_ = true;
    constexpr double kLead = 0.2;
    target_ = std::clamp(target_ + qdot[0] * dt, std::max(lo_, model_.theta() - kLead), std::min(hi_, model_.theta() + kLead));
  }
  int dof() const noexcept override { return 1; }
  void limits(VectorXq& lower, VectorXq& upper, VectorXq& velocity) const noexcept override {
    lower = VectorXq::Constant(1, lo_);
    upper = VectorXq::Constant(1, hi_);
    // The fastest the elbow can move: flexion at full stimulation, or passive extension from full flexion.
    const FesForearmParams& p = model_.params();
    velocity = VectorXq::Constant(1, std::max(p.flexion_gain * p.max_stimulation, p.relaxation_rate * (hi_ - lo_)));
  }
  bool read_at(double t, mw::HumanState& out) noexcept override {
    const double dt = last_ < 0 ? 0.0 : t - last_;
    last_ = t;
    // PI on the angle error with anti-windup (the integrator holds while the output saturates); the biceps can
    // only flex: u ∈ [0, umax]. Extension is passive (the model).
    double u = 0.0;
    if (active_) {
      const double e = target_ - model_.theta();
      const double unsat = kp_ * e + ki_ * integral_;
      u = std::clamp(unsat, 0.0, model_.params().max_stimulation);
      if (u == unsat || (unsat > model_.params().max_stimulation && e < 0) || (unsat < 0 && e > 0)) integral_ += e * dt;
    } else {
      integral_ = 0.0;
    }
    model_.step(t, u);
    const Eigen::Matrix<double, 1, 1> q(model_.theta());
    dq::DualQuaternion x;
    Jacobian8 J;
    forearm_.fkm_and_jacobian(q, x, J);
    if (model_.tilt() != 0) {  // the forearm out of the elbow's plane: turned about the elbow frame's x axis
      const DualQuaternion& e = forearm_.base();
      const DualQuaternion turn = e * dq::DualQuaternion(dq::rotation(model_.tilt(), Vector3d::UnitX())) * dq::conj(e);
      x = turn * x;
      J = dq::hplus8(turn) * J;
    }
    out.hand = mw::DualQuaternion::from(x);
    out.wrist = out.hand;
    out.elbow = mw::DualQuaternion::from(forearm_.base());
    out.has_wrist = out.has_elbow = true;
    out.arm_q.assign(1, model_.theta());
    out.arm_jacobian.resize(8);
    for (int r = 0; r < 8; ++r) out.arm_jacobian[static_cast<std::size_t>(r)] = J(r, 0);
    return true;
  }

 private:
  kin::SerialChain forearm_;
  FesForearm model_;
  double lo_, hi_, kp_, ki_;
  double target_{0}, integral_{0}, last_{-1}, last_rate_{-1};
  bool active_{false};

  // The model's parameters from the file, each checked (NaN fails every range).
  static FesForearmParams params_of(const config::FesArmSettings& s, const std::string& origin) {
    const auto in = [&](double v, double lo, double hi, const char* field, const char* unit) {
      DUET_THROW_UNLESS(ConfigError, v >= lo && v <= hi, origin, ": fes_arm.", field, ": ", v, ", expected ", lo, "..", hi, unit);
      return v;
    };
    FesForearmParams p;
    p.dead_time_s = in(s.dead_time_s(), 0, 0.5, "dead_time_s", " s");
    p.fatigue_per_s = in(s.fatigue_per_s(), 0, 0.1, "fatigue_per_s", " per s");
    p.involuntary_std = in(s.involuntary_std(), 0, 2, "involuntary_std", " rad/s");
    p.recruitment_threshold = in(s.recruitment_threshold(), 0, 0.9, "recruitment_threshold", "");
    p.extension_friction = in(s.extension_friction(), 0, 2, "extension_friction", " rad/s");
    p.out_of_plane_std = in(s.out_of_plane_std(), 0, 1, "out_of_plane_std", " rad/sqrt(s)");
    p.out_of_plane_return = s.out_of_plane_return() != 0 ? in(s.out_of_plane_return(), 0, 100, "out_of_plane_return", " 1/s") : 1.0;
    p.min_angle = in(s.min_angle(), -3.2, 3.2, "min_angle", " rad");
    p.max_angle = s.max_angle() != 0 ? in(s.max_angle(), -3.2, 3.2, "max_angle", " rad") : 2.4;
    DUET_THROW_UNLESS(ConfigError, p.min_angle < p.max_angle, origin, ": fes_arm.max_angle: ", p.max_angle, " must exceed min_angle ", p.min_angle);
    p.max_stimulation = s.max_stimulation() != 0 ? in(s.max_stimulation(), 1e-6, 1000, "max_stimulation", "") : 1.0;
    p.flexion_gain = s.flexion_gain() != 0 ? in(s.flexion_gain(), 1e-6, 1000, "flexion_gain", " rad/s") : 2.0;
    p.relaxation_rate = s.relaxation_rate() != 0 ? in(s.relaxation_rate(), 0, 1000, "relaxation_rate", " 1/s") : 0.5;
    DUET_THROW_UNLESS(ConfigError, std::isfinite(s.initial_angle()), origin, ": fes_arm.initial_angle: ", s.initial_angle(), ", expected a finite angle");
    p.seed = s.seed();
    return p;
  }

  static DualQuaternion elbow_of(const config::FesArmSettings& s, const std::string& origin, const std::string& dir) {
    if (s.calibration().empty())
      return frame_or(s.elbow_pose(), origin, "fes_arm.elbow_pose", dq::from_translation(Vector3d(0.5, 0.3, 1.0)));
    DUET_THROW_UNLESS(ConfigError, s.elbow_pose_size() == 0, origin, ": fes_arm: give elbow_pose or calibration, not both");
    const std::string path = cfg::path_in(dir, s.calibration());
    config::BallInHoopCalibrationFile cal;
    cfg::load_yaml_file(path, cal);
    return kin::frame_from_config(cal.x_elbow_t(), path, "x_elbow_T");
  }
};

}  // namespace

std::unique_ptr<HumanDriver> make_human_driver(const config::HumanComponentConfig& c, const std::string& origin,
                                               const std::string& dir) {
  const std::string d = c.driver().empty() ? "sim" : c.driver();
  if (d == "sim") return std::make_unique<SimHuman>(c.sim(), origin);
  if (d == "replay") return std::make_unique<ReplayHuman>(c.replay(), origin, dir);
  if (d == "fes_arm") return std::make_unique<FesArm>(c.fes_arm(), origin, dir);
  if (d == "natnet") return make_natnet_driver(c.natnet(), origin, c.rate_hz());
  throw ConfigError(origin + ": driver: unknown driver '" + d + "' (known: sim, replay, fes_arm, natnet)");
}

}  // namespace duet::components
