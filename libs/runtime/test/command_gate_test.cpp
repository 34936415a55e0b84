// SPDX-License-Identifier: Apache-2.0
#include "duet/rt/command_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "duet/testing/alloc_counter.hpp"

namespace duet::rt {
namespace {

constexpr std::int64_t kMs = 1000000;

mw::JointVelocityCommand cmd(std::vector<double> qdot, std::int64_t valid_until, std::string target = "arm_left") {
  mw::JointVelocityCommand c;
  c.target = std::move(target);
  c.qdot = std::move(qdot);
  c.valid_until_ns = valid_until;
  return c;
}

TEST(CommandGate, AcceptsAValidCommandAndStopsAtItsDeadlineOrTheTimeout) {
  CommandGate g("arm_left", VectorXq::Constant(3, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  EXPECT_EQ(g.offer(cmd({0.1, -0.2, 0.3}, t + 20 * kMs), t), CommandVerdict::kAccepted);
  EXPECT_DOUBLE_EQ(g.output(t + 10 * kMs)[1], -0.2);
  EXPECT_TRUE(g.output(t + 21 * kMs).isZero());  // past its validity deadline
  EXPECT_EQ(g.offer(cmd({0.1, 0.1, 0.1}, t + 10000 * kMs), t), CommandVerdict::kAccepted);
  EXPECT_FALSE(g.output(t + 49 * kMs).isZero());
  EXPECT_TRUE(g.output(t + 51 * kMs).isZero());  // no new command for the timeout: zero by itself
  EXPECT_EQ(g.accepted(), 2u);
}

// Coherent execution: a command with an application time waits for it, in order; its cycle is reported once it is in
// force and stays after it expired; a late one is applied at once and counted; a far-future or after-deadline
// application time is refused.
TEST(CommandGate, HoldsACommandUntilItsApplicationTimeAndReportsTheCycleInForce) {
  CommandGate g("arm_left", VectorXq::Constant(2, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  mw::JointVelocityCommand a = cmd({0.1, 0.1}, t + 40 * kMs), b = cmd({0.2, 0.2}, t + 41 * kMs);
  a.header.seq = 1, a.cycle = 7, a.apply_at_ns = t + 2 * kMs;
  b.header.seq = 2, b.cycle = 8, b.apply_at_ns = t + 4 * kMs;
  ASSERT_EQ(g.offer(a, t), CommandVerdict::kAccepted);
  ASSERT_EQ(g.offer(b, t + kMs / 2), CommandVerdict::kAccepted);
  EXPECT_TRUE(g.output(t + 1 * kMs).isZero());  // neither is due
  EXPECT_EQ(g.applied_cycle(), 0u);
  EXPECT_DOUBLE_EQ(g.output(t + 2 * kMs)[0], 0.1);  // exactly at its time
  EXPECT_EQ(g.applied_cycle(), 7u);
  EXPECT_DOUBLE_EQ(g.output(t + 3 * kMs)[0], 0.1);
  EXPECT_DOUBLE_EQ(g.output(t + 5 * kMs)[0], 0.2);
  EXPECT_EQ(g.applied_cycle(), 8u);
  EXPECT_TRUE(g.output(t + 42 * kMs).isZero());  // expired: at rest, but still under cycle 8
  EXPECT_EQ(g.applied_cycle(), 8u);
  EXPECT_EQ(g.late(), 0u);
  mw::JointVelocityCommand late = cmd({0.3, 0.3}, t + 90 * kMs);
  late.header.seq = 3, late.cycle = 9, late.apply_at_ns = t + 45 * kMs;
  ASSERT_EQ(g.offer(late, t + 48 * kMs), CommandVerdict::kAccepted);  // 3 ms after its time: at once
  EXPECT_EQ(g.applied_cycle(), 9u);
  EXPECT_DOUBLE_EQ(g.output(t + 48 * kMs)[0], 0.3);
  EXPECT_EQ(g.late(), 1u);
  EXPECT_EQ(g.worst_lateness_ns(), 3 * kMs);
  mw::JointVelocityCommand far = cmd({0.1, 0.1}, t + 5000 * kMs);
  far.header.seq = 4, far.apply_at_ns = t + 3000 * kMs;  // more than 1 s ahead
  EXPECT_EQ(g.offer(far, t + 50 * kMs), CommandVerdict::kBadApplyTime);
  mw::JointVelocityCommand after = cmd({0.1, 0.1}, t + 60 * kMs);
  after.header.seq = 5, after.apply_at_ns = t + 70 * kMs;  // after its own deadline: never in force
  EXPECT_EQ(g.offer(after, t + 50 * kMs), CommandVerdict::kBadApplyTime);
  EXPECT_TRUE(g.output(t + 51 * kMs).isZero());  // a refused command holds still
}

// A process that woke late judges what is due on its tick, but never executes a command past its deadline (found by
// the fault suite: a SIGSTOPped arm, resumed, published states applying a command after its valid_until).
TEST(CommandGate, ALateWakeAppliesWhatItsTickWasDueForButNothingPastItsDeadline) {
  CommandGate g("arm_left", VectorXq::Constant(1, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  mw::JointVelocityCommand a = cmd({0.5}, t + 10 * kMs);
  a.header.seq = 1, a.cycle = 4, a.apply_at_ns = t + 2 * kMs;
  ASSERT_EQ(g.offer(a, t, 0, t), CommandVerdict::kAccepted);
  EXPECT_TRUE(g.output(t + 12 * kMs, t + 3 * kMs).isZero());  // woke 9 ms after its tick: past the deadline
  EXPECT_EQ(g.applied_cycle(), 4u);
  mw::JointVelocityCommand b = cmd({0.25}, t + 40 * kMs);
  b.header.seq = 2, b.cycle = 5, b.apply_at_ns = t + 20 * kMs;
  ASSERT_EQ(g.offer(b, t + 21 * kMs, 0, t + 19 * kMs), CommandVerdict::kAccepted);  // not yet due on this tick
  EXPECT_TRUE(g.output(t + 21 * kMs, t + 19 * kMs).isZero());
  EXPECT_DOUBLE_EQ(g.output(t + 21 * kMs, t + 20 * kMs)[0], 0.25);
}

TEST(CommandGate, AResetDropsHeldCommands) {
  CommandGate g("arm_left", VectorXq::Constant(1, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  mw::JointVelocityCommand a = cmd({0.5}, t + 40 * kMs);
  a.header.seq = 1, a.cycle = 3, a.apply_at_ns = t + 2 * kMs;
  ASSERT_EQ(g.offer(a, t), CommandVerdict::kAccepted);
  g.reset();  // a driver fault: nothing from before it is executed after it
  EXPECT_TRUE(g.output(t + 3 * kMs).isZero());
  EXPECT_EQ(g.applied_cycle(), 0u);
}

TEST(CommandGate, RejectsBadCommandsHoldsStillAndSaysWhy) {
  CommandGate g("arm_left", VectorXq::Constant(3, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  ASSERT_EQ(g.offer(cmd({0.1, 0.1, 0.1}, t + 40 * kMs), t), CommandVerdict::kAccepted);
  struct Case {
    mw::JointVelocityCommand c;
    CommandVerdict v;
    const char* text;
  };
  const Case cases[] = {
      {cmd({0.1, 0.1}, t + 40 * kMs), CommandVerdict::kWrongSize, "qdot has 2 entries, expected 3"},
      {cmd({0.1, std::nan(""), 0.1}, t + 40 * kMs), CommandVerdict::kNotFinite, "qdot[1] = nan"},
      {cmd({0.1, 0.1, 1.5}, t + 40 * kMs), CommandVerdict::kBeyondLimits, "qdot[2] = 1.5"},
      {cmd({0.1, 0.1, 0.1}, t - 1), CommandVerdict::kExpired, "past its validity deadline"},
      {cmd({0.1, 0.1, 0.1}, t + 40 * kMs, "arm_right"), CommandVerdict::kWrongTarget, "'arm_right', this is 'arm_left'"},
  };
  std::uint64_t n = 0;
  for (const Case& c : cases) {
    ASSERT_EQ(g.offer(cmd({0.1, 0.1, 0.1}, t + 40 * kMs), t), CommandVerdict::kAccepted);
    EXPECT_EQ(g.offer(c.c, t), c.v);
    EXPECT_TRUE(g.output(t + kMs).isZero()) << "a rejected command must stop the previous one";
    EXPECT_NE(g.last_rejection().find(c.text), std::string::npos) << g.last_rejection();
    EXPECT_EQ(g.rejected(), ++n);
  }
}

// Issue #11, class 4: the first writer owns the stream; a second writer's commands are refused (and do not stop
// the owner's motion) until the owner has been silent for kOwnerReleaseNs.
TEST(CommandGate, OneCommanderAtATime) {
  CommandGate g("arm_left", VectorXq::Constant(3, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  constexpr std::uint64_t kFirst = 0x1111, kSecond = 0x2222;
  ASSERT_EQ(g.offer(cmd({0.1, 0.1, 0.1}, t + 40 * kMs), t, kFirst), CommandVerdict::kAccepted);
  EXPECT_EQ(g.owner(), kFirst);
  EXPECT_EQ(g.offer(cmd({-0.5, 0.5, 0.5}, t + 40 * kMs), t + kMs, kSecond), CommandVerdict::kSecondCommander);
  EXPECT_DOUBLE_EQ(g.output(t + 2 * kMs)[0], 0.1) << "the owner's command stays active";
  EXPECT_NE(g.last_rejection().find("from a second commander (writer 0000000000002222; writer 0000000000001111 owns"),
            std::string::npos)
      << g.last_rejection();
  // The owner goes on commanding: the second stays refused, however long it insists.
  for (int i = 1; i <= 30; ++i) {
    const std::int64_t now = t + i * 100 * kMs;
    ASSERT_EQ(g.offer(cmd({0.2, 0.2, 0.2}, now + 40 * kMs), now, kFirst), CommandVerdict::kAccepted);
    ASSERT_EQ(g.offer(cmd({0.3, 0.3, 0.3}, now + 40 * kMs), now, kSecond), CommandVerdict::kSecondCommander);
  }
  // The owner falls silent; after the release time the second may take over.
  const std::int64_t last = t + 3000 * kMs;
  EXPECT_EQ(g.offer(cmd({0.3, 0.3, 0.3}, last + 500 * kMs + 40 * kMs), last + 500 * kMs, kSecond),
            CommandVerdict::kSecondCommander);
  EXPECT_EQ(g.offer(cmd({0.3, 0.3, 0.3}, last + 1001 * kMs + 40 * kMs), last + 1001 * kMs, kSecond), CommandVerdict::kAccepted);
  EXPECT_EQ(g.owner(), kSecond);
  EXPECT_EQ(g.offer(cmd({0.1, 0.1, 0.1}, last + 1002 * kMs + 40 * kMs), last + 1002 * kMs, kFirst),
            CommandVerdict::kSecondCommander);
}

TEST(CommandGate, AnOlderOrRepeatedCommandOfTheOwnerIsIgnoredAndTheNewerStaysInForce) {
  CommandGate g("arm_left", VectorXq::Constant(3, 1.0), 50 * kMs);
  const std::int64_t t = 1000 * kMs;
  auto numbered = [&](std::uint64_t seq, double v) {
    mw::JointVelocityCommand c = cmd({v, v, v}, t + 40 * kMs);
    c.header.seq = seq;
    return c;
  };
  ASSERT_EQ(g.offer(numbered(10, 0.5), t, 7), CommandVerdict::kAccepted);
  ASSERT_EQ(g.offer(numbered(12, 0.0), t + kMs, 7), CommandVerdict::kAccepted);  // the planner stops the arm
  // A moving command sent before the stop arrives after it (reordering), then the stop again (duplication).
  EXPECT_EQ(g.offer(numbered(11, 0.5), t + 2 * kMs, 7), CommandVerdict::kOutOfOrder);
  EXPECT_EQ(g.offer(numbered(12, 0.0), t + 3 * kMs, 7), CommandVerdict::kOutOfOrder);
  EXPECT_TRUE(g.output(t + 4 * kMs).isZero()) << "the stop stays in force";
  EXPECT_NE(g.last_rejection().find("(seq 12 is in force)"), std::string::npos) << g.last_rejection();
  EXPECT_EQ(g.offer(numbered(13, 0.2), t + 5 * kMs, 7), CommandVerdict::kAccepted);
  EXPECT_DOUBLE_EQ(g.output(t + 6 * kMs)[0], 0.2);
  // Unnumbered commands (seq 0) are taken in arrival order.
  CommandGate u("arm_left", VectorXq::Constant(3, 1.0), 50 * kMs);
  EXPECT_EQ(u.offer(numbered(0, 0.1), t, 7), CommandVerdict::kAccepted);
  EXPECT_EQ(u.offer(numbered(0, 0.2), t + kMs, 7), CommandVerdict::kAccepted);
}

TEST(CommandGate, AcceptingAndOutputAllocateNothing) {
  CommandGate g("arm_left", VectorXq::Constant(7, 1.0), 50 * kMs);
  const auto c = cmd(std::vector<double>(7, 0.5), 2000 * kMs);
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    g.offer(c, 1000 * kMs);
    (void)g.output(1001 * kMs);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace duet::rt
