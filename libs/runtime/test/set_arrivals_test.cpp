// SPDX-License-Identifier: Apache-2.0
// SetArrivals: a listener wakes the loop at the first new sample of a cycle and at the one completing the set, never
// between; what the loop takes itself counts; a reset starts the next cycle. Threads: four "listeners" each
// delivering one sample per cycle, racing, wake the loop exactly twice a cycle — over 20 000 cycles.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "duet/rt/set_arrivals.hpp"

namespace {

using duet::rt::SetArrivals;

TEST(SetArrivals, TheFirstAndTheCompletingSampleWakeAndNoneBetween) {
  SetArrivals a(4);
  EXPECT_TRUE(a.arrive(2));   // first of the cycle
  EXPECT_FALSE(a.arrive(0));
  EXPECT_FALSE(a.arrive(2));  // a second sample of one source completes nothing
  EXPECT_FALSE(a.arrive(3));
  EXPECT_TRUE(a.arrive(1));   // completes the set
  EXPECT_FALSE(a.arrive(1));  // after completion: nothing more to say
  a.reset();
  EXPECT_TRUE(a.arrive(0));
}

TEST(SetArrivals, WhatTheLoopTookItselfCountsTowardsTheSet) {
  SetArrivals a(3);
  a.arrive(0);  // the loop took source 0 before its listener ran (the loop ignores the answer)
  EXPECT_FALSE(a.arrive(0));  // the listener, late: not a first any more
  EXPECT_FALSE(a.arrive(1));
  EXPECT_TRUE(a.arrive(2));
}

TEST(SetArrivals, OneSourceIsFirstAndLastAtOnceAndSixtyFourAreTheLimit) {
  SetArrivals one(1);
  EXPECT_TRUE(one.arrive(0));
  EXPECT_FALSE(one.arrive(0));
  SetArrivals many(64);
  EXPECT_TRUE(many.arrive(63));
  for (std::size_t i = 0; i < 62; ++i) EXPECT_FALSE(many.arrive(i)) << i;
  EXPECT_TRUE(many.arrive(62));
  EXPECT_THROW(SetArrivals(0), std::invalid_argument);
  EXPECT_THROW(SetArrivals(65), std::invalid_argument);
}

TEST(SetArrivals, RacingListenersCompleteEachCycleExactlyOnce) {
  constexpr int kCycles = 20000;
  SetArrivals a(4);
  std::atomic<int> cycle{0}, wakes{0};
  std::vector<std::thread> listeners;
  std::atomic<int> delivered{0};
  for (std::size_t i = 0; i < 4; ++i)
    listeners.emplace_back([&, i] {
      for (int k = 0; k < kCycles; ++k) {
        while (cycle.load() != k) std::this_thread::yield();  // one sample per cycle, after the loop's reset
        if (a.arrive(i)) wakes.fetch_add(1);
        delivered.fetch_add(1);
      }
    });
  for (int k = 0; k < kCycles; ++k) {
    while (delivered.load() < 4 * k) std::this_thread::yield();
    a.reset();
    cycle.store(k);
  }
  for (auto& t : listeners) t.join();
  EXPECT_EQ(wakes.load(), 2 * kCycles) << "the first and the completing sample of each cycle, whichever thread";
}

}  // namespace
