// SPDX-License-Identifier: Apache-2.0
#include "sim_arm_driver.hpp"

#include <algorithm>
#include <cmath>

#include "duet/error.hpp"

namespace duet::components {

SimArmDriver::SimArmDriver(const config::SimArmSettings& s) : s_(s), fault_(s.fault_at_s(), s.fault_for_s()), rng_(s.seed()) {
  DUET_THROW_UNLESS(ConfigError, s.latency_s() >= 0 && s.latency_s() <= 1.0, "sim.latency_s: ", s.latency_s(),
                    ", expected 0..1 s");
  // Bounded: a huge noise (1e308) turns joint angles into inf/NaN downstream.
  DUET_THROW_UNLESS(ConfigError, s.noise_std() >= 0 && s.noise_std() <= 0.1, "sim.noise_std: ", s.noise_std(),
                    ", expected 0..0.1 rad");
  DUET_THROW_UNLESS(ConfigError, s.drop_probability() >= 0 && s.drop_probability() <= 1, "sim.drop_probability: ",
                    s.drop_probability(), ", expected 0..1");
}

rt::DriverStatus SimArmDriver::activate(rt::MonoTime now) noexcept {
  fault_.activated(now);
  if (fault_.active(now)) return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s, for %g s): activation refused",
                                                   s_.fault_at_s(), s_.fault_for_s());
  integrate_to(now);
  qdot_.setZero();  // from the measured position, at rest
  head_ = tail_;
  return rt::DriverStatus::ok();
}

void SimArmDriver::configure(const kin::SerialChain& chain, const VectorXq& q0) {
  q_ = q0;
  qdot_ = VectorXq::Zero(chain.dof());
  lower_ = chain.lower_limits();
  upper_ = chain.upper_limits();
  vmax_ = chain.velocity_limits();
  for (Pending& p : queue_) p.qdot = VectorXq::Zero(chain.dof());  // preallocate the ring (capacity is fixed anyway)
}

void SimArmDriver::integrate_to(rt::MonoTime now) noexcept {
  // Apply commands whose latency has elapsed, integrating piecewise.
  while (head_ != tail_ && queue_[head_].apply_at <= now.ns) {
    const std::int64_t at = std::max(queue_[head_].apply_at, t_);
    if (t_ != 0) {
      q_ += qdot_ * (static_cast<double>(at - t_) * 1e-9);
      t_ = at;
    }
    qdot_ = queue_[head_].qdot.cwiseMax(-vmax_).cwiseMin(vmax_);
    head_ = (head_ + 1) % kQueue;
  }
  if (t_ != 0) q_ += qdot_ * (static_cast<double>(now.ns - t_) * 1e-9);
  t_ = now.ns;
  // Position limits: stop at the limit.
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    if (q_[i] > upper_[i]) q_[i] = upper_[i], qdot_[i] = std::min(qdot_[i], 0.0);
    if (q_[i] < lower_[i]) q_[i] = lower_[i], qdot_[i] = std::max(qdot_[i], 0.0);
  }
}

rt::DriverStatus SimArmDriver::write(rt::MonoTime now, const VectorXq& qdot) noexcept {
  integrate_to(now);
  if (fault_.active(now)) return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s)", s_.fault_at_s());
  if (s_.drop_probability() > 0 && uniform_(rng_) < s_.drop_probability()) return rt::DriverStatus::ok();  // lost on the way
  const std::size_t next = (tail_ + 1) % kQueue;
  if (next == head_) head_ = (head_ + 1) % kQueue;  // full: drop the oldest
  queue_[tail_].apply_at = now.ns + static_cast<std::int64_t>(s_.latency_s() * 1e9);
  queue_[tail_].qdot = qdot;
  tail_ = next;
  integrate_to(now);
  return rt::DriverStatus::ok();
}

rt::DriverStatus SimArmDriver::read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept {
  integrate_to(now);
  q = q_;
  if (s_.noise_std() > 0)
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] += s_.noise_std() * noise_(rng_);
  qdot = qdot_;
  if (fault_.active(now)) return rt::DriverStatus::fault("simulated fault (sim.fault_at_s %g s)", s_.fault_at_s());
  return rt::DriverStatus::ok();
}

void SimArmDriver::deactivate(rt::MonoTime) noexcept {
  qdot_.setZero();
  head_ = tail_;
}

}  // namespace duet::components
