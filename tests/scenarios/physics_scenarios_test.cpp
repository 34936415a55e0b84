// SPDX-License-Identifier: Apache-2.0
// The physics scenarios end to end (issue #14): duet_mujoco_world plus the components with `driver: mujoco`, the
// planner and its task unchanged, over DDS on each vendor:
//   broom_mujoco_{augmented,prioritized} through `duet demo broom --physics mujoco` (summary.json: both complete,
//   the prioritized law squeezes the broom less — the thesis's claim as a force), kuka_setpoint_mujoco and
//   mobile_pouring_mujoco under `duet launch --until-task-done`;
//   the world killed under a running arm: the arm reports `fault` naming the world, and takes a restarted world back;
//   a bad scene exits 2 naming the file and the element.
// Domains 84-85, 90-97 (98-99: bench_mujoco).
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "duet/mw/participant.hpp"
#include "duet/testing/eventually.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "duet/testing/scratch.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;
using Clock = std::chrono::steady_clock;

double json_number(const std::string& json, const std::string& path_regex) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex(path_regex + "\"\\s*:\\s*([-0-9.eE+]+)"))) return NAN;
  return std::stod(m[1].str());
}

// Per vendor: the broom pair's domains (d, d + 1), kuka_setpoint's, mobile_pouring's.
struct Vendor {
  const char* backend;
  int broom, kuka, mobile;
};
class Physics : public ::testing::TestWithParam<Vendor> {};

