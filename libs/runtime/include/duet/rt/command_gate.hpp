// SPDX-License-Identifier: Apache-2.0
#pragma once
// Safety at the edge (issue #4): a joint-velocity command is executed only if it is for this subsystem, has the
// right size, is finite, is within the velocity limits and its validity deadline has not passed. Anything else
// is rejected (counted, with the reason kept for the health topic) and the subsystem holds still; with no valid
// command for `timeout_ns`, the output is zero by itself.
#include <cstdint>
#include <string>

#include "duet/dq/types.hpp"
#include "duet/mw/messages.hpp"

namespace duet::rt {

enum class CommandVerdict { kAccepted, kWrongTarget, kWrongSize, kNotFinite, kBeyondLimits, kExpired };
const char* verdict_text(CommandVerdict v);

class CommandGate {
 public:
  CommandGate(std::string target, VectorXq velocity_limits, std::int64_t timeout_ns);

  /// Judges a received command at wall time `now_ns`; accepted ones become the active command.
  CommandVerdict offer(const mw::JointVelocityCommand& c, std::int64_t now_ns);
  /// The velocity to execute at `now_ns`: the active command until its validity deadline or the timeout after
  /// its arrival (whichever is first), zero otherwise. Allocation-free.
  const VectorXq& output(std::int64_t now_ns);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }

 private:
  std::string target_;
  VectorXq limits_;
  std::int64_t timeout_ns_;
  VectorXq active_, zero_;
  std::int64_t active_until_{0};
  std::uint64_t accepted_{0}, rejected_{0};
  std::string last_rejection_;
};

}  // namespace duet::rt
