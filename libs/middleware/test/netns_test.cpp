// SPDX-License-Identifier: Apache-2.0
// The conformance exchange across two network namespaces standing in for two machines: a veth link between
// them, one participant in each, for all four vendor pairs. The test creates the namespaces and removes
// them. Needs root (CAP_NET_ADMIN) and iproute2; skipped, with the reason, without them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::ChildProcess;
using duet::testing::run_process;

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

class TwoHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    // The namespaces this test makes are its machines: their own interfaces, not the suite's loopback rule.
    ::unsetenv("DUET_INTERFACE");
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
    if (sh("command -v ip >/dev/null 2>&1") != 0) GTEST_SKIP() << "needs iproute2";
    const std::string id = std::to_string(getpid());
    a_ = "duetA" + id;
    b_ = "duetB" + id;
    const std::string va = "va" + id, vb = "vb" + id;
    ASSERT_EQ(sh("ip netns add " + a_), 0);
    ASSERT_EQ(sh("ip netns add " + b_), 0);
    ASSERT_EQ(sh("ip link add " + va + " netns " + a_ + " type veth peer name " + vb + " netns " + b_), 0);
    for (const auto& [ns, dev, ip] : {std::tuple{a_, va, std::string("10.231.0.1")}, std::tuple{b_, vb, std::string("10.231.0.2")}}) {
      ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " addr add " + ip + "/24 dev " + dev), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set " + dev + " multicast on"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set " + dev + " up"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " route add 224.0.0.0/4 dev " + dev), 0);
    }
  }
  void TearDown() override {
    if (!a_.empty()) sh("ip netns del " + a_ + " 2>/dev/null");
    if (!b_.empty()) sh("ip netns del " + b_ + " 2>/dev/null");
  }
  std::vector<std::string> peer(const std::string& ns, const std::string& role, const std::string& backend,
                                const std::string& ip, int domain) {
    return {"ip", "netns", "exec", ns, duet::testing::binary_path("libs/middleware/duet_mw_peer"), role, "--backend", backend,
            "--domain", std::to_string(domain), "--interface", ip, "--count", "20", "--timeout-s", "60",
            "--type", "KinematicState"};
  }
  std::string a_, b_;
};

TEST_F(TwoHosts, AllFourVendorPairsExchangeBitExactSamplesAcrossTheLink) {
  int domain = 170;  // 170-173: one per pair
  for (const auto& [pub_b, sub_b] : {std::pair{"fastdds", "fastdds"}, std::pair{"cyclonedds", "cyclonedds"},
                                     std::pair{"fastdds", "cyclonedds"}, std::pair{"cyclonedds", "fastdds"}}) {
    SCOPED_TRACE(std::string(pub_b) + " (host A) -> " + sub_b + " (host B)");
    ChildProcess sub(peer(b_, "sub", sub_b, "10.231.0.2", domain));
    auto pa = peer(a_, "pub", pub_b, "10.231.0.1", domain);
    pa.insert(pa.end(), {"--start-on-signal", "1"});
    ChildProcess pub(pa);
    ASSERT_TRUE(sub.wait_for_output("SUB-MATCHED", 60)) << sub.output();
    ASSERT_TRUE(pub.wait_for_output("MATCHED", 60)) << pub.output();
    // `ip netns exec` execs the peer in place, so the signal reaches it.
    pub.send_signal(SIGUSR1);
    EXPECT_EQ(sub.wait(90), 0) << sub.output();
    EXPECT_NE(sub.output().find("RECEIVED 20 bit-exact"), std::string::npos) << sub.output();
    pub.send_signal(SIGTERM);
    EXPECT_EQ(pub.wait(20), 0) << pub.output();
    ++domain;
  }
}

}  // namespace