TEST_P(Physics, BroomBothLawsCompleteAndThePrioritizedLawSqueezesTheBroomLess) {
  const auto [backend, domain, kuka, mobile] = GetParam();
  const std::string out = ::testing::TempDir() + "/duet_broom_mujoco_" + backend;
  std::filesystem::remove_all(out);
  const auto r = duet::testing::run_process({binary_path("tools/duet/duet"), "demo", "broom", "--physics", "mujoco", "--out", out,
                                             "--domain", std::to_string(domain), "--backend", backend},
                                            "", 240);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::ifstream f(out + "/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string j = ss.str();
  ASSERT_FALSE(j.empty()) << r.out;
  std::printf("%s\n", r.out.c_str());
  EXPECT_EQ(j.find("\"completed\":false"), std::string::npos) << j;
  const std::size_t pri = j.find("\"prioritized\"");
  ASSERT_NE(pri, std::string::npos) << j;
  const double aug_peak = json_number(j.substr(0, pri), "peak_internal_force_N");
  const double pri_peak = json_number(j.substr(pri), "peak_internal_force_N");
  const double aug_rms = json_number(j.substr(0, pri), "rms_internal_force_N");
  const double pri_rms = json_number(j.substr(pri), "rms_internal_force_N");
  ASSERT_TRUE(std::isfinite(aug_peak) && std::isfinite(pri_peak)) << j;
  // The thesis predicts a much smaller internal force with the prioritized law when the tasks compete (wrists held).
  EXPECT_GT(aug_rms, 5 * pri_rms) << j;
  EXPECT_GT(aug_peak, 3 * pri_peak) << j;
  EXPECT_GT(json_number(j.substr(0, pri), "wrench_samples"), 100) << j;
  for (const char* png : {"broom_mujoco_internal_force.png", "broom_mujoco_relative_translation.png"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + png) || std::system("command -v gnuplot >/dev/null") != 0) << png;
}

TEST_P(Physics, KukaSetpointCompletesUnderMuJoCo) {
  const Vendor v = GetParam();
  const auto r = duet::testing::run_process({binary_path("tools/duet/duet"), "launch", source_path("deployments/kuka_setpoint_mujoco.yaml"),
                                             "--all-hosts", "--until-task-done", "--domain", std::to_string(v.kuka), "--backend", v.backend},
                                            "", 120);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 'reach the set-point' done"), std::string::npos) << r.out;
}

TEST_P(Physics, MobilePouringCompletesUnderMuJoCo) {
  const Vendor v = GetParam();
  const auto r = duet::testing::run_process({binary_path("tools/duet/duet"), "launch", source_path("deployments/mobile_pouring_mujoco.yaml"),
                                             "--all-hosts", "--until-task-done", "--domain", std::to_string(v.mobile), "--backend", v.backend},
                                            "", 240);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 'filling the glass' done"), std::string::npos) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Vendors, Physics, ::testing::Values(Vendor{"cyclonedds", 84, 90, 91}, Vendor{"fastdds", 92, 94, 95}),
                         [](const auto& i) { return std::string(i.param.backend); });

std::unique_ptr<ChildProcess> start(const std::string& exe, const std::string& config, int domain) {
  setenv("DUET_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("DUET_DDS", "cyclonedds", 1);
  return std::make_unique<ChildProcess>(std::vector<std::string>{binary_path(exe), source_path(config)});
}

template <typename F>
duet::mw::ComponentHealth wait_health(duet::mw::Subscriber<duet::mw::ComponentHealth>& sub, F&& done, double timeout_s) {
  return duet::testing::wait_for_sample<duet::mw::ComponentHealth>(sub, done, timeout_s);
}

// The kuka_setpoint world and its arm (driver mujoco) as processes on `domain`, watched over DDS; ready when the arm
// reports active.
struct WorldAndArm {
  int domain;
  std::unique_ptr<ChildProcess> world, arm;
  std::unique_ptr<duet::mw::Participant> p;
  std::unique_ptr<duet::mw::Subscriber<duet::mw::ComponentHealth>> health;
  explicit WorldAndArm(int d) : domain(d) {
    start_world();
    arm = start("components/arm/duet_arm", "config/components/kuka_mujoco/arm.yaml", domain);
    duet::mw::ParticipantOptions o;
    o.domain = domain;
    p = duet::mw::Participant::create(o);
    health = std::make_unique<duet::mw::Subscriber<duet::mw::ComponentHealth>>(*p, "duet/kuka/arm/health", duet::mw::command_qos());
  }
  void start_world() {
    world = start("components/mujoco_world/duet_mujoco_world", "config/worlds/kuka_setpoint.yaml", domain);
    ASSERT_TRUE(world->wait_for_output("bus /duet." + std::to_string(domain) + ".world", 30)) << world->output();
  }
  std::string arm_state(const char* want, double timeout_s) {
    return wait_health(*health, [want](const auto& h) { return h.state == want; }, timeout_s).state;
  }
  void stop() {
    arm->send_signal(SIGTERM);
    EXPECT_EQ(arm->wait(10), 0);
    world->send_signal(SIGTERM);
    EXPECT_EQ(world->wait(10), 0) << world->output();
  }
};

TEST(PhysicsFaults, AKilledWorldFaultsTheArmAndARestartedOneIsTakenBack) {
  WorldAndArm w(97);
  duet::mw::Qos sq{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 1, 0, 0};
  duet::mw::Subscriber<duet::mw::KinematicState> state(*w.p, "duet/kuka/arm/state", sq);
  ASSERT_EQ(w.arm_state("active", 60), "active") << w.arm->output() << w.world->output();
  // The arm's state is the world's: the initial configuration of the component file, held by the servo.
  duet::mw::KinematicState s;
  ASSERT_TRUE(state.wait_for_data(5000000000) && state.take(s)) << w.arm->output();
  ASSERT_EQ(s.q.size(), 7u);
  EXPECT_NEAR(s.q[1], 0.5, 0.01);  // config/components/kuka_mujoco/arm.yaml initial_q[1]
  w.world->send_signal(SIGKILL);
  w.world->wait(10);
  const auto f = wait_health(*w.health, [](const auto& h) { return h.state == "fault"; }, 10);
  ASSERT_EQ(f.state, "fault") << w.arm->output();
  EXPECT_NE(f.last_error.find("world world silent"), std::string::npos) << f.last_error;
  std::printf("[ measured ] world killed -> arm health 'fault': %s\n", f.last_error.c_str());
  w.start_world();
  EXPECT_EQ(w.arm_state("active", 30), "active") << w.arm->output() << w.world->output();
  w.stop();
  EXPECT_FALSE(std::filesystem::exists("/dev/shm/duet.97.world")) << "a stopped world removes its segment";
}

// SIGSTOP for 0.5 s (a world process descheduled, a debugger, a VM pause): the arm reports fault while the world is
// silent, and active again once it continues — the world's segment is the same, so the next re-activation takes it.
TEST(PhysicsFaults, AStoppedWorldFaultsTheArmAndItsContinuationIsTakenBack) {
  WorldAndArm w(96);
  ASSERT_EQ(w.arm_state("active", 60), "active") << w.arm->output();
  w.world->send_signal(SIGSTOP);
  const auto f = wait_health(*w.health, [](const auto& h) { return h.state == "fault"; }, 10);
  EXPECT_EQ(f.state, "fault") << w.arm->output();
  EXPECT_NE(f.last_error.find("silent"), std::string::npos) << f.last_error;
  w.world->send_signal(SIGCONT);
  EXPECT_EQ(w.arm_state("active", 30), "active") << w.arm->output();
  w.stop();
}

TEST(PhysicsFaults, ABadSceneOrWorldFileExits2NamingTheFileAndTheElement) {
  const std::string dir = duet::testing::scratch_dir("bad_world").string();
  std::ofstream(dir + "/scene.xml") << "<mujoco>\n  <include file=\"duet_robot.xml\"/>\n  <worldbody>\n    <geom type=\"sphere\" size=\"0.1\" mass=\"-1\"/>\n    <bodyy/>\n  </worldbody>\n</mujoco>\n";
  std::ofstream(dir + "/world.yaml") << "robot_name: kuka\nscene: scene.xml\nplanner: " << source_path("config/planner/kuka_setpoint.yaml")
                                     << "\nsubsystems:\n  - {component: " << source_path("config/components/kuka_mujoco/arm.yaml") << "}\n";
  auto r = duet::testing::run_process({binary_path("components/mujoco_world/duet_mujoco_world"), dir + "/world.yaml"}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/scene.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bodyy"), std::string::npos) << r.err;
  std::ofstream(dir + "/world2.yaml") << "robot_name: kuka\nscene: scene.xml\nplaner: x\n";
  r = duet::testing::run_process({binary_path("components/mujoco_world/duet_mujoco_world"), dir + "/world2.yaml"}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("world2.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planer"), std::string::npos) << r.err;
  // A URDF robot with an element MuJoCo's compiler cannot take is named too: a robot file that does not load.
  std::ofstream(dir + "/arm.yaml") << "instance: arm\nrobot_name: kuka\nrobot: " << dir << "/bad.urdf\n";
  std::ofstream(dir + "/bad.urdf") << "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/></joint></robot>\n";
  std::ofstream(dir + "/world3.yaml") << "robot_name: kuka\nscene: scene.xml\nplanner: " << source_path("config/planner/kuka_setpoint.yaml")
                                      << "\nsubsystems:\n  - {component: arm.yaml}\n";
  r = duet::testing::run_process({binary_path("components/mujoco_world/duet_mujoco_world"), dir + "/world3.yaml"}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.urdf"), std::string::npos) << r.err;
}

}  // namespace
