// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drivers of the human_perception component: a tracker (or a model) that yields the human's hand, wrist and
// elbow poses; a driver that models an actuated arm (fes_arm) also takes FesCommands and reports its joint
// state and 8×n Jacobian so the planner can control it like any other subsystem.
#include <memory>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/dq/types.hpp"
#include "duet/mw/messages.hpp"
#include "duet/rt/driver_status.hpp"

namespace duet::components {

class HumanDriver {
 public:
  virtual ~HumanDriver() = default;
  /// Fills hand/wrist/elbow (and arm_q/arm_jacobian when modelled) at time t (s since activation). Returns
  /// false when there is nothing to publish at this cycle (a replayed log between its samples).
  virtual bool read(double t, mw::HumanState& out) noexcept = 0;
  /// FES stimulation target (fes_arm only); `valid` false = stimulation off.
  virtual void command(double /*t*/, const mw::FesCommand& /*c*/, bool /*valid*/) noexcept {}
  /// Joint rates θ̇_H from the planner (fes_arm: one, the elbow), integrated into the stimulation's set-point;
  /// replaces the FesCommand's angle while in force. Called every cycle a rate command is in force.
  virtual void command_rates(double /*t*/, const VectorXq& /*qdot*/) noexcept {}
  /// Joints the driver models (0: a tracked-only person) and their limits (rad, rad/s), for the hand's
  /// KinematicState and the rate commands' gate.
  virtual int dof() const noexcept { return 0; }
  virtual void limits(VectorXq& /*lower*/, VectorXq& /*upper*/, VectorXq& /*velocity*/) const noexcept {}
  /// The tracker's state after the last read (the contract of rt::DriverStatus: a silent tracker is a fault, an
  /// occluded hand degraded). Simulated and replayed people are always ok.
  virtual rt::DriverStatus status() const noexcept { return rt::DriverStatus::ok(); }
  /// Datagrams refused from the tracker so far.
  virtual std::uint64_t device_rejected() const noexcept { return 0; }
};

/// Builds the configured driver. Throws ConfigError naming `origin` and the field.
std::unique_ptr<HumanDriver> make_human_driver(const config::HumanComponentConfig& c, const std::string& origin,
                                               const std::string& dir);

}  // namespace duet::components
