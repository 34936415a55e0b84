// SPDX-License-Identifier: Apache-2.0
// The `duet_arm` executable as deployed: real process, real DDS, both vendors. The test plays the planner:
// it subscribes to the state, checks x_i / J_i against libs/kinematics for the reported q, commands the arm,
// and exercises the edge-safety cases. Domains 190-194, 199, 144 and 153 (the frames).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <tuple>

#include "duet/dq/decompositional.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace duet {
namespace {

using duet::testing::ChildProcess;
using duet::testing::compare_matrices;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct ArmUnderTest {
  std::string dir, config;
  std::unique_ptr<ChildProcess> proc;
  std::unique_ptr<mw::Participant> p;
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Subscriber<mw::ComponentHealth>> health;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> cmd;
  std::string instance;

  ArmUnderTest(const std::string& name, const std::string& robot_file, const std::string& component_backend,
               const std::string& test_backend, int domain, const std::string& extra = "") {
    instance = "arm_" + name;
    dir = (std::filesystem::temp_directory_path() / ("duet_arm_" + std::to_string(getpid()) + "_" + name)).string();
    std::filesystem::create_directories(dir);
    config = dir + "/arm.yaml";
    std::ofstream(config) << "instance: " << instance << "\nrobot_name: testbot\nrobot: "
                          << duet::testing::source_path("config/robots/" + robot_file)
                          << "\nrate_hz: 500\ncommand_timeout_s: 0.1\ndds: {backend: " << component_backend
                          << ", domain: " << domain << ", interface: lo}\n"
                          << extra;
    mw::ParticipantOptions o;
    o.backend = mw::parse_backend(test_backend);
    o.domain = domain;
    o.interface = "lo";
    p = mw::Participant::create(o);
    const std::string base = "duet/testbot/" + instance + "/";
    state = std::make_unique<mw::Subscriber<mw::KinematicState>>(*p, base + "state", mw::state_qos(2000000));
    health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(*p, base + "health", mw::command_qos());
    cmd = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*p, base + "command", mw::command_qos());
    proc = std::make_unique<ChildProcess>(std::vector<std::string>{duet::testing::binary_path("components/arm/duet_arm"), config});
  }
  ~ArmUnderTest() {
    proc->send_signal(SIGTERM);
    proc->wait(10);
    std::filesystem::remove_all(dir);
  }
  // The newest state, waiting up to 20 s for one.
  mw::KinematicState latest() {
    mw::KinematicState s;
    for (int i = 0; i < 200; ++i) {
      if (state->wait_for_data(100000000) && state->take_latest(s)) return s;
    }
    ADD_FAILURE() << "no state from " << instance << "\n" << proc->output();
    return s;
  }
  mw::ComponentHealth latest_health() {
    mw::ComponentHealth h;
    for (int i = 0; i < 100; ++i)
      if (health->wait_for_data(100000000) && health->take_latest(h)) return h;
    ADD_FAILURE() << "no health";
    return h;
  }
  void send(std::vector<double> qdot, std::int64_t valid_for_ns, std::uint64_t seq, const std::string& target = "") {
    mw::JointVelocityCommand c;
    // A commander numbers its commands upwards; the arm ignores one not newer than the last it accepted
    // (reordering, duplication). The tests' own numbering restarts per phase, so it is kept increasing here.
    c.header.seq = last_seq_ = std::max(seq, last_seq_ + 1);
    c.header.stamp_ns = wall_ns();
    c.target = target.empty() ? instance : target;
    c.qdot = std::move(qdot);
    c.valid_until_ns = wall_ns() + valid_for_ns;
    cmd->publish(c);
  }
  // Matched on our side is not enough: the component's reader may not know our writer yet, and a volatile
  // reader drops what is written before it does. Send zero commands until its health counts one as accepted.
  std::uint64_t last_seq_{0};
  bool wait_command_match() {
    for (int i = 0; i < 400 && cmd->status().matched_readers < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    const std::size_t n = state_dof();
    for (int i = 0; i < 100; ++i) {
      for (int k = 0; k < 5; ++k) {
        send(std::vector<double>(n, 0.0), 100000000, 1000000 + static_cast<std::uint64_t>(i));
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
      }
      if (latest_health().commands_accepted > 0) return true;
    }
    return false;
  }
  std::size_t state_dof() { return latest().q.size(); }
};

void expect_state_matches_library(const mw::KinematicState& s, const kin::SerialChain& chain) {
  const int n = chain.dof();
  ASSERT_EQ(static_cast<int>(s.q.size()), n);
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), n);
  dq::DualQuaternion x;
  Jacobian8 J;
  chain.fkm_and_jacobian(q, x, J);
  EXPECT_TRUE(duet::testing::compare_dq(s.pose.to_dq(), x, 1e-15));
  ASSERT_EQ(s.jacobian.size(), static_cast<std::size_t>(8 * n));
  Eigen::Matrix<double, 8, Eigen::Dynamic> Jw(8, n);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < n; ++c) Jw(r, c) = s.jacobian[static_cast<std::size_t>(r * n + c)];
  EXPECT_TRUE(compare_matrices(Jw, J, 0.0));
  EXPECT_EQ(s.joint_names, chain.joint_names());
}

