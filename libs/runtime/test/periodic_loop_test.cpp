// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/periodic_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/rate.hpp"

namespace duet::rt {
namespace {

TEST(PeriodicLoop, KeepsAnAbsoluteScheduleAndCountsOverruns) {
  PeriodicLoop loop(500.0);  // 2 ms
  const std::int64_t start = mono_ns();
  for (int i = 0; i < 100; ++i) {
    loop.wait_next();
    loop.end_cycle(mono_ns());
  }
  const std::int64_t elapsed = mono_ns() - start;
  // 99 periods of 2 ms: absolute deadlines do not drift (no lower-than-schedule run is possible).
  EXPECT_GE(elapsed, 99 * 2000000 - 100000);
  const LoopStats s = loop.stats();
  EXPECT_EQ(s.cycles, 100u);
  EXPECT_GT(s.period_p50_us, 0.0);
  // Forced overrun: a 5 ms step at 2 ms period.
  loop.wait_next();
  const std::int64_t t = mono_ns();
  while (mono_ns() - t < 5000000) {
  }
  loop.end_cycle(mono_ns());
  EXPECT_GE(loop.stats().overruns, 1u);
}

TEST(PeriodicLoop, RejectsImpossibleRates) {
  EXPECT_THROW(PeriodicLoop(0.0), ConfigError);
  EXPECT_THROW(PeriodicLoop(1e6), ConfigError);
  EXPECT_THROW(PeriodicLoop(std::nan("")), ConfigError);
  EXPECT_THROW(PeriodicLoop(1e-9), ConfigError);  // used to overflow 10 periods and spin at ~13 kHz
  EXPECT_THROW(PeriodicLoop(0.5), ConfigError);
  EXPECT_NO_THROW(PeriodicLoop{kMinRateHz});
}

// Issue #11, class 5: a stop request ends the wait at once, not at the next deadline (1 s here).
TEST(PeriodicLoop, AStopRequestEndsTheWaitBeforeTheDeadline) {
  std::atomic<bool> stop{false};
  PeriodicLoop loop(1.0, &stop);
  loop.wait_next();  // the first wake-up is immediate
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  const std::int64_t t0 = mono_ns();
  loop.wait_next();
  const std::int64_t waited = mono_ns() - t0;
  t.join();
  EXPECT_LT(waited, 500000000) << "waited " << static_cast<double>(waited) / 1e6 << " ms of a 1000 ms period";
  EXPECT_GE(waited, 15000000);  // and not before the stop request
}

TEST(RateHz, AbsentGivesTheDefaultAndEveryBadValueIsNamed) {
  EXPECT_EQ(resolve_rate_hz(false, 0, 1000, "f.yaml"), 1000);
  EXPECT_EQ(resolve_rate_hz(true, 250, 1000, "f.yaml"), 250);
  for (const double bad : {0.0, 1e-6, 1e-9, -5.0, 20000.0, std::nan(""), HUGE_VAL}) {
    try {
      resolve_rate_hz(true, bad, 1000, "f.yaml");
      ADD_FAILURE() << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("f.yaml: rate_hz: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("expected 1 <= rate_hz <= 10000 Hz"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace duet::rt
