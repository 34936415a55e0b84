// SPDX-License-Identifier: Apache-2.0
// The real drivers end to end (issue #13), each against its device emulator as a separate process over the
// real transport — FRI over UDP, the Kobuki protocol over a pseudo-terminal, NatNet over UDP:
//   kuka_setpoint_fri and mobile_pouring_real_drivers complete under `duet launch`;
//   each emulator killed mid-task: its component reports `fault` (within 3 of its cycles for FRI, at once for a
//   vanished serial device), the planner zeroes every command to it, and the task resumes and completes when the
//   emulator is back.
// Domains 157-162. The deployments' fixed ports and device link are a ctest RESOURCE_LOCK.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "duet/dev/udp_socket.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/eventually.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;
using Clock = std::chrono::steady_clock;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::unique_ptr<ChildProcess> start(const std::string& exe, const std::string& config, int domain, const char* backend = "cyclonedds") {
  setenv("DUET_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("DUET_DDS", backend, 1);
  return std::make_unique<ChildProcess>(std::vector<std::string>{binary_path(exe), source_path(config)});
}

std::unique_ptr<ChildProcess> launch(const std::string& deployment, int domain, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {binary_path("tools/duet/duet"), "launch", source_path(deployment), "--until-task-done",
                                   "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  if (extra.empty()) argv.push_back("--all-hosts");
  return std::make_unique<ChildProcess>(argv);
}

/// Waits for a health sample of `topic` satisfying `done`; returns it (state empty on timeout).
template <typename F>
duet::mw::ComponentHealth wait_health(duet::mw::Subscriber<duet::mw::ComponentHealth>& sub, F&& done, double timeout_s) {
  return duet::testing::wait_for_sample<duet::mw::ComponentHealth>(sub, done, timeout_s);
}

/// Waits until a command stamped at or after `since_ns` with every rate zero arrives; true when one did.
bool wait_zero_command(duet::mw::Subscriber<duet::mw::JointVelocityCommand>& sub, std::int64_t since_ns, double timeout_s) {
  duet::mw::JointVelocityCommand c;
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end)
    while (sub.wait_for_data(20000000) && sub.take(c)) {
      bool zero = !c.qdot.empty() && c.header.stamp_ns >= since_ns;
      for (double v : c.qdot) zero = zero && v == 0.0;
      if (zero) return true;
    }
  return false;
}

TEST(KukaSetpointFri, CompletesWithTheArmOnFriAgainstTheKrcEmulator) {
  auto l = launch("deployments/kuka_setpoint_fri.yaml", 157);
  const int rc = l->wait(180);
  EXPECT_EQ(rc, 0) << l->output();
  EXPECT_NE(l->output().find("phase 'reach the set-point' done"), std::string::npos) << l->output();
  EXPECT_NE(l->output().find("state CMD"), std::string::npos) << "the KRC reached command mode: " << l->output();
}

TEST(KukaSetpointFri, AKilledKrcFaultsTheArmTheCommandsGoToZeroAndTheTaskResumes) {
  const int domain = 158;
  auto krc = start("components/emulators/duet_fri_emulator", "config/emulators/krc_lwr4.yaml", domain);
  auto arm = start("components/arm/duet_arm", "config/components/kuka_arm_fri.yaml", domain);
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::ComponentHealth> health(*p, "duet/kuka/arm/health", duet::mw::command_qos());
  duet::mw::Subscriber<duet::mw::JointVelocityCommand> commands(*p, "duet/kuka/arm/command", duet::mw::command_reader_qos());
  // Active in command mode (the driver reports degraded while the KRC is still in monitor mode).
  ASSERT_EQ(wait_health(health, [](const auto& h) { return h.state == "active"; }, 60).state, "active") << arm->output() << krc->output();
  auto planner = start("components/planner/duet_planner", "config/planner/kuka_setpoint.yaml", domain, "fastdds");
  ASSERT_TRUE(planner->wait_for_output("phase 1/1", 60)) << planner->output();
  // Junk on the driver's port (a short datagram, a command-sized one, a measurement with the command's id) is
  // refused, counted on the health topic, and moves nothing.
  {
    duet::dev::UdpSocket junk(duet::dev::Endpoint::parse("127.0.0.1", 0, "junk"));
    const auto to = duet::dev::Endpoint::parse("127.0.0.1", 49938, "arm");
    std::vector<std::uint8_t> a(10, 0xAB), b(376, 0), c(916, 0);
    c[4] = 916 & 0xff, c[5] = 916 >> 8, c[6] = 0x05, c[7] = 0x10;
    for (const auto* d : {&a, &b, &c}) junk.send(d->data(), d->size(), to);
    EXPECT_GE(wait_health(health, [](const auto& h) { return h.device_rejected >= 3; }, 10).device_rejected, 3u) << arm->output();
  }
  const std::int64_t killed = wall_ns();
  krc->send_signal(SIGKILL);
  const duet::mw::ComponentHealth f = wait_health(health, [](const auto& h) { return h.state == "fault"; }, 10);
  ASSERT_EQ(f.state, "fault") << arm->output();
  // The driver's own measure of the silence when it gave up: its 3-cycle limit (6 ms at 500 Hz) plus at most the
  // cycle that found it.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(f.last_error, m, std::regex("no FRI measurement for ([0-9.]+) ms \\(limit ([0-9.]+) ms\\)"))) << f.last_error;
  EXPECT_DOUBLE_EQ(std::stod(m[2].str()), 6.0);
  EXPECT_LE(std::stod(m[1].str()), 6.0 + 2.0 * 2 + 1.0) << f.last_error;
  std::printf("[ measured ] KRC killed -> arm health 'fault' on the wire after %.1f ms (%s)\n",
              static_cast<double>(f.header.stamp_ns - killed) * 1e-6, f.last_error.c_str());
  EXPECT_TRUE(wait_zero_command(commands, killed, 10)) << planner->output();
  krc = start("components/emulators/duet_fri_emulator", "config/emulators/krc_lwr4.yaml", domain);
  EXPECT_EQ(wait_health(health, [](const auto& h) { return h.state == "active"; }, 30).state, "active") << arm->output();
  EXPECT_EQ(planner->wait(120), 0) << planner->output();
  EXPECT_NE(planner->output().find("phase 'reach the set-point' done"), std::string::npos) << planner->output();
}

TEST(MobilePouringRealDrivers, CompletesWithTheBaseOnKobukiAndThePersonOnNatNet) {
  auto l = launch("deployments/mobile_pouring_real_drivers.yaml", 159);
  const int rc = l->wait(300);
  EXPECT_EQ(rc, 0) << l->output();
  EXPECT_NE(l->output().find("task done"), std::string::npos) << l->output();
}

TEST(MobilePouringRealDrivers, KilledEmulatorsFaultTheirComponentsAndTheTaskResumes) {
  const int domain = 160;
  auto kobuki = start("components/emulators/duet_kobuki_emulator", "config/emulators/kobuki.yaml", domain);
  auto motive = start("components/emulators/duet_natnet_emulator", "config/emulators/motive_person.yaml", domain);
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::ComponentHealth> base_health(*p, "duet/chapter4/base/health", duet::mw::command_qos());
  duet::mw::Subscriber<duet::mw::ComponentHealth> human_health(*p, "duet/chapter4/human/health", duet::mw::command_qos());
  duet::mw::Subscriber<duet::mw::JointVelocityCommand> base_commands(*p, "duet/chapter4/base/command", duet::mw::command_reader_qos());
  // The robot's host only: the emulators are this test's processes (launch waits for their health on the wire).
  auto l = launch("deployments/mobile_pouring_real_drivers.yaml", domain, {"--host", "robot"});
  ASSERT_TRUE(l->wait_for_output("phase 1/", 120)) << l->output();
  // Motive stops streaming (in the reaching phase, which follows the person's hand): the person goes stale and the human component reports the fault.
  const std::int64_t stopped = wall_ns();
  motive->send_signal(SIGKILL);
  const duet::mw::ComponentHealth hf = wait_health(human_health, [](const auto& h) { return h.state == "fault"; }, 10);
  ASSERT_EQ(hf.state, "fault") << l->output();
  EXPECT_NE(hf.last_error.find("no NatNet frame for"), std::string::npos) << hf.last_error;
  std::printf("[ measured ] Motive killed -> human health 'fault' after %.1f ms (%s)\n",
              static_cast<double>(hf.header.stamp_ns - stopped) * 1e-6, hf.last_error.c_str());
  EXPECT_TRUE(wait_zero_command(base_commands, stopped, 10)) << "the reaching phase needs the hand: " << l->output();
  motive = start("components/emulators/duet_natnet_emulator", "config/emulators/motive_person.yaml", domain);
  EXPECT_EQ(wait_health(human_health, [](const auto& h) { return h.state == "active"; }, 30).state, "active") << l->output();
  // The Kobuki disappears: the serial device is gone at once.
  const std::int64_t killed = wall_ns();
  kobuki->send_signal(SIGKILL);
  const duet::mw::ComponentHealth bf = wait_health(base_health, [](const auto& h) { return h.state == "fault"; }, 10);
  ASSERT_EQ(bf.state, "fault") << l->output();
  std::printf("[ measured ] Kobuki killed -> base health 'fault' after %.1f ms (%s)\n",
              static_cast<double>(bf.header.stamp_ns - killed) * 1e-6, bf.last_error.c_str());
  EXPECT_LT(bf.header.stamp_ns - killed, 3 * 2000000 + 200000000) << "3 cycles at 500 Hz, with scheduling slack";
  EXPECT_TRUE(wait_zero_command(base_commands, killed, 10)) << l->output();
  kobuki = start("components/emulators/duet_kobuki_emulator", "config/emulators/kobuki.yaml", domain);
  EXPECT_EQ(wait_health(base_health, [](const auto& h) { return h.state == "active"; }, 30).state, "active") << l->output();
  EXPECT_EQ(l->wait(300), 0) << l->output();
  EXPECT_NE(l->output().find("task done"), std::string::npos) << l->output();
}

}  // namespace

// The hostile pass: the Kobuki emulator replaced an existing regular file named by its `link:` with its symlink
// and removed it on exit. It refuses such a path and leaves the file as it was.
namespace {
TEST(KobukiEmulator, RefusesALinkPathThatIsARegularFileAndLeavesItAlone) {
  const std::string dir = ::testing::TempDir() + "duet_kobuki_link_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string precious = dir + "/precious.txt";
  std::ofstream(precious) << "keep me\n";
  const std::string config = dir + "/kobuki.yaml";
  std::ofstream(config) << "instance: kobuki\nrobot_name: r\nlink: " << precious << "\n";
  const auto r = duet::testing::run_process({binary_path("components/emulators/duet_kobuki_emulator"), config}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("exists and is not a symbolic link"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::is_symlink(precious));
  std::ifstream in(precious);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), "keep me\n");
  std::filesystem::remove_all(dir);
}
}  // namespace
