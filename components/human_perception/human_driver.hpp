// SPDX-License-Identifier: Apache-2.0
#pragma once
// Drivers of the human_perception component: a tracker (or a model) that yields the human's hand, wrist and
// elbow poses; a driver that models an actuated arm (fes_arm) also takes joint rates and FesCommands and reports its
// joint state and 8×n Jacobian so the planner can control it like any other subsystem. The lifecycle is every Duet
// driver's (rt/driver.hpp: configured by its constructor, activate → read/write → deactivate on rt::MonoTime).
#include <memory>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/dq/types.hpp"
#include "duet/mw/messages.hpp"
#include "duet/rt/driver.hpp"

namespace duet::components {

class HumanDriver : public rt::Driver {
 public:
  /// Fills hand/wrist/elbow (and arm_q/arm_jacobian when modelled) at `now`; `fresh` false when there is nothing to
  /// publish at this cycle (a replayed log between its samples, a tracker with no new frame). The status is the
  /// tracker's (rt::DriverStatus: a silent tracker is a fault, an occluded hand degraded); simulated and replayed
  /// people are always ok.
  virtual rt::DriverStatus read(rt::MonoTime now, mw::HumanState& out, bool& fresh) noexcept = 0;
  /// Joint rates θ̇_H from the planner (fes_arm: one, the elbow), integrated into the stimulation's set-point;
  /// replaces the FesCommand's angle while in force. Called every cycle a rate command is in force.
  virtual rt::DriverStatus write(rt::MonoTime /*now*/, const VectorXq& /*qdot*/) noexcept { return rt::DriverStatus::ok(); }
  /// FES stimulation target (fes_arm only); `valid` false = stimulation off.
  virtual void stimulate(rt::MonoTime /*now*/, const mw::FesCommand& /*c*/, bool /*valid*/) noexcept {}
  /// What a modelled person sees of the robot's progress (the watched planner's TaskStatus; `sim.react`).
  virtual void observe(rt::MonoTime /*now*/, const mw::TaskStatus& /*s*/) noexcept {}
  /// Joints the driver models (0: a tracked-only person) and their limits (rad, rad/s), for the hand's
  /// KinematicState and the rate commands' gate.
  virtual int dof() const noexcept { return 0; }
  virtual void limits(VectorXq& /*lower*/, VectorXq& /*upper*/, VectorXq& /*velocity*/) const noexcept {}
};

/// Builds the configured driver. Throws ConfigError naming `origin` and the field.
std::unique_ptr<HumanDriver> make_human_driver(const config::HumanComponentConfig& c, const std::string& origin,
                                               const std::string& dir);

}  // namespace duet::components
