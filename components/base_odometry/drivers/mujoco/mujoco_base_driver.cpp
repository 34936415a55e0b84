// SPDX-License-Identifier: Apache-2.0
#include "mujoco_base_driver.hpp"

#include <cmath>


namespace duet::components {

MujocoBaseDriver::MujocoBaseDriver(const config::MujocoDriverSettings& s, const std::string& instance, int domain, double rate_hz,
                                   const kin::DifferentialDriveBase* diff)
    : link_(!s.bus().empty() ? s.bus() : physics::bus_name(domain, s.world().empty() ? "world" : s.world()), instance,
            physics::SlotKind::kPlanarBase, 3,
            physics::link_timeout_ns(s.timeout_s(), rate_hz)),
      diff_(diff) {}

rt::DriverStatus MujocoBaseDriver::activate(rt::MonoTime now) noexcept { return link_.connect(now.ns); }

rt::DriverStatus MujocoBaseDriver::read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept {
  const rt::DriverStatus s = link_.read(now.ns, state_);
  if (s.is_fault()) return s;
  pose = Vector3d(state_.q[0], state_.q[1], state_.q[2]);
  phi_ = state_.q[2];
  if (!diff_) {
    for (int i = 0; i < 3 && i < inputs.size(); ++i) inputs[i] = state_.qdot[i];
  } else if (inputs.size() >= 2) {
    // Forward speed along the heading and the turn rate → wheel rates (inverse of (4.12)).
    const double v = std::cos(phi_) * state_.qdot[0] + std::sin(phi_) * state_.qdot[1], w = state_.qdot[2];
    const double r = diff_->wheel_radius(), b = diff_->half_track();
    inputs[0] = (v + b * w) / r;
    inputs[1] = (v - b * w) / r;
  }
  return s;
}

rt::DriverStatus MujocoBaseDriver::write(rt::MonoTime now, const VectorXq& inputs) noexcept {
  double rate[3] = {0, 0, 0};
  if (!diff_) {
    for (int i = 0; i < 3 && i < inputs.size(); ++i) rate[i] = inputs[i];
  } else if (inputs.size() >= 2) {
    const double r = diff_->wheel_radius(), b = diff_->half_track();
    const double v = 0.5 * r * (inputs[0] + inputs[1]), w = 0.5 * r * (inputs[0] - inputs[1]) / b;
    rate[0] = v * std::cos(phi_), rate[1] = v * std::sin(phi_), rate[2] = w;
  }
  link_.write(now.ns, rate, 3);
  return rt::DriverStatus::ok();
}

void MujocoBaseDriver::deactivate(rt::MonoTime /*now*/) noexcept { link_.hold(); }

}  // namespace duet::components
