// SPDX-License-Identifier: Apache-2.0
#pragma once
// A periodic loop at a configured rate with timing statistics (period jitter, overruns). Sleeps to absolute
// deadlines (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC) so that the rate does not drift. With a stop flag,
// the sleep is cut into slices of at most kStopCheckNs and ends as soon as the flag is set: a signal stops a
// component within ~10 ms at any rate (a signal may be delivered to a middleware thread, so EINTR in this thread
// cannot be relied on).
#include <atomic>
#include <cstdint>
#include <vector>

namespace duet::rt {

struct LoopStats {
  std::uint64_t cycles{0};
  std::uint64_t overruns{0};  ///< cycles whose step ran past the next deadline
  double measured_rate_hz{0};
  double period_p50_us{0}, period_p99_us{0}, period_max_us{0};  ///< over the recent window
};

class PeriodicLoop {
 public:
  static constexpr std::int64_t kStopCheckNs = 10000000;
  /// Throws ConfigError unless kMinRateHz (1 Hz) ≤ rate_hz ≤ 20 kHz (NaN fails). `stop` (optional) ends waits early.
  explicit PeriodicLoop(double rate_hz, const std::atomic<bool>* stop = nullptr, std::size_t window = 4096);
  double rate_hz() const { return rate_hz_; }
  std::int64_t period_ns() const { return period_ns_; }
  /// Deadlines at multiples of the period on CLOCK_MONOTONIC (call before the first wait): loops of one rate on
  /// one host then run in phase, so an event-driven consumer gets their samples as one set.
  void align_to_clock() { aligned_ = true; }
  /// Cycles so far (wake-ups).
  std::uint64_t cycles() const { return cycles_; }

  /// Waits for the next deadline (or until the stop flag is set) and records the period since the previous wake-up.
  /// Returns the wake-up time (monotonic ns). Allocation-free.
  std::int64_t wait_next();
  /// The deadline the current cycle was scheduled for (monotonic ns; a multiple of the period when aligned): the
  /// same instant for every aligned loop of this rate on the host, however late each one woke. Coupled subsystems
  /// decide on it which of their cycles applies a command with an application time.
  std::int64_t scheduled_ns() const { return next_; }
  /// For a cycle started by an event instead of the timer (Wakeup): records the wake-up at `wake` like
  /// wait_next() does, and makes the next deadline one period after it. Allocation-free.
  void mark_wake(std::int64_t wake);
  /// Records that the work of this cycle ended at `end_ns` (to count overruns).
  void end_cycle(std::int64_t end_ns);
  /// Statistics over the recent window (sorts a copy: call at a low rate, e.g. for the health topic).
  LoopStats stats() const;

 private:
  void record(std::int64_t wake);
  void sleep_until_next();
  bool aligned_{false};
  double rate_hz_;
  const std::atomic<bool>* stop_;
  std::int64_t period_ns_;
  std::int64_t next_{0}, last_wake_{0};
  std::vector<std::int64_t> periods_;  // ring buffer, ns
  std::size_t head_{0}, filled_{0};
  std::uint64_t cycles_{0}, overruns_{0};
  std::int64_t first_wake_{0};
};

/// SIGINT/SIGTERM set the returned flag (the lifecycle's "shutdown on signals").
std::atomic<bool>& install_stop_signals();

}  // namespace duet::rt