struct SwapCase {
  std::string name, robot, component_backend, test_backend;
  int domain;
};

class ArmSwap : public ::testing::TestWithParam<SwapCase> {};

TEST_P(ArmSwap, SameExecutablePublishesTheConfiguredModelAndExecutesCommands) {
  const SwapCase& c = GetParam();
  const kin::SerialChain chain = kin::load_robot(duet::testing::source_path("config/robots/" + c.robot));
  ArmUnderTest arm(c.name, c.robot, c.component_backend, c.test_backend, c.domain);
  mw::KinematicState s0 = arm.latest();
  expect_state_matches_library(s0, chain);
  ASSERT_TRUE(arm.wait_command_match());
  // Move joint 0 at 0.3 rad/s for ~0.5 s (commands at 50 Hz, each valid 100 ms).
  std::vector<double> v(static_cast<std::size_t>(chain.dof()), 0.0);
  v[0] = 0.3;
  const auto t_first = std::chrono::steady_clock::now();
  for (int i = 0; i < 25; ++i) {
    arm.send(v, 100000000, static_cast<std::uint64_t>(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
  }
  // On a busy machine the sending stretches: bound the motion by the window the commands really covered.
  const double window = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_first).count();
  // No more commands: the arm stops by itself within the timeout.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // > command_timeout_s: lets the timeout act
  const mw::KinematicState s1 = arm.latest();
  expect_state_matches_library(s1, chain);
  const double moved = s1.q[0] - s0.q[0];
  EXPECT_GT(moved, 0.3 * (window - 0.02) * 0.6) << "moved " << moved << " in " << window << " s";
  EXPECT_LT(moved, 0.3 * (window + 0.1) + 0.01) << "moved " << moved << " in " << window << " s";
  for (std::size_t i = 1; i < s1.q.size(); ++i) EXPECT_NEAR(s1.q[i], s0.q[i], 1e-12);
  const mw::KinematicState s2 = arm.latest();
  EXPECT_NEAR(s2.q[0], s1.q[0], 1e-12) << "kept moving without commands";
  EXPECT_GT(s2.header.seq, s1.header.seq);
}

INSTANTIATE_TEST_SUITE_P(
    DeployTimeSwap, ArmSwap,
    ::testing::Values(SwapCase{"lwr4_fast_to_cyc", "kuka_lwr4.yaml", "fastdds", "cyclonedds", 190},
                      SwapCase{"hoap3_cyc_to_fast", "hoap3_left_arm.yaml", "cyclonedds", "fastdds", 191},
                      SwapCase{"lwr4urdf_cyc", "kuka_lwr4_urdf.yaml", "cyclonedds", "cyclonedds", 192},
                      SwapCase{"torso_fast", "torso_2dof.yaml", "fastdds", "fastdds", 193}),
    [](const auto& p) { return p.param.name; });

TEST(ArmSafety, BadCommandsAreRejectedCountedAndTheArmHoldsStill) {
  const kin::SerialChain chain = kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  ArmUnderTest arm("safety", "kuka_lwr4.yaml", "cyclonedds", "fastdds", 194);
  const mw::KinematicState s0 = arm.latest();
  ASSERT_TRUE(arm.wait_command_match());
  const std::vector<double> ok(7, 0.2);
  std::vector<double> nan(7, 0.2), fast(7, 0.2);
  nan[3] = std::nan("");
  fast[1] = 5.0;  // limit 1.92 rad/s
  struct Bad {
    std::vector<double> v;
    std::int64_t valid_for;
    std::string target;
    std::string reason;
  };
  const std::vector<Bad> bad = {{ok, -1000000, "", "past its validity deadline"},
                                {std::vector<double>(6, 0.2), 100000000, "", "qdot has 6 entries, expected 7"},
                                {nan, 100000000, "", "not finite"},
                                {fast, 100000000, "", "beyond velocity limits"},
                                {ok, 100000000, "arm_other", "for another subsystem"}};
  std::uint64_t seq = 100;
  std::uint64_t rejected = arm.latest_health().commands_rejected;
  for (const Bad& b : bad) {
    for (int i = 0; i < 10; ++i) {
      arm.send(b.v, b.valid_for, seq++, b.target);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Health reports the rejections with the reason, and the arm did not move.
    mw::ComponentHealth h;
    for (int i = 0; i < 40; ++i) {
      h = arm.latest_health();
      if (h.commands_rejected >= rejected + 10 && h.last_error.find(b.reason) != std::string::npos) break;
    }
    EXPECT_GE(h.commands_rejected, rejected + 10) << b.reason;
    EXPECT_NE(h.last_error.find(b.reason), std::string::npos) << h.last_error;
    rejected = h.commands_rejected;
    const mw::KinematicState s = arm.latest();
    for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(s.q[i], s0.q[i], 1e-12) << b.reason;
  }
  EXPECT_TRUE(arm.proc->wait_for_output("holding still", 10)) << arm.proc->output();
}

// The driver contract (rt::DriverStatus): the sim driver faults 4 s after activation for 1 s. The arm says `fault`
// on its health topic in the cycle that finds it (within 3 of its cycles of its last state), publishes no state
// and refuses commands while in fault, does not move, and is active again — states, commands — once the
// re-activation (one second after the fault) succeeds. Domain 144.
TEST(ArmFault, AFaultIsReportedAtOnceCommandsAreRefusedAndReactivationRecovers) {
  ArmUnderTest arm("fault", "kuka_lwr4.yaml", "cyclonedds", "cyclonedds", 144, "sim: {fault_at_s: 4.0, fault_for_s: 1.0}\n");
  ASSERT_TRUE(arm.wait_command_match());
  const std::vector<double> move(7, 0.1);
  mw::KinematicState last_before, s;
  mw::ComponentHealth h;
  std::uint64_t seq = 5000;
  // Command motion and watch until the health says fault.
  bool fault = false;
  for (int i = 0; i < 600 && !fault; ++i) {
    arm.send(move, 100000000, seq++);
    while (arm.state->take(s)) last_before = s;
    while (arm.health->take(h))
      if (h.state == "fault") fault = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fault) << arm.proc->output();
  EXPECT_NE(h.last_error.find("simulated fault"), std::string::npos) << h.last_error;
  EXPECT_LE(h.header.stamp_ns - last_before.header.stamp_ns, 3 * 2000000 + 1000000) << "3 cycles at 500 Hz";
  const std::uint64_t rejected_at_fault = h.commands_rejected;
  // In fault: commands refused (counted), no state; then recovery.
  std::size_t states_in_fault = 0;
  bool recovered = false;
  mw::KinematicState first_after;
  for (int i = 0; i < 300 && !recovered; ++i) {
    arm.send(move, 100000000, seq++);
    while (arm.health->take(h))
      if (h.state == "active") recovered = true;
    while (arm.state->take(s)) {
      if (!recovered) ++states_in_fault;
      else if (first_after.q.empty()) first_after = s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(recovered) << arm.proc->output();
  EXPECT_LE(states_in_fault, 1u) << "no state is published while in fault (one may be in flight)";
  EXPECT_GT(h.commands_rejected, rejected_at_fault + 20) << "commands sent in fault are refused and counted";
  EXPECT_TRUE(arm.proc->wait_for_output("fault: simulated fault", 5)) << arm.proc->output();
  EXPECT_TRUE(arm.proc->wait_for_output("driver ok: active", 5)) << arm.proc->output();
  // It did not move in fault (from where it stopped) and moves again afterwards.
  first_after = arm.latest();
  for (std::size_t j = 0; j < 7; ++j) EXPECT_NEAR(first_after.q[j], last_before.q[j], 0.1 * 0.05 + 1e-9) << j;
  for (int i = 0; i < 50; ++i) {
    arm.send(move, 100000000, seq++);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const mw::KinematicState moved = arm.latest();
  EXPECT_GT(moved.q[0], first_after.q[0] + 0.02) << "commands are executed again";
}

// Issue #11, class 5: at the slowest rate (1 Hz) a SIGTERM during the loop's sleep stops the component at once,
// not at the next cycle. Domain 199.
TEST(ArmSignals, StopWithinAFractionOfThePeriodAtTheSlowestRate) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_arm_sig_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/arm.yaml") << "instance: slow\nrobot_name: r\nrobot: "
                                   << duet::testing::source_path("config/robots/kuka_lwr4.yaml")
                                   << "\nrate_hz: 1\ndds: {backend: cyclonedds, domain: 199, interface: lo}\n";
  duet::testing::ChildProcess p({duet::testing::binary_path("components/arm/duet_arm"), dir + "/arm.yaml"});
  ASSERT_TRUE(p.wait_for_output("active", 20)) << p.output();
  p.send_signal(SIGTERM);
  // The loop sleeps up to 1 s here; the stop must come well before that.
  EXPECT_EQ(p.wait(0.5), 0) << p.output();
  std::filesystem::remove_all(dir);
}

// `realtime:` (issue #24): the process puts itself — and every thread it starts afterwards, DDS's included — under
// the policy its file names, read back from /proc; a setting the system refuses is one warning and the arm runs.
std::vector<std::pair<int, int>> thread_policies(int pid) {  // (policy, rt_priority) of every thread, from /proc
  std::vector<std::pair<int, int>> out;
  for (const auto& t : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream f(t.path() / "stat");
    std::string line;
    std::getline(f, line);
    std::istringstream rest(line.substr(line.rfind(')') + 2));  // after "pid (comm) "
    std::vector<std::string> fields{std::istream_iterator<std::string>(rest), {}};
    if (fields.size() > 38) out.emplace_back(std::stoi(fields[38]), std::stoi(fields[37]));  // stat fields 41 and 40
  }
  return out;
}

TEST(ArmRealtime, TheProcessAndItsDdsThreadsRunUnderTheConfiguredPolicy) {
  if (geteuid() != 0) GTEST_SKIP() << "SCHED_FIFO needs root here";
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_arm_rt_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/arm.yaml") << "instance: rt\nrobot_name: r\nrobot: " << duet::testing::source_path("config/robots/kuka_lwr4.yaml")
                                   << "\nrate_hz: 100\ndds: {backend: fastdds, domain: 194, interface: lo}\n"
                                   << "realtime: {policy: fifo, priority: 20, lock_memory: true, prefault_stack_kb: 256}\n";
  duet::testing::ChildProcess p({duet::testing::binary_path("components/arm/duet_arm"), dir + "/arm.yaml"});
  ASSERT_TRUE(p.wait_for_output("active", 20)) << p.output();
  EXPECT_NE(p.output().find("realtime: SCHED_FIFO priority 20, 256 kB stack pre-faulted, memory locked"), std::string::npos)
      << p.output();
  const auto threads = thread_policies(p.pid());
  ASSERT_GT(threads.size(), 2u) << "the DDS participant's threads";
  for (const auto& [policy, prio] : threads) {
    EXPECT_EQ(policy, 1) << "SCHED_FIFO";
    EXPECT_EQ(prio, 20);
  }
  std::ifstream status("/proc/" + std::to_string(p.pid()) + "/status");
  std::string line, locked;
  while (std::getline(status, line))
    if (line.rfind("VmLck:", 0) == 0) locked = line;
  EXPECT_EQ(locked.find(" 0 kB"), std::string::npos) << locked;
  p.send_signal(SIGTERM);
  EXPECT_EQ(p.wait(10), 0) << p.output();
  std::filesystem::remove_all(dir);
}

TEST(ArmRealtime, ARefusedSettingIsOneWarningNamingItAndTheArmRuns) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_arm_rt2_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/arm.yaml") << "instance: rt2\nrobot_name: r\nrobot: " << duet::testing::source_path("config/robots/kuka_lwr4.yaml")
                                   << "\nrate_hz: 100\ndds: {backend: cyclonedds, domain: 194, interface: lo}\nrealtime: {cpus: [1000]}\n";
  duet::testing::ChildProcess p({duet::testing::binary_path("components/arm/duet_arm"), dir + "/arm.yaml"});
  ASSERT_TRUE(p.wait_for_output("active", 20)) << p.output();
  EXPECT_NE(p.output().find("realtime.cpus: [1000] refused"), std::string::npos) << p.output();
  p.send_signal(SIGTERM);
  EXPECT_EQ(p.wait(10), 0) << p.output();
  std::filesystem::remove_all(dir);
}

// The frames a component file names travel in every state, computed from the state's own q: the elbow (the link of
// joint a3) and a point 5 cm along y in the link of a4, against the library's forward kinematics. Domain 153.
TEST(ArmFrames, TheFramesOfTheFileArriveInEveryStateWithTheLibrarysValues) {
  ArmUnderTest arm("frames", "kuka_lwr4.yaml", "cyclonedds", "fastdds", 153,
                   "frames: [{name: elbow, joint: a3}, {name: forearm_side, joint: a4, point: [0, 0.05, 0]}]\n");
  const kin::SerialChain chain = kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  const mw::KinematicState s = arm.latest();
  ASSERT_EQ(s.frames.size(), 2u) << arm.proc->output();
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), 7);
  const dq::DualQuaternion at = dq::from_translation(Vector3d(0, 0.05, 0));
  const std::vector<std::tuple<std::string, dq::DualQuaternion, Jacobian8>> expected = {
      {"elbow", chain.fkm(q, 4), chain.pose_jacobian(q, 4)},
      {"forearm_side", chain.fkm(q, 5) * at, dq::hminus8(at) * chain.pose_jacobian(q, 5)}};
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& [name, x, J] = expected[k];
    EXPECT_EQ(s.frames[k].name, name);
    EXPECT_TRUE(duet::testing::compare_dq(s.frames[k].pose.to_dq(), x, 1e-15)) << name;
    ASSERT_EQ(s.frames[k].jacobian.size(), 56u) << name;
    Eigen::Matrix<double, 8, Eigen::Dynamic> Jw(8, 7);
    for (int r = 0; r < 8; ++r)
      for (int c = 0; c < 7; ++c) Jw(r, c) = s.frames[k].jacobian[static_cast<std::size_t>(r * 7 + c)];
    EXPECT_TRUE(compare_matrices(Jw, J, 1e-15)) << name;
  }
  // The elbow of the LWR lies 0.31 + 0.4 m from the base along the arm: its distance from the base's first joint.
  EXPECT_NEAR((dq::translation(s.frames[0].pose.to_dq()).vec3() - Vector3d(0, 0, 0.31)).norm(), 0.4, 1e-12);
}

