// SPDX-License-Identifier: Apache-2.0
#pragma once
// A wake-up signal from middleware threads to a component's loop: a listener calls notify() when data arrives,
// the loop sleeps in wait_until() until something was notified since it last looked, a deadline, or (with a
// stop flag) within kStopCheckNs of a stop request. Used by event-driven cycles (the planner's trigger: states).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace duet::rt {

class Wakeup {
 public:
  explicit Wakeup(const std::atomic<bool>* stop = nullptr) : stop_(stop) {}
  void notify();
  /// Returns true when notified since the previous call returned, false at the deadline (monotonic ns) or stop.
  bool wait_until(std::int64_t deadline_mono_ns);

 private:
  const std::atomic<bool>* stop_;
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t count_{0}, seen_{0};
};

}  // namespace duet::rt
