// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "duet/rt/log.hpp"

namespace duet::rt {

const char* verdict_text(CommandVerdict v) {
  switch (v) {
    case CommandVerdict::kAccepted: return "accepted";
    case CommandVerdict::kWrongTarget: return "for another subsystem";
    case CommandVerdict::kWrongSize: return "wrong size";
    case CommandVerdict::kNotFinite: return "not finite";
    case CommandVerdict::kBeyondLimits: return "beyond velocity limits";
    case CommandVerdict::kExpired: return "past its validity deadline";
    case CommandVerdict::kSecondCommander: return "from a second commander";
    case CommandVerdict::kOutOfOrder: return "not newer than the last accepted one (reordered or duplicated on the way)";
    case CommandVerdict::kBadApplyTime: return "application time after its validity deadline or more than 1 s ahead";
  }
  return "?";
}

CommandGate::CommandGate(std::string target, VectorXq velocity_limits, std::int64_t timeout_ns)
    : target_(std::move(target)), limits_(std::move(velocity_limits)), timeout_ns_(timeout_ns) {
  active_ = VectorXq::Zero(limits_.size());
  zero_ = VectorXq::Zero(limits_.size());
  for (Pending& p : pending_) p.qdot = VectorXq::Zero(limits_.size());
  last_rejection_.reserve(256);
}

CommandVerdict CommandGate::offer(const mw::JointVelocityCommand& c, std::int64_t now, std::uint64_t writer_id, std::int64_t tick) {
  if (tick == 0) tick = now;
  CommandVerdict v = CommandVerdict::kAccepted;
  std::size_t bad = 0;
  if (has_owner_ && writer_id != owner_ && now - owner_last_ns_ > kOwnerReleaseNs) has_owner_ = false;  // owner gone
  if (has_owner_ && writer_id != owner_) {
    v = CommandVerdict::kSecondCommander;
  } else if (has_owner_ && c.header.seq != 0 && c.header.seq <= owner_seq_) {  // seq 0: a commander that numbers nothing
    // Found by the fault suite: with packets reordered (jitter), an older command arriving after a newer one — a
    // moving command after a stop — was applied again until its deadline.
    v = CommandVerdict::kOutOfOrder;
  } else if (c.target != target_) {
    v = CommandVerdict::kWrongTarget;
  } else if (static_cast<Eigen::Index>(c.qdot.size()) != limits_.size()) {
    v = CommandVerdict::kWrongSize;
  } else if (c.valid_until_ns < now) {
    v = CommandVerdict::kExpired;
  } else if (c.apply_at_ns > c.valid_until_ns || c.apply_at_ns - now > kMaxLeadNs) {
    v = CommandVerdict::kBadApplyTime;
  } else {
    for (std::size_t i = 0; i < c.qdot.size() && v == CommandVerdict::kAccepted; ++i) {
      if (!std::isfinite(c.qdot[i])) v = CommandVerdict::kNotFinite, bad = i;
      else if (std::abs(c.qdot[i]) > limits_[static_cast<Eigen::Index>(i)] * (1 + 1e-9)) v = CommandVerdict::kBeyondLimits, bad = i;
    }
  }
  if (v != CommandVerdict::kAccepted) {
    ++rejected_;
    last_verdict_ = v;
    // Rejections are rare: building the message may allocate, acceptance never does.
    last_rejection_ = std::string("command ") + std::to_string(c.header.seq) + " rejected: " + verdict_text(v);
    if (v == CommandVerdict::kWrongSize)
      last_rejection_ += " (qdot has " + std::to_string(c.qdot.size()) + " entries, expected " + std::to_string(limits_.size()) + ")";
    if (v == CommandVerdict::kNotFinite || v == CommandVerdict::kBeyondLimits)
      last_rejection_ += " (qdot[" + std::to_string(bad) + "] = " + std::to_string(c.qdot[bad]) + ")";
    if (v == CommandVerdict::kWrongTarget) last_rejection_ += " ('" + c.target + "', this is '" + target_ + "')";
    if (v == CommandVerdict::kOutOfOrder) {
      last_rejection_ += " (seq " + std::to_string(owner_seq_) + " is in force)";
      return v;  // the newer command stays in force
    }
    if (v == CommandVerdict::kSecondCommander) {
      // The owner's command stays active: a second commander must not stop (or move) the subsystem.
      char ids[96];
      std::snprintf(ids, sizeof ids, " (writer %016llx; writer %016llx owns this subsystem)",
                    static_cast<unsigned long long>(writer_id), static_cast<unsigned long long>(owner_));
      last_rejection_ += ids;
      return v;
    }
    active_until_ = 0;  // hold still
    pending_count_ = 0;
    return v;
  }
  ++accepted_;
  has_owner_ = true;
  owner_ = writer_id;
  owner_last_ns_ = now;
  owner_seq_ = c.header.seq;
  if (c.apply_at_ns > tick) {  // held for its time; a full queue drops its oldest (superseded anyway)
    if (pending_count_ == kPending) pending_head_ = (pending_head_ + 1) % kPending, --pending_count_;
    Pending& p = pending_[(pending_head_ + pending_count_++) % kPending];
    for (std::size_t i = 0; i < c.qdot.size(); ++i) p.qdot[static_cast<Eigen::Index>(i)] = c.qdot[i];
    p.apply_at = c.apply_at_ns;
    p.until = std::min(c.valid_until_ns, c.apply_at_ns + timeout_ns_);
    p.cycle = c.cycle;
    return v;
  }
  if (c.apply_at_ns != 0 && c.apply_at_ns < tick) {  // it came after its time: the coupled subsystems may already run it
    ++late_;
    worst_late_ns_ = std::max(worst_late_ns_, tick - c.apply_at_ns);
  }
  pending_count_ = 0;  // a command in force now supersedes any held earlier one
  for (std::size_t i = 0; i < c.qdot.size(); ++i) active_[static_cast<Eigen::Index>(i)] = c.qdot[i];
  active_until_ = std::min(c.valid_until_ns, now + timeout_ns_);
  applied_cycle_ = c.cycle;
  return v;
}

void CommandGate::reset() {
  active_until_ = 0;
  pending_count_ = 0;
}

void CommandGate::log_rejections(const std::string& me, std::int64_t now) {
  if (rejected_ == logged_rejections_ || (last_log_ns_ != 0 && now - last_log_ns_ < 1000000000)) return;
  log_warn(me, last_rejection_ +
                   (last_verdict_ == CommandVerdict::kSecondCommander ? " — the owner's command goes on" : " — holding still") +
                   " (" + std::to_string(rejected_ - logged_rejections_) + " rejected)");
  logged_rejections_ = rejected_;
  last_log_ns_ = now;
}

const VectorXq& CommandGate::output(std::int64_t now, std::int64_t tick) {
  if (tick == 0) tick = now;
  while (pending_count_ > 0 && pending_[pending_head_].apply_at <= tick) {
    const Pending& p = pending_[pending_head_];
    active_ = p.qdot;  // same size: no allocation
    active_until_ = p.until;
    applied_cycle_ = p.cycle;
    pending_head_ = (pending_head_ + 1) % kPending;
    --pending_count_;
  }
  return now <= active_until_ ? active_ : zero_;
}

}  // namespace duet::rt