TEST(ArmConfig, BadConfigurationNamesTheFieldPath) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_arm_cfg_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  const std::string lwr = duet::testing::source_path("config/robots/kuka_lwr4.yaml");
  struct Case {
    std::string yaml, expected;
  };
  const std::vector<Case> cases = {
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrate_hzz: 100\n", "arm.yaml:4:1: rate_hzz: unknown key"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\ninitial_q: [0, 0]\n", "initial_q: has 2 entries, expected 7"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\ninitial_q: [0, 9, 0, 0, 0, 0, 0]\n", "initial_q[1]: 9 is outside"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\ndriver: kuka_fri\n", "driver: unknown driver 'kuka_fri' (known: fri, mujoco, sim)"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nsim: {latency_s: -1}\n", "sim.latency_s: -1"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\ndds: {backend: opendds}\n", "'opendds'"},
      {"instance: a\nrobot_name: r\nrobot: nothere.yaml\n", "nothere.yaml: cannot open"},
      {"robot_name: r\nrobot: " + lwr + "\n", "instance: missing"},
      // Issue #11, class 5: rates outside the documented range, 0 included (it used to mean 1000).
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrate_hz: 0\n", "rate_hz: 0, expected 1 <= rate_hz <= 10000 Hz"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrate_hz: 1e-6\n", "rate_hz: 1e-06, expected 1 <= rate_hz"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrate_hz: 1e-9\n", "rate_hz: 1e-09, expected 1 <= rate_hz"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrate_hz: 20000\n", "rate_hz: 20000, expected 1 <= rate_hz <= 10000"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nsim: {noise_std: 1e308}\n", "sim.noise_std: 1e+308, expected 0..0.1 rad"},
      // Issue #11, class 9: a directory as the robot file; a broken URDF gives one line with urdfdom's reason.
      {"instance: a\nrobot_name: r\nrobot: " + dir + "\n", dir + ": is a directory, expected a YAML file"},
      {"instance: a\nrobot_name: r\nrobot: " + dir + "/bad_urdf.yaml\n", "not a valid URDF (urdfdom: "},
      {"instance: arm left\nrobot_name: r\nrobot: " + lwr + "\n", "instance: 'arm left', expected a name for topics"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrealtime: {policy: turbo}\n", "realtime.policy: 'turbo', expected other, fifo or rr"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrealtime: {policy: fifo, priority: 120}\n", "realtime.priority: 120, expected 1..99"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrealtime: {cpus: [-1]}\n", "realtime.cpus[0]: -1"},
      // Extra frames (KinematicState.frames) name a joint of the robot, once each, with a 3-vector point.
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nframes: [{name: elbow, joint: zz}]\n",
       "frames[0].joint: 'zz' is not a joint of " + lwr + " (a1, a2, e1, a3, a4, a5, a6)"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nframes: [{name: e, joint: a3}, {name: e, joint: a4}]\n",
       "frames[1].name: 'e' is also frames[0]'s"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nframes: [{name: e, joint: a3, point: [0, 1]}]\n",
       "frames[0].point: 2 numbers, expected [x, y, z] in metres"},
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nframes: [{name: e, joint: a3, point: [0, 1e9, 0]}]\n",
       "frames[0].point[1]: 1000000000, expected a finite offset within 10 m"},
      // A refused setting that the file requires: the process does not start.
      {"instance: a\nrobot_name: r\nrobot: " + lwr + "\nrealtime: {cpus: [1000], required: true}\n",
       "realtime.cpus: [1000] refused"},
  };
  std::ofstream(dir + "/bad_urdf.yaml") << "name: b\nurdf: {file: bad.urdf, base_link: a, tip_link: b}\n";
  std::ofstream(dir + "/bad.urdf") << "<robot name=\"b\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/></joint></robot>\n";
  for (const Case& c : cases) {
    std::ofstream(dir + "/arm.yaml") << c.yaml;
    const auto r = duet::testing::run_process({duet::testing::binary_path("components/arm/duet_arm"), dir + "/arm.yaml"});
    EXPECT_EQ(r.exit_code, 2) << c.expected << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line, Duet's: " << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace duet
