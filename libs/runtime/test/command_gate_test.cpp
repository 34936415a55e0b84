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
