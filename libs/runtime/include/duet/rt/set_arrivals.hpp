// SPDX-License-Identifier: Apache-2.0
#pragma once
// Which sources of a set have a new sample since the consumer's cycle started, shared between the middleware's
// listener threads and the consumer's loop — so that a listener wakes the loop only when it can act: at the first
// new sample (the loop then knows when a straggler is given up, StateSetTrigger) and at the one that completes the
// set, not at every sample between (on two cores each needless wake-up preempted a component still publishing its
// state: measured with the planner's timeline, docs/performance.md). The loop marks what it takes as well, so a
// sample it took before any listener saw it still counts. Lock-free, at most 64 sources.
#include <atomic>
#include <cstdint>
#include <stdexcept>

namespace duet::rt {

class SetArrivals {
 public:
  explicit SetArrivals(std::size_t sources) : full_(sources >= 64 ? ~0ULL : (1ULL << sources) - 1) {
    if (sources == 0 || sources > 64) throw std::invalid_argument("SetArrivals: 1..64 sources");
  }
  /// Source `i` has a new sample: true when the caller should wake the loop (the first of the cycle, or the last).
  bool arrive(std::size_t i) noexcept {
    const std::uint64_t bit = 1ULL << (i & 63);
    const std::uint64_t before = fresh_.fetch_or(bit, std::memory_order_acq_rel);
    return before == 0 || ((before & bit) == 0 && (before | bit) == full_);
  }
  /// The loop started a cycle: every source is old again.
  void reset() noexcept { fresh_.store(0, std::memory_order_release); }

 private:
  std::uint64_t full_;
  std::atomic<std::uint64_t> fresh_{0};
};

}  // namespace duet::rt
