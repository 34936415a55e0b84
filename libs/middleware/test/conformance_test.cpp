// SPDX-License-Identifier: Apache-2.0
// One middleware conformance suite, registered once per vendor pair (publisher backend → subscriber backend)
// by duet_for_each_backend_pair() in CMake: DUET_PUB_BACKEND, DUET_SUB_BACKEND and DUET_DOMAIN_BASE come from
// the environment. Publisher and subscriber are separate processes (duet_mw_peer); every test waits on
// conditions printed by the peers, never on sleeps, and uses its own domain id.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::ChildProcess;

std::string env(const char* k, const char* fallback) {
  const char* v = std::getenv(k);
  return v ? v : fallback;
}
const std::string kPub = env("DUET_PUB_BACKEND", "cyclonedds");
const std::string kSub = env("DUET_SUB_BACKEND", "cyclonedds");
const int kDomainBase = std::stoi(env("DUET_DOMAIN_BASE", "100"));
std::string peer() { return duet::testing::binary_path("libs/middleware/duet_mw_peer"); }

std::vector<std::string> args(const std::string& role, const std::string& backend, int domain,
                              std::vector<std::string> extra) {
  std::vector<std::string> a = {peer(), role, "--backend", backend, "--domain", std::to_string(domain)};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Runs sub and pub; returns the subscriber's exit status. The publisher is stopped afterwards.
int exchange(int domain, const std::vector<std::string>& sub_extra, const std::vector<std::string>& pub_extra,
             std::string* sub_out = nullptr) {
  ChildProcess sub(args("sub", kSub, domain, sub_extra));
  std::vector<std::string> pa = pub_extra;
  pa.insert(pa.end(), {"--start-on-signal", "1"});
  ChildProcess pub(args("pub", kPub, domain, pa));
  // Start publishing once the writer *and* the reader have matched.
  EXPECT_TRUE(sub.wait_for_output("SUB-MATCHED", 60)) << sub.output();
  EXPECT_TRUE(pub.wait_for_output("MATCHED", 60)) << pub.output();
  pub.send_signal(SIGUSR1);
  const int rc = sub.wait(60);
  if (sub_out) *sub_out = sub.output();
  pub.send_signal(SIGTERM);
  EXPECT_EQ(pub.wait(20), 0) << pub.output();
  return rc;
}

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, EveryTypeRoundTripsBitExactlyReliable) {
  const int domain = kDomainBase + 0;
  std::string out;
  const std::vector<std::string> common = {"--type", GetParam(), "--count", "24", "--qos", "reliable"};
  std::vector<std::string> sub = common;
  sub.insert(sub.end(), {"--timeout-s", "40"});
  EXPECT_EQ(exchange(domain + static_cast<int>(std::hash<std::string>{}(GetParam()) % 3), sub, common, &out), 0)
      << kPub << " -> " << kSub << "\n" << out;
  EXPECT_NE(out.find("RECEIVED 24 bit-exact"), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(Types, Conformance,
                         ::testing::Values("KinematicState", "JointVelocityCommand", "BaseOdometry", "HumanState",
                                           "FesCommand", "TaskStatus", "ComponentHealth", "Wrench", "TaskEvent"));

TEST(ConformanceQos, BestEffortDeliversBitExactSamples) {
  // Best effort may drop on a busy machine; loopback delivers, and what arrives must be exact.
  std::string out;
  EXPECT_EQ(exchange(kDomainBase + 3, {"--count", "5", "--qos", "best_effort", "--timeout-s", "40"},
                     {"--count", "2000", "--qos", "best_effort", "--period-us", "2000"}, &out),
            0)
      << out;
}

TEST(ConformanceEvents, DeadlineMissedFiresWhenThePublisherStops) {
  if (env("DUET_SHARED_MEMORY", "0") == "1" && (kPub == "cyclonedds" || kSub == "cyclonedds"))
    GTEST_SKIP() << "Cyclone DDS with shared memory runs without a DDS deadline: iceoryx takes only endpoints without "
                    "one (docs/dds.md, \"Shared memory\")";
  std::string out;
  EXPECT_EQ(exchange(kDomainBase + 4, {"--count", "5", "--qos", "state", "--period-us", "10000", "--expect", "deadline"},
                     {"--count", "5", "--qos", "state", "--period-us", "10000"}, &out),
            0)
      << out;
  EXPECT_NE(out.find("DEADLINE-MISSED"), std::string::npos) << out;
}

TEST(ConformanceEvents, LivelinessLostFiresWhenThePublisherIsKilled) {
  const int domain = kDomainBase + 5;
  ChildProcess sub(args("sub", kSub, domain,
                        {"--count", "5", "--qos", "state", "--period-us", "10000", "--expect", "liveliness"}));
  ChildProcess pub(args("pub", kPub, domain, {"--count", "50", "--qos", "state", "--period-us", "10000"}));
  ASSERT_TRUE(sub.wait_for_output("READY", 60)) << sub.output();
  // Killed once it has sent its samples and idles (alive, asserting its liveliness): not inside a write. With shared
  // memory, iceoryx 2.0.3 guards a publisher's port with an inter-process lock that does not survive its holder's
  // death — a kill inside a write left RouDi and the subscriber waiting on it for good in one clean-clone run
  // (docs/dds.md, "Shared memory on one host"). Dying mid-write is not what this case is about.
  ASSERT_TRUE(pub.wait_for_output("SENT 50", 60)) << pub.output();
  pub.send_signal(SIGKILL);  // no goodbye: only the lease can tell
  EXPECT_EQ(sub.wait(30), 0) << sub.output();
  EXPECT_NE(sub.output().find("LIVELINESS-LOST"), std::string::npos) << sub.output();
  EXPECT_NE(sub.output().find("alive=0"), std::string::npos) << sub.output();
}

}  // namespace
