// SPDX-License-Identifier: Apache-2.0
#pragma once
// The scripted hand of the chapter-5 people (`sim.hand_spots`): poses visited in order at a hand speed, each held —
// for its hold_s (the timed script), or, for a person who reacts (`sim.react`), until the robot has met it as the
// planner's TaskStatus shows (every primitive's error below a bound for a while, or the task done) or a timeout
// passes. A state machine on the driver's time line (s since activation); read times never go back.
#include <string>
#include <vector>

#include "duet/config/components.pb.h"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/mw/messages.hpp"

namespace duet::components {

class HandScript {
 public:
  /// Throws ConfigError naming `origin` and the field for a bad spot or reaction.
  HandScript(const config::SimHumanSettings& s, const std::string& origin);
  bool empty() const { return spots_.empty(); }
  bool reacts() const { return reacts_; }
  /// The hand at `t` (translation linear between spots, rotation along the shortest arc, in the same time).
  dq::DualQuaternion pose(double t) noexcept;
  /// What the person sees of the robot at `t`: the watched planner's status.
  void observe(double t, const mw::TaskStatus& s) noexcept;
  /// The spot she is at or moving to, and how many she left without the robot having met them.
  std::size_t spot() const { return k_; }
  std::size_t timeouts() const { return timeouts_; }

 private:
  struct Spot {
    dq::DualQuaternion pose;
    double hold_s{0}, travel_s{0};  // travel_s: from the previous spot at hand_speed
  };
  double arrival() const { return leg_start_ + spots_[k_].travel_s; }
  bool leave_due(double t, double& at) noexcept;
  std::vector<Spot> spots_;
  bool reacts_{false};
  double below_{0}, for_s_{0}, timeout_s_{30};
  std::size_t k_{0};
  double leg_start_{0};         // when she left spot k−1 (0 for the first)
  double below_since_{-1};      // the robot's error continuously below the bound since (−1: not now)
  double met_at_{-1};           // the robot met spot k at (−1: not yet)
  std::size_t timeouts_{0};
};

}  // namespace duet::components
