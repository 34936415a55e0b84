// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/state_set_trigger.hpp"

#include <gtest/gtest.h>

namespace duet::rt {
namespace {

constexpr std::int64_t kP = 1000000;  // 1 ms

TEST(StateSetTrigger, FiresWhenEverySourceHasANewSampleButNotBefore075Period) {
  StateSetTrigger t(3, kP);
  EXPECT_TRUE(t.due(0));  // the first cycle at once
  t.started(10 * kP);
  t.arrived(0, 10 * kP + 100000);
  t.arrived(1, 10 * kP + 120000);
  t.arrived(1, 10 * kP + 130000);  // twice from one source is still one
  EXPECT_FALSE(t.due(10 * kP + 140000));
  t.arrived(2, 10 * kP + 150000);
  EXPECT_EQ(t.deadline(), 10 * kP + 750000);  // complete, but 0.75 period after the last cycle at the soonest
  t.started(t.deadline());
  for (std::size_t i = 0; i < 3; ++i) t.arrived(i, 11 * kP + 600000);
  EXPECT_TRUE(t.due(11 * kP + 600000));  // a complete set 0.85 period after the last cycle: at once
}

TEST(StateSetTrigger, AStragglerWaitsAQuarterPeriodAndASilentSetFallsBackToTheTimer) {
  StateSetTrigger t(2, kP);
  t.started(0 + 1);
  t.arrived(0, 900000);
  EXPECT_EQ(t.deadline(), 900000 + kP / 4);  // one of two: a quarter period for the other
  t.started(t.deadline());
  EXPECT_EQ(t.deadline(), 1150000 + kP * 3 / 2);  // nothing new: the timer fallback, 1.5 periods
}

}  // namespace
}  // namespace duet::rt
