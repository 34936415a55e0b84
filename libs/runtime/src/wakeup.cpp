// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/wakeup.hpp"

#include <algorithm>
#include <chrono>

#include "duet/rt/clock.hpp"
#include "duet/rt/periodic_loop.hpp"

namespace duet::rt {

void Wakeup::notify() {
  {
    std::lock_guard<std::mutex> l(m_);
    ++count_;
  }
  cv_.notify_one();
}

bool Wakeup::wait_until(std::int64_t deadline) {
  std::unique_lock<std::mutex> l(m_);
  for (;;) {
    if (count_ != seen_) {
      seen_ = count_;
      return true;
    }
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) return false;
    const std::int64_t now = mono_ns();
    if (now >= deadline) return false;
    // condition_variable waits on steady_clock, which is CLOCK_MONOTONIC on Linux (mono_ns's clock).
    const std::int64_t until = stop_ == nullptr ? deadline : std::min(deadline, now + PeriodicLoop::kStopCheckNs);
    cv_.wait_for(l, std::chrono::nanoseconds(until - now));
  }
}

}  // namespace duet::rt
