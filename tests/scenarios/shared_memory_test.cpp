// SPDX-License-Identifier: Apache-2.0
// Shared memory on one host (dds.shared_memory): the assist_reach deployment, every component on one vendor, with
// shared memory completes its task — `duet launch` starting and supervising iceoryx's RouDi for Cyclone DDS — and an
// ordinary recorder (UDP, no shared memory) records it. Each run is in a network namespace of the test's own, and a
// capture there shows what crosses UDP: with shared memory hardly any user-data datagram (discovery and liveliness
// stay on UDP), without it tens of thousands. RouDi's death fails the launch like a component's; what does not combine is
// refused with the reason. Domains 174 (Cyclone DDS) and 176 (Fast DDS); one RouDi per host: resource lock iceoryx.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "duet/bag/mcap_reader.hpp"
#include "duet/mw/shared_memory.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "duet/testing/scratch.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::run_process;
using duet::testing::source_path;

int domain_of(const std::string& vendor) { return vendor == "cyclonedds" ? 174 : 176; }

// A fresh network namespace for this process and its children, with loopback up: nothing of the suite's other
// tests is counted, nothing of ours leaves.
void enter_own_network_namespace() {
  ASSERT_EQ(unshare(CLONE_NEWNET), 0) << "unshare(CLONE_NEWNET) needs root";
  ASSERT_EQ(std::system("ip link set lo up"), 0);
}

// UDP datagrams of a capture, split by the RTPS port mapping (PB 7400, DG 250, PG 2; d1 = 10, d3 = 11): ports at an
// odd offset from the domain's base carry user data (samples, their heartbeats and acks), even ones discovery and
// liveliness. Parsed from `tcpdump -r` (lines "IP a.b.c.d.PORT > e.f.g.h.PORT: UDP, length N").
struct Datagrams {
  long user{0}, meta{0};
};
Datagrams datagrams(const std::string& pcap, int domain) {
  const auto r = run_process({"tcpdump", "-r", pcap, "-nn", "udp"}, "", 60);
  Datagrams d;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    const auto gt = line.find(" > ");
    const auto colon = line.find(": UDP", gt);
    if (gt == std::string::npos || colon == std::string::npos) continue;
    const std::string to = line.substr(gt + 3, colon - gt - 3);
    const int port = std::atoi(to.substr(to.rfind('.') + 1).c_str());
    const int offset = port - (7400 + 250 * domain);
    if (offset < 0 || offset >= 250) continue;
    (offset % 2 ? d.user : d.meta) += 1;
  }
  return d;
}

// assist_reach on `domain`, its paths absolute, shared memory as asked.
std::string write_deployment(int domain, bool shared_memory, const std::string& extra = "") {
  std::ifstream in(source_path("deployments/assist_reach.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string dds = "dds: {domain: 44, backend: cyclonedds}";
  text.replace(text.find(dds), dds.size(),
               "dds: {domain: " + std::to_string(domain) + ", backend: cyclonedds" + (shared_memory ? ", shared_memory: true" : "") + "}" + extra);
  std::size_t at;
  while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, source_path("config/"));
  const std::string dir = duet::testing::scratch_dir("shm").string();
  const std::string path = dir + "/assist_reach_" + std::to_string(domain) + (shared_memory ? "_shm" : "_udp") + ".yaml";
  std::ofstream(path) << text;
  return path;
}

duet::testing::ProcessResult launch(const std::string& deployment, const std::string& vendor) {
  return run_process({binary_path("tools/duet/duet"), "launch", deployment, "--all-hosts", "--until-task-done", "--backend", vendor},
                     "", 240);
}

std::map<std::string, std::size_t> messages_per_topic(const std::string& file) {
  std::map<std::uint16_t, std::string> topics;
  std::map<std::string, std::size_t> n;
  duet::bag::scan_mcap(file, {nullptr, [&](const duet::bag::Channel& c) { topics[c.id] = c.topic; },
                              [&](const duet::bag::Message& m) {
                                ++n[topics[m.channel_id]];
                                return true;
                              }});
  return n;
}

class SharedMemory : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (duet::mw::roudi_running()) GTEST_SKIP() << "a RouDi that is not this test's runs on the host";
    enter_own_network_namespace();
  }
};

