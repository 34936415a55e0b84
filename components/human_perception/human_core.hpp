// SPDX-License-Identifier: Apache-2.0
#pragma once
// The human-perception core: the tracker or model driver → HumanState, and the FES command path with its single
// owner (issue #11, class 4: the writer of the first accepted FesCommand owns the stream until it has been silent
// for 1 s). No transport, no clock: the process and duet sim drive it.
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/mw/messages.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/driver_status.hpp"
#include "human_driver.hpp"

namespace duet::components {

/// Loads and validates a human_perception component file. Throws ConfigError naming the file and field.
config::HumanComponentConfig load_human_config(const std::string& path);

class HumanCore {
 public:
  HumanCore(const config::HumanComponentConfig& c, const std::string& origin, const std::string& dir);
  /// Starts the driver (and the time line of the configured tracker dropouts) at `now`.
  void activate(rt::MonoTime now);
  /// A received FES command at `received`; returns a line worth logging when it was rejected ("" otherwise).
  std::string offer_fes(const mw::FesCommand& c, rt::WallTime received, std::uint64_t writer);
  /// A received joint-rate command θ̇_H (the person as a subsystem of the planner, (5.5)): judged by the same gate as
  /// an arm's (one owner, validity, size, limits, order). A tracked-only person has no joint: every one is refused.
  void offer_rates(const mw::JointVelocityCommand& c, rt::WallTime received, std::uint64_t writer);
  /// The planner whose TaskStatus a person who reacts watches (`sim.react.planner`; "" for none), and one status of
  /// it received at `now`.
  const std::string& watched_planner() const { return watched_; }
  void offer_status(const mw::TaskStatus& s, rt::MonoTime now) { driver_->observe(now, s); }
  /// The hand as a subsystem, x_H and J_H (8 × 0 for a tracked-only person, 8 × 1 for fes_arm), on its own topic;
  /// valid after a step that returned true.
  const mw::KinematicState& hand_state() const { return hand_; }
  /// One cycle at `now` (the driver's clock), stamped `stamp`: true when a state was produced (a replayed log
  /// publishes only at its own times).
  bool step(rt::MonoTime now, rt::WallTime stamp);
  const mw::HumanState& state() const { return state_; }
  const config::HumanComponentConfig& config() const { return cfg_; }
  std::uint64_t accepted() const { return accepted_ + gate_->accepted(); }
  std::uint64_t rejected() const { return rejected_ + gate_->rejected(); }
  const std::string& last_error() const { return last_error_; }
  /// The hand as the last valid FesCommand left it (the planner's hand-open action), and whether the last offer
  /// changed it.
  bool hand_open() const { return hand_open_; }
  bool hand_changed() const { return hand_changed_; }
  /// The tracker's health across cycles, and whether the last step changed its level.
  const rt::DriverHealth& driver_health() const { return health_; }
  bool health_changed() const { return health_changed_; }
  std::uint64_t device_rejected() const { return driver_->device_rejected(); }

 private:
  config::HumanComponentConfig cfg_;
  std::unique_ptr<HumanDriver> driver_;
  std::string watched_;
  mw::HumanState state_;
  mw::KinematicState hand_;
  std::unique_ptr<rt::CommandGate> gate_;
  rt::MonoTime activated_at_;
  double last_t_{-1};
  mw::FesCommand cmd_;
  std::uint64_t owner_{0};
  bool owned_{false};
  std::int64_t owner_last_{0}, cmd_until_{0};
  std::uint64_t accepted_{0}, rejected_{0};
  std::string last_error_;
  rt::DriverHealth health_;
  bool health_changed_{false};
  bool activation_changed_{false};  // activate() found a transition the next step() reports
  bool in_dropout_{false};
  bool hand_open_{false}, hand_changed_{false};
  bool in_m_{false};                      // the driver's poses are in the tracker's frame M
  dq::DualQuaternion m_to_robot_;         // (x_T^M)*
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace duet::components
