// SPDX-License-Identifier: Apache-2.0
#pragma once
// When an event-driven consumer of several periodic sources (the planner, of its subsystems' states) runs its
// next cycle: as soon as every source has a new sample, or a quarter period after the first new one arrived (a
// straggler's sample goes into the next cycle instead of holding this one back); never sooner than 0.75 period
// after the previous cycle (at most 4/3 of the configured rate, and one late cycle does not lock the phase late);
// at the latest 1.5 periods after it — the timer fallback, so that a silent source still goes stale.
// Pure bookkeeping on a given clock (no threads, no sleeping): the caller sleeps until deadline().
#include <cstdint>
#include <vector>

namespace duet::rt {

class StateSetTrigger {
 public:
  StateSetTrigger(std::size_t sources, std::int64_t period_ns) : fresh_(sources, false), period_(period_ns) {}
  /// A new sample of source `i` was taken at `now`.
  void arrived(std::size_t i, std::int64_t now) {
    if (!fresh_[i]) ++fresh_count_;
    fresh_[i] = true;
    if (first_ == 0) first_ = now;
  }
  /// When the next cycle is due (monotonic ns; 0 before the first cycle = now).
  std::int64_t deadline() const {
    if (last_ == 0) return 0;
    const std::int64_t earliest = last_ + period_ * 3 / 4, latest = last_ + period_ * 3 / 2;
    std::int64_t ready = latest;
    if (fresh_count_ == fresh_.size()) ready = earliest;
    else if (first_ != 0) ready = first_ + period_ / 4 > earliest ? first_ + period_ / 4 : earliest;
    return ready < latest ? ready : latest;
  }
  bool due(std::int64_t now) const { return now >= deadline(); }
  /// The cycle started at `now`: every source counts as old again.
  void started(std::int64_t now) {
    last_ = now;
    first_ = 0;
    fresh_count_ = 0;
    for (std::size_t i = 0; i < fresh_.size(); ++i) fresh_[i] = false;
  }

 private:
  std::vector<bool> fresh_;
  std::size_t fresh_count_{0};
  std::int64_t period_, last_{0}, first_{0};
};

}  // namespace duet::rt
