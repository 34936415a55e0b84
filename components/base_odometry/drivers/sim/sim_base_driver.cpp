// SPDX-License-Identifier: Apache-2.0
#include "sim_base_driver.hpp"

#include <cmath>

#include "duet/error.hpp"

namespace duet::components {

SimBaseDriver::SimBaseDriver(const config::SimBaseSettings& s, const Vector3d& pose0, const kin::DifferentialDriveBase* diff,
                             VectorXq limits)
    : s_(s), fault_(s.fault_at_s(), s.fault_for_s()), pose_(pose0), diff_(diff), limits_(std::move(limits)), rng_(s.seed()) {
  DUET_THROW_UNLESS(ConfigError, s.latency_s() >= 0 && s.latency_s() <= 1.0, "sim.latency_s: ", s.latency_s(), ", expected 0..1 s");
  // Bounded: a huge noise (1e308) turns the pose into inf/NaN downstream.
  DUET_THROW_UNLESS(ConfigError, s.noise_std() >= 0 && s.noise_std() <= 0.1, "sim.noise_std: ", s.noise_std(),
                    ", expected 0..0.1 m");
  DUET_THROW_UNLESS(ConfigError, s.drop_probability() >= 0 && s.drop_probability() <= 1, "sim.drop_probability: ",
                    s.drop_probability(), ", expected 0..1");
  u_ = VectorXq::Zero(limits_.size());
  pending_ = u_;
}

void SimBaseDriver::integrate_to(std::int64_t now) noexcept {
  if (pending_at_ >= 0 && pending_at_ <= now) {
    if (t_ != 0 && pending_at_ > t_) {
      integrate_to(pending_at_ - 1);
    }
    u_ = pending_.cwiseMax(-limits_).cwiseMin(limits_);
    pending_at_ = -1;
  }
  if (t_ == 0) {
    t_ = now;
    return;
  }
  const double dt = static_cast<double>(now - t_) * 1e-9;
  t_ = now;
  if (dt <= 0) return;
  if (diff_ == nullptr) {
    pose_ += Vector3d(u_[0], u_[1], u_[2]) * dt;
  } else {
    // Exact integration of the unicycle over dt at constant wheel rates (arc of a circle).
    // Forward speed and turn rate of (4.12): v = r(ω_r + ω_l)/2, φ̇ = r(ω_r − ω_l)/(2b).
    const double r = diff_->wheel_radius(), b = diff_->half_track();
    const double v = 0.5 * r * (u_[0] + u_[1]);
    const double w = r * (u_[0] - u_[1]) / (2 * b);
    const double phi = pose_[2];
    if (std::abs(w) < 1e-9) {
      pose_[0] += v * dt * std::cos(phi);
      pose_[1] += v * dt * std::sin(phi);
    } else {
      pose_[0] += v / w * (std::sin(phi + w * dt) - std::sin(phi));
      pose_[1] += -v / w * (std::cos(phi + w * dt) - std::cos(phi));
    }
    pose_[2] += w * dt;
  }
}

rt::DriverStatus SimBaseDriver::activate(rt::MonoTime now) noexcept {
  fault_.activated(now);
  if (fault_.active(now))
    return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s, for %g s): activation refused", fault_.at_s(), fault_.for_s());
  deactivate(now);  // from the measured pose, at rest
  return rt::DriverStatus::ok();
}

void SimBaseDriver::deactivate(rt::MonoTime now) noexcept {
  integrate_to(now.ns);
  u_.setZero();
  pending_at_ = -1;
}

rt::DriverStatus SimBaseDriver::write(rt::MonoTime now, const VectorXq& inputs) noexcept {
  integrate_to(now.ns);
  if (fault_.active(now)) return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s)", fault_.at_s());
  if (s_.drop_probability() > 0 && uniform_(rng_) < s_.drop_probability()) return rt::DriverStatus::ok();
  pending_ = inputs;
  pending_at_ = now.ns + static_cast<std::int64_t>(s_.latency_s() * 1e9);
  integrate_to(now.ns);
  return rt::DriverStatus::ok();
}

rt::DriverStatus SimBaseDriver::read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept {
  integrate_to(now.ns);
  pose = pose_;
  if (s_.noise_std() > 0)
    for (int i = 0; i < 3; ++i) pose[i] += s_.noise_std() * noise_(rng_);
  inputs = u_;
  if (fault_.active(now)) return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s)", fault_.at_s());
  return rt::DriverStatus::ok();
}

}  // namespace duet::components
