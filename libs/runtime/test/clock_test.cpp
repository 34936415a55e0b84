// SPDX-License-Identifier: Apache-2.0
// The two clocks are distinct types: a monotonic instant is never taken for a wall-clock one or made from a bare
// integer by accident (the drivers' and cores' interfaces rely on it), and their arithmetic is plain ns.
#include <gtest/gtest.h>

#include <type_traits>

#include "duet/rt/clock.hpp"
#include "duet/rt/sim_fault.hpp"

namespace duet::rt {
namespace {

static_assert(!std::is_convertible_v<MonoTime, WallTime> && !std::is_convertible_v<WallTime, MonoTime>);
static_assert(!std::is_convertible_v<std::int64_t, MonoTime> && !std::is_convertible_v<std::int64_t, WallTime>);
static_assert(!std::is_constructible_v<WallTime, MonoTime>);
static_assert(std::is_trivially_copyable_v<MonoTime> && sizeof(MonoTime) == sizeof(std::int64_t));

TEST(Clock, InstantsDifferInNanosecondsAndCountSecondsFromAnOrigin) {
  const MonoTime a(1'000'000'000), b = a + 250'000'000;
  EXPECT_EQ(b - a, 250'000'000);
  EXPECT_LT(a, b);
  EXPECT_EQ(b - 250'000'000, a);
  EXPECT_DOUBLE_EQ(b.seconds_since(a), 0.25);
  EXPECT_GT(mono_now(), MonoTime(0));
  EXPECT_GT(wall_now(), WallTime(1'600'000'000'000'000'000));  // after 2020: the Unix epoch, not boot time
}

TEST(SimFault, StartsAtTheFirstActivationAndLastsItsDuration) {
  SimFault f(1.0, 0.5);
  EXPECT_FALSE(f.active(MonoTime(5'000'000'000)));  // never activated: no clock yet
  f.activated(MonoTime(2'000'000'000));
  f.activated(MonoTime(2'700'000'000));  // a re-activation does not restart it
  EXPECT_FALSE(f.active(MonoTime(2'999'000'000)));
  EXPECT_TRUE(f.active(MonoTime(3'000'000'000)));
  EXPECT_TRUE(f.active(MonoTime(3'499'000'000)));
  EXPECT_FALSE(f.active(MonoTime(3'500'000'000)));
}

}  // namespace
}  // namespace duet::rt
