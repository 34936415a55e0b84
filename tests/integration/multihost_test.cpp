// SPDX-License-Identifier: Apache-2.0
// Three network namespaces stand in for three machines of the ASSIST deployment: trunk (base + torso, Cyclone),
// arms (both arms, Fast DDS: the other vendor), perception (the human tracker, and the probe that plays the
// planner until there is one). Each runs `duet launch --host`; the probe on the perception host commands the
// left arm across the network and sees it move; `duet deploy status` from there sees all five components. The
// test creates the namespaces and a bridge, and removes them. Needs root; domain 214.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;

int sh(const std::string& c) { return std::system(c.c_str()); }

class ThreeHosts : public ::testing::Test {
 protected:
  void SetUp() override {
    // The namespaces this test makes are its machines: their own interfaces, not the suite's loopback rule.
    ::unsetenv("DUET_INTERFACE");
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
    if (sh("command -v ip >/dev/null 2>&1") != 0) GTEST_SKIP() << "needs iproute2";
    id_ = std::to_string(getpid());
    br_ = "dBR" + id_;
    ASSERT_EQ(sh("ip netns add " + br_), 0);
    ASSERT_EQ(sh("ip -n " + br_ + " link add br0 type bridge && ip -n " + br_ + " link set br0 type bridge mcast_snooping 0 && ip -n " +
                 br_ + " link set br0 up && ip -n " + br_ + " link set lo up"),
              0);
    int i = 1;
    for (const std::string h : {"trunk", "arms", "perception"}) {
      const std::string ns = ns_of(h), v = "v" + std::to_string(i) + id_, pv = "p" + std::to_string(i) + id_;
      ASSERT_EQ(sh("ip netns add " + ns), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
      ASSERT_EQ(sh("ip link add " + v + " netns " + ns + " type veth peer name " + pv + " netns " + br_), 0);
      ASSERT_EQ(sh("ip -n " + br_ + " link set " + pv + " master br0 && ip -n " + br_ + " link set " + pv + " up"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " addr add 10.231.1." + std::to_string(i) + "/24 dev " + v + " && ip -n " + ns + " link set " + v +
                   " multicast on && ip -n " + ns + " link set " + v + " up && ip -n " + ns + " route add 224.0.0.0/4 dev " + v),
                0);
      ++i;
    }
  }
  void TearDown() override {
    for (const std::string h : {"trunk", "arms", "perception"}) sh("ip netns del " + ns_of(h) + " 2>/dev/null");
    if (!br_.empty()) sh("ip netns del " + br_ + " 2>/dev/null");
  }
  std::string ns_of(const std::string& host) const { return "d" + host.substr(0, 4) + id_; }
  std::string id_, br_;
};

TEST_F(ThreeHosts, ComponentsPublishAndAreCommandedAcrossHostsAndVendors) {
  // The repository's deployment with its own domain.
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_multihost_" + id_)).string();
  std::filesystem::create_directories(dir + "/deployments");
  std::ifstream in(source_path("deployments/assist_components.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("domain: 42"), 10, "domain: 214");
  std::size_t at;
  while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, source_path("config/"));
  std::ofstream(dir + "/deployments/assist.yaml") << text;
  const std::string file = dir + "/deployments/assist.yaml";
  std::vector<std::unique_ptr<ChildProcess>> launches;
  for (const std::string h : {"trunk", "arms", "perception"})
    launches.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{"ip", "netns", "exec", ns_of(h), binary_path("tools/duet/duet"), "launch", file, "--host", h,
                                 "--up-timeout", "60"}));
  // The arms come after the torso, which runs on another host: their launcher waits for it over the network.
  ASSERT_TRUE(launches[1]->wait_for_output("torso is up (on host trunk)", 90)) << launches[1]->output() << launches[0]->output();
  ASSERT_TRUE(launches[1]->wait_for_output("arm_left is up", 60)) << launches[1]->output();
  ASSERT_TRUE(launches[2]->wait_for_output("human is up", 60)) << launches[2]->output();
  // The probe (planner stand-in) on the perception host, on Cyclone, commands the Fast DDS arm on the arms host.
  const auto probe = duet::testing::run_process(
      {"ip", "netns", "exec", ns_of("perception"), binary_path("tests/integration/duet_netns_probe"), "cyclonedds", "214",
       "duet/assist", "arm_left"},
      "", 120);
  EXPECT_EQ(probe.exit_code, 0) << probe.out << probe.err;
  EXPECT_NE(probe.out.find("MOVED"), std::string::npos) << probe.out;
  const auto status = duet::testing::run_process(
      {"ip", "netns", "exec", ns_of("perception"), binary_path("tools/duet/duet"), "deploy", "status", file, "--wait", "6"}, "", 60);
  EXPECT_EQ(status.exit_code, 0) << status.out << status.err;
  for (const std::string inst : {"base", "torso", "arm_left", "arm_right", "human"})
    EXPECT_NE(status.out.find(inst), std::string::npos) << status.out;
  for (auto& l : launches) l->send_signal(SIGTERM);
  for (auto& l : launches) EXPECT_EQ(l->wait(30), 0) << l->output();
  std::filesystem::remove_all(dir);
}

