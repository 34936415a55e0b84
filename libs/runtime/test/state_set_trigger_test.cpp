// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/state_set_trigger.hpp"

#include <gtest/gtest.h>

#include <string>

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

#include "duet/rt/driver_status.hpp"

namespace duet::rt {
namespace {

TEST(DriverHealth, AFaultIsATransitionRetriedOnceASecondUntilActivationSucceeds) {
  DriverHealth h;
  EXPECT_STREQ(h.state(), "active");
  EXPECT_FALSE(h.report(DriverStatus::ok(), MonoTime(0)));  // ok → ok: no news
  EXPECT_TRUE(h.report(DriverStatus::degraded("late by %d us", 300), MonoTime(1000)));
  EXPECT_STREQ(h.state(), "degraded");
  EXPECT_FALSE(h.report(DriverStatus::degraded("late by %d us", 400), MonoTime(2000)));  // a new reason, same level
  EXPECT_STREQ(h.status().reason, "late by 400 us");
  EXPECT_TRUE(h.report(DriverStatus::fault("power off"), MonoTime(10 * kP)));
  EXPECT_TRUE(h.in_fault());
  EXPECT_STREQ(h.state(), "fault");
  EXPECT_EQ(h.faults(), 1u);
  EXPECT_FALSE(h.retry_due(MonoTime(10 * kP + 999 * kP)));  // the first attempt one second after the fault
  EXPECT_TRUE(h.retry_due(MonoTime(10 * kP + 1000 * kP)));
  h.retried(MonoTime(1010 * kP));
  EXPECT_FALSE(h.report(DriverStatus::fault("power off: activation refused"), MonoTime(1010 * kP)));  // still in fault
  EXPECT_FALSE(h.retry_due(MonoTime(1010 * kP + 999 * kP)));
  EXPECT_TRUE(h.retry_due(MonoTime(2010 * kP)));
  h.retried(MonoTime(2010 * kP));
  EXPECT_TRUE(h.report(DriverStatus::ok(), MonoTime(2010 * kP)));
  EXPECT_STREQ(h.state(), "active");
  EXPECT_TRUE(h.report(DriverStatus::fault("again"), MonoTime(3000 * kP)));
  EXPECT_EQ(h.faults(), 2u);
}

TEST(DriverStatus, TheWorseOfTwoWinsAndReasonsAreBounded) {
  const DriverStatus a = DriverStatus::degraded("a"), f = DriverStatus::fault("%s", std::string(500, 'x').c_str());
  EXPECT_TRUE(a.worst(f).is_fault());
  EXPECT_TRUE(f.worst(a).is_fault());
  EXPECT_EQ(std::string(f.reason).size(), sizeof(f.reason) - 1);  // cut, terminated
  EXPECT_TRUE(DriverStatus::ok().worst(DriverStatus::ok()).is_ok());
}

}  // namespace
}  // namespace duet::rt
