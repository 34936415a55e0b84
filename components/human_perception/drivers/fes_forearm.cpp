// SPDX-License-Identifier: Apache-2.0
#include "fes_forearm.hpp"

#include <algorithm>
#include <cmath>

namespace duet::components {

FesForearm::FesForearm(const FesForearmParams& p, double theta0)
    : p_(p), theta_(std::clamp(theta0, p.min_angle, p.max_angle)), gain_(p.flexion_gain), rng_(p.seed) {}

double FesForearm::activation_of(double u) const {
  const double s = std::clamp(u, 0.0, p_.max_stimulation);
  return s <= p_.recruitment_threshold ? 0.0 : (s - p_.recruitment_threshold) / (1.0 - p_.recruitment_threshold);
}

// The activation of dead_time_s ago (the latest one at least that old).
double FesForearm::delayed(double t, double a) noexcept {
  if (p_.dead_time_s <= 0) return a;
  if (size_ == fifo_.size()) head_ = (head_ + 1) % fifo_.size(), --size_;
  fifo_[(head_ + size_) % fifo_.size()] = {t, a};
  ++size_;
  while (size_ > 0 && fifo_[head_].first <= t - p_.dead_time_s) {
    delayed_ = fifo_[head_].second;
    head_ = (head_ + 1) % fifo_.size(), --size_;
  }
  return delayed_;
}

void FesForearm::step(double t, double u) noexcept {
  const double dt = last_t_ < 0 ? 0.0 : t - last_t_;
  last_t_ = t;
  applied_ = delayed(t, activation_of(u));
  if (applied_ > 0) gain_ *= std::max(0.0, 1.0 - p_.fatigue_per_s * dt);
  const double involuntary = p_.involuntary_std > 0 ? p_.involuntary_std * noise_(rng_) : 0.0;
  const double drive = gain_ * applied_ - p_.relaxation_rate * (theta_ - p_.min_angle) + involuntary;
  const double rate = std::abs(drive) <= p_.extension_friction ? 0.0 : drive - std::copysign(p_.extension_friction, drive);
  theta_ = std::clamp(theta_ + dt * rate, p_.min_angle, p_.max_angle);
  if (p_.out_of_plane_std > 0 && dt > 0)
    tilt_ = std::clamp(tilt_ - p_.out_of_plane_return * tilt_ * dt + p_.out_of_plane_std * std::sqrt(dt) * noise_(rng_), -0.5, 0.5);
}

double FesForearm::return_limit() const {
  if (p_.relaxation_rate <= 0) return p_.max_angle;  // nothing extends it: wherever it is, it stays
  return std::min(p_.max_angle, p_.min_angle + p_.extension_friction / p_.relaxation_rate);
}

double FesForearm::reach_limit() const {
  const double drive = gain_ * activation_of(p_.max_stimulation) - p_.extension_friction;
  if (drive <= 0) return p_.min_angle;
  if (p_.relaxation_rate <= 0) return p_.max_angle;
  return std::min(p_.max_angle, p_.min_angle + drive / p_.relaxation_rate);
}

}  // namespace duet::components