TEST_F(ThreeHosts, ThePlannerStopsWhenTheArmsHostGoesAwayAndTheTaskCompletesAfterItReturns) {
  // The ASSIST deployment with the planner on the perception host (the arms on Fast DDS, the rest on Cyclone).
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_multihost_task_" + id_)).string();
  std::filesystem::create_directories(dir + "/deployments");
  const std::string c = source_path("config/");
  // Planner at 200 Hz: "stale" = older than 3 periods (15 ms), robust on a busy 2-core machine.
  std::ifstream pin(source_path("config/planner/assist_reach.yaml"));
  std::string planner((std::istreambuf_iterator<char>(pin)), std::istreambuf_iterator<char>());
  planner.replace(planner.find("rate_hz: 500"), 12, "rate_hz: 200");
  planner.replace(planner.find("stale_after_periods: 10"), 23, "stale_after_periods: 3");
  planner.replace(planner.find("task: ../tasks/assist_reach.yaml"), 32, "task: " + c + "tasks/assist_reach.yaml");
  std::ofstream(dir + "/planner.yaml") << planner;
  const std::string file = dir + "/deployments/assist.yaml";
  std::ofstream(file) << "name: assist_task\ndds: {domain: 213, backend: cyclonedds}\nhosts:\n"
                         "  - name: trunk\n    components:\n"
                         "      - {kind: base_odometry, config: " << c << "components/assist/base.yaml}\n"
                         "      - {kind: torso, config: " << c << "components/assist/torso.yaml, after: [base]}\n"
                         "  - name: arms\n    components:\n"
                         "      - {kind: arm, config: " << c << "components/assist/arm_left.yaml, backend: fastdds, after: [torso]}\n"
                         "      - {kind: arm, config: " << c << "components/assist/arm_right.yaml, backend: fastdds, after: [torso]}\n"
                         "  - name: perception\n    components:\n"
                         "      - {kind: planner, config: " << dir << "/planner.yaml, after: [arm_left, arm_right], restart: \"no\"}\n";
  const auto launch = [&](const std::string& host, bool until_done) {
    std::vector<std::string> a = {"ip", "netns", "exec", ns_of(host), binary_path("tools/duet/duet"), "launch", file, "--host", host,
                                  "--up-timeout", "90"};
    if (until_done) a.push_back("--until-task-done");
    return std::make_unique<ChildProcess>(a);
  };
  auto trunk = launch("trunk", false);
  auto arms = launch("arms", false);
  auto perception = launch("perception", true);
  ASSERT_TRUE(perception->wait_for_output("phase 1/1 'carry forward'", 120)) << perception->output() << arms->output();
  // The arms' host goes away mid-task.
  arms->send_signal(SIGTERM);
  EXPECT_EQ(arms->wait(30), 0) << arms->output();
  ASSERT_TRUE(perception->wait_for_output("stale: state of 'arm_", 30)) << perception->output();
  EXPECT_NE(perception->output().find("all commands zero"), std::string::npos);
  // It comes back; the planner resumes by itself and the task completes.
  arms = launch("arms", false);
  ASSERT_TRUE(perception->wait_for_output("states fresh again: resuming", 120)) << perception->output() << arms->output();
  EXPECT_EQ(perception->wait(180), 0) << perception->output();
  EXPECT_NE(perception->output().find("task done"), std::string::npos) << perception->output();
  for (auto* l : {trunk.get(), arms.get()}) {
    l->send_signal(SIGTERM);
    EXPECT_EQ(l->wait(30), 0) << l->output();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
