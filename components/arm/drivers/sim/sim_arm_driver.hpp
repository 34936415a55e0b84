// SPDX-License-Identifier: Apache-2.0
#pragma once
// `sim` driver: integrates commanded rates with position and velocity limits, with knobs for command latency,
// measurement noise and dropped commands (ros2_control's lesson: mock drivers are first-class and tested).
#include <array>
#include <random>

#include "../arm_driver.hpp"
#include "duet/rt/sim_fault.hpp"

namespace duet::components {

class SimArmDriver final : public ArmDriver {
 public:
  explicit SimArmDriver(const config::SimArmSettings& s);
  void configure(const kin::SerialChain& chain, const VectorXq& q0) override;
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& qdot) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;

 private:
  void integrate_to(rt::MonoTime now) noexcept;
  config::SimArmSettings s_;
  rt::SimFault fault_;
  VectorXq q_, qdot_, lower_, upper_, vmax_;
  std::int64_t t_{0};
  // Commands in flight (latency knob): a fixed ring, no allocation.
  static constexpr std::size_t kQueue = 1024;
  struct Pending {
    std::int64_t apply_at;
    VectorXq qdot;
  };
  std::array<Pending, kQueue> queue_{};
  std::size_t head_{0}, tail_{0};
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace duet::components
