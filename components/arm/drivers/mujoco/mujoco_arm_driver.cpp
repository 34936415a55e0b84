// SPDX-License-Identifier: Apache-2.0
#include "mujoco_arm_driver.hpp"

#include "duet/error.hpp"

namespace duet::components {

MujocoArmDriver::MujocoArmDriver(const config::MujocoDriverSettings& s, const std::string& instance, int domain, double rate_hz)
    : bus_(!s.bus().empty() ? s.bus() : physics::bus_name(domain, s.world().empty() ? "world" : s.world())), instance_(instance),
      timeout_ns_(physics::link_timeout_ns(s.timeout_s(), rate_hz)) {}

void MujocoArmDriver::configure(const kin::SerialChain& chain, const VectorXq& /*q0: the world's, from the same file*/) {
  DUET_THROW_UNLESS(ConfigError, chain.dof() <= physics::kBusMaxJoints, "driver mujoco: ", chain.dof(), " joints, at most ",
                    physics::kBusMaxJoints);
  link_ = std::make_unique<physics::WorldLink>(bus_, instance_, physics::SlotKind::kSerial, chain.dof(), timeout_ns_);
}

rt::DriverStatus MujocoArmDriver::activate(rt::MonoTime now) noexcept { return link_->connect(now.ns); }

rt::DriverStatus MujocoArmDriver::read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept {
  const rt::DriverStatus s = link_->read(now.ns, state_);
  if (s.is_fault()) return s;
  for (Eigen::Index i = 0; i < q.size() && i < state_.dof; ++i) q[i] = state_.q[i], qdot[i] = state_.qdot[i];
  return s;
}

rt::DriverStatus MujocoArmDriver::write(rt::MonoTime now, const VectorXq& qdot) noexcept {
  link_->write(now.ns, qdot.data(), static_cast<int>(qdot.size()));
  return rt::DriverStatus::ok();
}

void MujocoArmDriver::deactivate(rt::MonoTime) noexcept {
  if (link_) link_->hold();
}

}  // namespace duet::components
