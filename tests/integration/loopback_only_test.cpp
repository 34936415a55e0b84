// SPDX-License-Identifier: Apache-2.0
// Nothing leaves the machine: while a scenario runs over DDS on each vendor (launch, its components, its watchers),
// a `duet topic list` and this test's own participants, a packet socket captures every frame on every interface.
// No RTPS datagram may appear on any interface but loopback; some must appear on loopback (the capture works).
// The suite's rule (ctest's DUET_INTERFACE=lo, see cmake/DuetHelpers.cmake) is what this checks: a participant
// that autodetected its interface would announce itself on the machine's external one. Domains 224-225. Benchmarks
// are run by hand, outside that environment: run so here (DUET_INTERFACE unset), they must keep to loopback by
// themselves. Domains 204-206.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::run_process;
using duet::testing::source_path;

// RTPS datagrams per interface, from an AF_PACKET socket (every frame in and out, on every interface).
class Capture {
 public:
  Capture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    running_ = true;
    thread_ = std::thread([this] { loop(); });
  }
  ~Capture() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  std::map<std::string, long> rtps() {
    std::lock_guard<std::mutex> l(m_);
    return rtps_;
  }
  std::string example() {
    std::lock_guard<std::mutex> l(m_);
    return example_;
  }

 private:
  void loop() {
    std::uint8_t buf[65536];
    while (running_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      sockaddr_ll from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n > 0) take(buf, static_cast<std::size_t>(n), from);
    }
  }
  // Ethernet (loopback frames carry an all-zero Ethernet header too), IPv4, UDP, then the RTPS magic.
  void take(const std::uint8_t* b, std::size_t n, const sockaddr_ll& from) {
    if (n < sizeof(ether_header) + sizeof(iphdr)) return;
    ether_header eth;
    std::memcpy(&eth, b, sizeof eth);
    if (ntohs(eth.ether_type) != ETHERTYPE_IP) return;
    iphdr ip;
    std::memcpy(&ip, b + sizeof eth, sizeof ip);
    const std::size_t ihl = 4u * ip.ihl;
    if (ip.protocol != IPPROTO_UDP || ihl < sizeof ip) return;
    const std::size_t udp_at = sizeof eth + ihl, payload = udp_at + sizeof(udphdr);
    if (n < payload + 4 || std::memcmp(b + payload, "RTPS", 4) != 0) return;
    char name[IF_NAMESIZE] = "?";
    if_indextoname(static_cast<unsigned>(from.sll_ifindex), name);
    udphdr udp;
    std::memcpy(&udp, b + udp_at, sizeof udp);
    char dst[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &ip.daddr, dst, sizeof dst);
    std::lock_guard<std::mutex> l(m_);
    ++rtps_[name];
    if (std::string(name) != "lo" && example_.empty())  // the first one off loopback, for the failure message
      example_ = std::string(name) + ": RTPS to " + dst + ":" + std::to_string(ntohs(udp.uh_dport));
  }
  int fd_{-1};
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex m_;
  std::map<std::string, long> rtps_;
  std::string example_;
};

// Every interface's RTPS count in one line; the datagrams seen off loopback.
long off_loopback(const std::map<std::string, long>& seen, std::string& summary) {
  long off = 0;
  for (const auto& [iface, count] : seen) {
    summary += iface + " " + std::to_string(count) + "; ";
    if (iface != "lo") off += count;
  }
  return off;
}

TEST(LoopbackOnly, AScenarioOnEachVendorSendsNoDdsPacketOffTheMachine) {
  Capture cap;
  if (!cap.ok()) GTEST_SKIP() << "a packet socket needs root (CAP_NET_RAW): " << std::strerror(errno);
  ASSERT_STREQ(std::getenv("DUET_INTERFACE"), "lo") << "the suite's environment (cmake/DuetHelpers.cmake) is not set";
  for (const auto& [backend, domain] : {std::pair{"cyclonedds", 224}, std::pair{"fastdds", 225}}) {
    // This test's own participant, made without naming an interface, as most tests and tools do.
    duet::mw::ParticipantOptions o;
    o.backend = duet::mw::parse_backend(backend);
    o.domain = domain;
    auto own = duet::mw::Participant::create(o);
    const auto r = run_process({binary_path("tools/duet/duet"), "launch", source_path("deployments/kuka_setpoint.yaml"), "--all-hosts",
                                "--until-task-done", "--domain", std::to_string(domain), "--backend", backend},
                               "", 180);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    const auto list = run_process({binary_path("tools/duet/duet"), "topic", "list", "--wait", "1", "--domain", std::to_string(domain),
                                   "--backend", backend});
    EXPECT_EQ(list.exit_code, 0) << list.err;
  }
  const auto seen = cap.rtps();
  std::string summary;
  EXPECT_EQ(off_loopback(seen, summary), 0) << "RTPS left the machine (" << summary << "first: " << cap.example() << ")";
  EXPECT_GT(seen.count("lo") ? seen.at("lo") : 0, 100) << "the capture saw no DDS traffic at all: " << summary;
}

// The benchmarks that start participants (their own and their children's), as a user runs them: from a shell
// without the suite's DUET_INTERFACE.
TEST(LoopbackOnly, BenchmarksRunByHandSendNoDdsPacketOffTheMachine) {
  Capture cap;
  if (!cap.ok()) GTEST_SKIP() << "a packet socket needs root (CAP_NET_RAW): " << std::strerror(errno);
  if (!std::filesystem::exists(binary_path("bench/duet_bench_components"))) GTEST_SKIP() << "built without the benchmarks";
  const std::string suite_interface = std::getenv("DUET_INTERFACE") ? std::getenv("DUET_INTERFACE") : "";
  ::unsetenv("DUET_INTERFACE");
  const std::vector<std::vector<std::string>> benches = {
      {binary_path("bench/duet_bench_components"), "--set", "arm", "--seconds", "1", "--domain", "204"},
      {binary_path("bench/duet_bench_load"), "--robots", "1", "--backend", "fastdds", "--seconds", "1", "--domain", "205"},
      {binary_path("bench/duet_bench_mujoco"), "--seconds", "0.2", "--rounds", "200", "--domain", "206", "--skip-deployment"}};
  for (const auto& argv : benches) {
    const auto r = run_process(argv, "", 120);
    EXPECT_EQ(r.exit_code, 0) << argv[0] << ": " << r.out << r.err;
  }
  if (!suite_interface.empty()) ::setenv("DUET_INTERFACE", suite_interface.c_str(), 1);
  const auto seen = cap.rtps();
  std::string summary;
  EXPECT_EQ(off_loopback(seen, summary), 0) << "a benchmark's RTPS left the machine (" << summary << "first: " << cap.example() << ")";
  EXPECT_GT(seen.count("lo") ? seen.at("lo") : 0, 100) << "the capture saw no DDS traffic at all: " << summary;
}

}  // namespace
