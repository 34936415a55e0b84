// SPDX-License-Identifier: Apache-2.0
#pragma once
// Safety at the edge (issue #4): a joint-velocity command is executed only if it is for this subsystem, has the
// right size, is finite, is within the velocity limits and its validity deadline has not passed. Anything else
// is rejected (counted, with the reason kept for the health topic) and the subsystem holds still; with no valid
// command for `timeout_ns`, the output is zero by itself.
// One commander at a time (issue #11, class 4): the writer of the first accepted command owns the stream; commands
// of any other writer are rejected while the owner keeps commanding. The owner is released after kOwnerReleaseNs
// without a command from it (a planner that died or stopped), so a restarted planner can take over.
// Coherent execution (issue #24): a command may carry an application time (apply_at_ns, wall clock). It is held
// until the subsystem's first cycle at or after that time, so that the commands one planner cycle computed for
// coupled subsystems take effect in the same tick of every subsystem on the host (their loops are aligned to
// CLOCK_MONOTONIC; see PeriodicLoop::align_to_clock). One that arrives after its time takes effect at once and
// is counted as late. The cycle of the command in force is reported back (KinematicState::applied_cycle): the
// planner computes only from states in which every coupled subsystem reports the same cycle.
#include <cstdint>
#include <string>

#include "duet/dq/types.hpp"
#include "duet/mw/messages.hpp"

namespace duet::rt {

enum class CommandVerdict { kAccepted, kWrongTarget, kWrongSize, kNotFinite, kBeyondLimits, kExpired, kSecondCommander, kOutOfOrder,
                            kBadApplyTime };
const char* verdict_text(CommandVerdict v);

class CommandGate {
 public:
  static constexpr std::int64_t kOwnerReleaseNs = 1000000000;
  /// A command held for later may be at most this far ahead (a forged far-future time must not pin a command).
  static constexpr std::int64_t kMaxLeadNs = 1000000000;
  /// Commands held for their application time at once (a planner has one cycle in flight; the rest is slack).
  static constexpr std::size_t kPending = 4;
  CommandGate(std::string target, VectorXq velocity_limits, std::int64_t timeout_ns);

  /// Judges a received command at wall time `now_ns` from writer `writer_id` (mw::SampleInfo::writer_id; 0 = one
  /// anonymous writer); accepted ones become the active command at once, or at their apply_at_ns when it is later
  /// than `tick_ns` — this cycle's instant on the host's common tick grid (0: now_ns). Expiry is judged at now_ns.
  CommandVerdict offer(const mw::JointVelocityCommand& c, std::int64_t now_ns, std::uint64_t writer_id = 0,
                       std::int64_t tick_ns = 0);
  /// The writer that owns the command stream now (0 = none yet).
  std::uint64_t owner() const { return owner_; }
  /// The velocity to execute at `now_ns`: held commands whose application time has come become active first; the
  /// active command until its validity deadline or the timeout after its arrival or application (whichever is
  /// first), zero otherwise. Allocation-free.
  /// `tick_ns` (0: now_ns) decides which held commands are due, `now_ns` whether the active one is still valid: a
  /// process that woke late applies what its tick was due for, but never a command past its deadline.
  const VectorXq& output(std::int64_t now_ns, std::int64_t tick_ns = 0);
  /// Whether an accepted command is in force at `now_ns` (output() is that command, possibly zero), or not (output()
  /// is zero because nothing valid arrived): for a driver that must switch its actuation off then.
  bool in_force(std::int64_t now_ns) const { return now_ns <= active_until_; }
  /// Drops the active command (a driver fault: nothing from before it is executed after it). The owner stays.
  void reset();
  /// The planner cycle of the command applied last (JointVelocityCommand::cycle; 0 = none yet). Stays after the
  /// command expired: coupled subsystems then rest together, on the same cycle.
  std::uint64_t applied_cycle() const { return applied_cycle_; }
  /// Commands that arrived after their application time (applied at once), and the worst such lateness.
  std::uint64_t late() const { return late_; }
  std::int64_t worst_lateness_ns() const { return worst_late_ns_; }

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }
  CommandVerdict last_verdict() const { return last_verdict_; }  ///< of the last rejected command
  /// Logs new rejections as `me`, at most once a second (a second commander sends at its full rate).
  void log_rejections(const std::string& me, std::int64_t now_mono_ns);

 private:
  std::string target_;
  VectorXq limits_;
  std::int64_t timeout_ns_;
  VectorXq active_, zero_;
  std::int64_t active_until_{0};
  std::uint64_t applied_cycle_{0};
  struct Pending {
    VectorXq qdot;
    std::int64_t apply_at{0}, until{0};
    std::uint64_t cycle{0};
  };
  Pending pending_[kPending];
  std::size_t pending_head_{0}, pending_count_{0};
  std::uint64_t late_{0};
  std::int64_t worst_late_ns_{0};
  std::uint64_t owner_{0};
  bool has_owner_{false};
  std::int64_t owner_last_ns_{0};
  std::uint64_t owner_seq_{0};  ///< header.seq of the owner's last accepted command
  std::uint64_t accepted_{0}, rejected_{0};
  std::string last_rejection_;
  CommandVerdict last_verdict_{CommandVerdict::kAccepted};
  std::uint64_t logged_rejections_{0};
  std::int64_t last_log_ns_{0};
};

}  // namespace duet::rt
