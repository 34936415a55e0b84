// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/periodic_loop.hpp"

#include <execinfo.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/rate.hpp"

namespace duet::rt {

PeriodicLoop::PeriodicLoop(double rate_hz, const std::atomic<bool>* stop, std::size_t window)
    : rate_hz_(rate_hz), stop_(stop), periods_(window, 0) {
  DUET_THROW_UNLESS(ConfigError, std::isfinite(rate_hz) && rate_hz >= kMinRateHz && rate_hz <= 20000, "rate_hz ", rate_hz,
                    ": expected ", kMinRateHz, " <= rate_hz <= 20000");
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

std::int64_t PeriodicLoop::wait_next() {
  if (next_ == 0) {
    const std::int64_t now = mono_ns();
    // Aligned: the first deadline is the next multiple of the period on CLOCK_MONOTONIC, so that every aligned
    // loop of one rate on this host wakes in the same instant (their states are then one set, not four phases).
    next_ = aligned_ ? (now / period_ns_ + 1) * period_ns_ : now;
    if (aligned_) sleep_until_next();
  } else {
    next_ += period_ns_;
    const std::int64_t now = mono_ns();
    if (next_ < now - 10 * period_ns_) next_ = aligned_ ? (now / period_ns_ + 1) * period_ns_ : now;  // after a long stall, do not try to catch up
    sleep_until_next();
  }
  record(mono_ns());
  return last_wake_;
}

void PeriodicLoop::sleep_until_next() {
  // With a stop flag: sleep in slices so that a stop request is seen within kStopCheckNs.
  for (;;) {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) break;
    const std::int64_t until = stop_ == nullptr ? next_ : std::min(next_, mono_ns() + kStopCheckNs);
    timespec ts{static_cast<time_t>(until / 1000000000), static_cast<long>(until % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) break;
    }
    if (until >= next_) break;
  }
}

void PeriodicLoop::mark_wake(std::int64_t wake) {
  next_ = wake;
  record(wake);
}

void PeriodicLoop::record(std::int64_t wake) {
  if (last_wake_ != 0) {
    periods_[head_] = wake - last_wake_;
    head_ = (head_ + 1) % periods_.size();
    filled_ = std::min(filled_ + 1, periods_.size());
  } else {
    first_wake_ = wake;
  }
  last_wake_ = wake;
  ++cycles_;
}

void PeriodicLoop::end_cycle(std::int64_t end_ns) {
  if (end_ns > next_ + period_ns_) ++overruns_;
}

LoopStats PeriodicLoop::stats() const {
  LoopStats s;
  s.cycles = cycles_;
  s.overruns = overruns_;
  if (filled_ == 0) return s;
  std::vector<std::int64_t> v(periods_.begin(), periods_.begin() + static_cast<std::ptrdiff_t>(filled_));
  std::sort(v.begin(), v.end());
  const auto pct = [&](double p) { return static_cast<double>(v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1)))]) / 1e3; };
  s.period_p50_us = pct(0.5);
  s.period_p99_us = pct(0.99);
  s.period_max_us = static_cast<double>(v.back()) / 1e3;
  double sum = 0;
  for (std::int64_t p : v) sum += static_cast<double>(p);
  s.measured_rate_hz = 1e9 / (sum / static_cast<double>(v.size()));
  return s;
}

namespace {
std::atomic<bool> g_stop{false};
}

std::atomic<bool>& install_stop_signals() {
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  // A crash says where (a component killed by a signal in CI otherwise leaves nothing to read): the backtrace goes
  // to stderr, which `duet launch` prefixes and keeps, then the default action ends the process as before.
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
    std::signal(sig, [](int s) {
      void* frames[64];
      const int n = backtrace(frames, 64);
      const char msg[] = "duet: fatal signal, backtrace:\n";
      [[maybe_unused]] const auto w = write(2, msg, sizeof msg - 1);
      backtrace_symbols_fd(frames, n, 2);
      std::signal(s, SIG_DFL);
      std::raise(s);
    });
  return g_stop;
}

}  // namespace duet::rt
