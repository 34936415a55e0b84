// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/periodic_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"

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
}

}  // namespace
}  // namespace duet::rt
