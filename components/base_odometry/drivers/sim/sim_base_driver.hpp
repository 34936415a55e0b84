// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <random>

#include "../../base_core.hpp"
#include "duet/rt/sim_fault.hpp"

namespace duet::components {

/// Integrates [ẋ ẏ φ̇] (holonomic) or N(φ)[ω_r ω_l] (differential, (4.12): no sideways motion) with input
/// limits, latency (one pending command), noise and dropped commands.
class SimBaseDriver final : public BaseDriver {
 public:
  SimBaseDriver(const config::SimBaseSettings& s, const Vector3d& pose0, const kin::DifferentialDriveBase* diff,
                VectorXq limits);
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& inputs) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;

 private:
  void integrate_to(std::int64_t now) noexcept;
  config::SimBaseSettings s_;
  rt::SimFault fault_;
  Vector3d pose_;
  const kin::DifferentialDriveBase* diff_;  // null: holonomic
  VectorXq limits_, u_, pending_;
  std::int64_t t_{0}, pending_at_{-1};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace duet::components