TEST_P(SharedMemory, AssistReachCompletesIsRecordedByAnOrdinaryRecorderAndSendsFewerDatagrams) {
  const std::string vendor = GetParam();
  const int domain = domain_of(vendor);
  // 1. Shared memory, recorded by a recorder that has none.
  const std::string file = (duet::testing::scratch_dir("shm") / (vendor + ".mcap")).string();
  {
    ChildProcess rec({binary_path("tools/duet/duet"), "record", "-a", "-o", file, "--backend", vendor, "--domain",
                      std::to_string(domain), "--interface", "lo", "--status-period", "0.5"});
    const auto r = launch(write_deployment(domain, true), vendor);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("task done"), std::string::npos) << r.out;
    if (vendor == "cyclonedds") {
      EXPECT_NE(r.out.find("started iox-roudi"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("stopped iox-roudi"), std::string::npos) << r.out;
    } else {
      EXPECT_EQ(r.out.find("iox-roudi"), std::string::npos) << "Fast DDS needs no RouDi\n" << r.out;
    }
    rec.send_signal(SIGINT);
    EXPECT_EQ(rec.wait(30), 0) << rec.output();
  }
  const auto n = messages_per_topic(file);
  const auto count = [&](const std::string& t) { return n.count(t) ? n.at(t) : 0; };
  EXPECT_GT(count("duet/assist/arm_left/state"), 1000u) << "the recorder heard the arm's states";
  EXPECT_GT(count("duet/assist/arm_left/command"), 500u) << "and the planner's commands";
  EXPECT_GT(count("duet/assist/planner/status"), 20u);
  std::filesystem::remove(file);
  // 2. The same task without a recorder, with and without shared memory, captured: what goes over UDP.
  std::map<bool, Datagrams> sent;
  for (const bool shm : {true, false}) {
    const std::string pcap = file + (shm ? ".shm.pcap" : ".udp.pcap");
    ChildProcess capture({"tcpdump", "-i", "lo", "-U", "-w", pcap});
    ASSERT_TRUE(capture.wait_for_output("listening on", 20)) << capture.output();
    const auto r = launch(write_deployment(domain, shm), vendor);
    capture.send_signal(SIGINT);
    capture.wait(20);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    sent[shm] = datagrams(pcap, domain);
    std::filesystem::remove(pcap);
    std::printf("%s, shared memory %s: %ld user-data and %ld discovery/liveliness UDP datagrams\n", vendor.c_str(),
                shm ? "on" : "off", sent[shm].user, sent[shm].meta);
  }
  EXPECT_GT(sent[false].user, 20000) << "without shared memory the samples go over UDP (the comparison means something)";
  if (vendor == "cyclonedds") {
    EXPECT_LT(sent[true].user * 20, sent[false].user) << "with shared memory the samples between the host's processes do not";
  } else {
    // Fast DDS 2.9 moves its reliable topics (commands, health, status) to shared memory, but its best-effort writers
    // (the states) select the readers' UDP locators beside the shared-memory ones and keep sending over UDP
    // (docs/dds.md, "Shared memory"): measured here 49 501 → 22 379 user-data datagrams.
    EXPECT_LT(sent[true].user * 3, sent[false].user * 2) << "with shared memory the reliable topics leave UDP";
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, SharedMemory, ::testing::Values("cyclonedds", "fastdds"));

TEST(SharedMemoryFaults, RoudiKilledFailsTheLaunchWithTheReason) {
  if (duet::mw::roudi_running()) GTEST_SKIP() << "a RouDi that is not this test's runs on the host";
  enter_own_network_namespace();
  ChildProcess l({binary_path("tools/duet/duet"), "launch", write_deployment(174, true), "--all-hosts", "--until-task-done",
                  "--backend", "cyclonedds"});
  ASSERT_TRUE(l.wait_for_output("iox-roudi is up", 60)) << l.output();
  const std::string& out = l.output();
  const auto at = out.find("started iox-roudi");
  ASSERT_NE(at, std::string::npos) << out;
  const int pid = std::stoi(out.substr(out.find(" pid ", at) + 5));
  ASSERT_TRUE(l.wait_for_output("arm_left is up", 60)) << l.output();
  kill(pid, SIGKILL);
  EXPECT_EQ(l.wait(60), 1) << l.output();
  EXPECT_NE(l.output().find("FAILED: iox-roudi was killed by signal 9: this host's Cyclone DDS components lost their shared memory"),
            std::string::npos)
      << l.output();
}

TEST(SharedMemoryRefusals, WhatCannotCombineIsRefusedWithTheReason) {
  if (duet::mw::roudi_running()) GTEST_SKIP() << "a RouDi that is not this test's runs on the host";
  // Cyclone DDS, shared memory, no RouDi: a sentence, not iceoryx's wait-then-abort.
  const auto peer = run_process({"/usr/bin/env", "DUET_SHARED_MEMORY=1", binary_path("libs/middleware/duet_mw_peer"), "sub",
                                 "--backend", "cyclonedds", "--domain", "174", "--count", "1", "--timeout-s", "5"},
                                "", 30);
  EXPECT_NE(peer.exit_code, 0);
  EXPECT_NE((peer.out + peer.err).find("needs iceoryx's RouDi on this host, and none is running"), std::string::npos)
      << peer.out << peer.err;
  const auto bad = run_process({"/usr/bin/env", "DUET_SHARED_MEMORY=yes", binary_path("libs/middleware/duet_mw_peer"), "sub",
                                "--backend", "fastdds", "--domain", "176", "--count", "1", "--timeout-s", "5"},
                               "", 30);
  EXPECT_NE((bad.out + bad.err).find("DUET_SHARED_MEMORY: 'yes', expected 1, 0, true or false"), std::string::npos)
      << bad.out << bad.err;
  // A secure deployment with shared memory on Cyclone DDS: refused before anything starts, naming the reason.
  std::ifstream in(source_path("deployments/assist_reach_secure.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto dds = text.find("dds: {");
  ASSERT_NE(dds, std::string::npos) << text;
  text.insert(dds + 6, "shared_memory: true, ");
  std::size_t at;
  while ((at = text.find("../")) != std::string::npos) text.replace(at, 3, source_path(""));
  const std::string path = (duet::testing::scratch_dir("shm") / "secure.yaml").string();
  std::ofstream(path) << text;
  const auto r = run_process({binary_path("tools/duet/duet"), "launch", path, "--all-hosts", "--backend", "cyclonedds"}, "", 30);
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("dds.shared_memory with security"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("outside the DDS-Security plugins"), std::string::npos) << r.err;
}

}  // namespace
