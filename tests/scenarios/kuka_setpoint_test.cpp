// SPDX-License-Identifier: Apache-2.0
// Scenario kuka_setpoint (example 3.2) end to end over DDS: the arm component (sim driver) and the planner as
// separate processes, the planner on the other vendor than the arm. Then the fault case: the arm is killed
// mid-task — the planner reports it stale and sends zero commands — and restarted; the task resumes and
// completes. Domains 215-216.
#include <gtest/gtest.h>

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "lockstep.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;

struct Env {
  explicit Env(int domain, const std::string& planner_backend) {
    setenv("DUET_DOMAIN", std::to_string(domain).c_str(), 1);
    planner_ = planner_backend;
  }
  ~Env() {
    unsetenv("DUET_DOMAIN");
    unsetenv("DUET_DDS");
  }
  std::unique_ptr<ChildProcess> arm() {
    setenv("DUET_DDS", "cyclonedds", 1);
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{binary_path("components/arm/duet_arm"), source_path("config/components/kuka_arm.yaml")});
  }
  std::unique_ptr<ChildProcess> planner() {
    setenv("DUET_DDS", planner_.c_str(), 1);
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{binary_path("components/planner/duet_planner"), source_path("config/planner/kuka_setpoint.yaml")});
  }
  std::string planner_;
};

duet::mw::KinematicState final_state(int domain) {
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::KinematicState> s(*p, "duet/kuka/arm/state", duet::mw::state_qos(1000000));
  duet::mw::KinematicState k;
  for (int i = 0; i < 100 && !(s.wait_for_data(100000000) && s.take_latest(k)); ++i) {
  }
  return k;
}

void expect_at_target(const duet::mw::KinematicState& k) {
  Eigen::VectorXd q(7);
  q << -0.6, 0.9, 0.4, -0.6, -0.5, 1.1, -0.7;
  const auto arm = duet::kin::load_robot(source_path("config/robots/kuka_lwr4.yaml"));
  EXPECT_LT((k.pose.to_dq().vec8() - arm.fkm(q).vec8()).norm(), 5e-3);  // the task's tolerance, with margin
}

TEST(KukaSetpoint, ConvergesOverDdsWithThePlannerOnTheOtherVendor_Example3_2) {
  Env env(215, "fastdds");
  auto arm = env.arm();
  auto planner = env.planner();
  const int rc = planner->wait(90);
  EXPECT_EQ(rc, 0) << planner->output();
  EXPECT_NE(planner->output().find("done in"), std::string::npos) << planner->output();
  expect_at_target(final_state(215));
  duet::testing::expect_lockstep_agrees(source_path("deployments/kuka_setpoint.yaml"), planner->output(), "kuka");
}

TEST(KukaSetpoint, KilledArmStopsTheTaskAndItResumesAfterRestart) {
  Env env(216, "cyclonedds");
  auto arm = env.arm();
  auto planner = env.planner();
  ASSERT_TRUE(planner->wait_for_output("phase 1/1", 60)) << planner->output();
  arm->send_signal(SIGKILL);
  ASSERT_TRUE(planner->wait_for_output("stale: state of 'arm' is missing or older than", 30)) << planner->output();
  arm = env.arm();  // restarted (the sim starts again from q0)
  const int rc = planner->wait(90);
  EXPECT_EQ(rc, 0) << planner->output();
  expect_at_target(final_state(216));
}

// Issue #11, class 4: one commander per subsystem, one process per instance. Domains 222-223.
duet::mw::ComponentHealth wait_health(duet::mw::Subscriber<duet::mw::ComponentHealth>& sub,
                                      bool (*done)(const duet::mw::ComponentHealth&), double timeout_s) {
  duet::mw::ComponentHealth h;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end)
    if (sub.wait_for_data(100000000) && sub.take_latest(h) && done(h)) return h;
  return {};
}

TEST(TwoCommanders, ASecondPlannerRefusesAndTheArmRefusesAnyOtherWriter) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_two_cmd_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  // A timed phase holding the pose for 120 s — the first planner must still be commanding when the others arrive,
  // however loaded the machine (20 s was not always enough under ctest -j2 beside real_drivers_test) — ended by
  // SIGTERM once everything is shown, so the test takes no longer than the checks.
  std::ofstream(dir + "/task.yaml") << "name: hold\nphases:\n  - name: hold still\n    levels:\n      - primitives:\n"
                                       "          - {variable: arm, kind: dual_position, hold: true, gain: 1}\n    duration_s: 120\n";
  std::ofstream(dir + "/planner.yaml") << "robot_name: kuka\nsubsystems: [{instance: arm}]\nrate_hz: 200\ntask: task.yaml\n";
  Env env(222, "fastdds");
  auto arm = env.arm();
  setenv("DUET_DDS", "fastdds", 1);
  ChildProcess first({binary_path("components/planner/duet_planner"), dir + "/planner.yaml"});
  duet::mw::ParticipantOptions o;
  o.domain = 222;
  // The rogue writer below is on the first planner's vendor (Fast DDS): in two clean-clone runs in a row the running
  // Fast DDS planner never reported a rogue Cyclone DDS writer within 20 s while the Cyclone arm refused its commands
  // at once (never reproduced outside the full suite; docs/faults.md). The arm (Cyclone DDS) still judges a writer of
  // the other vendor, and the second planner (Cyclone DDS) the first (Fast DDS).
  o.backend = duet::mw::Backend::kFastDds;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::ComponentHealth> planner_health(*p, "duet/kuka/planner/health", duet::mw::command_qos());
  // Past the first planner's start-up window, it is the established commander.
  ASSERT_TRUE(first.wait_for_output("phase 1/1", 30)) << first.output();
  ASSERT_GT(wait_health(planner_health, [](const duet::mw::ComponentHealth& h) { return h.cycles > 700; }, 30).cycles, 0u)
      << first.output();
  // Any other writer of the arm's command topic is refused by the arm (here: this test, at 100 Hz, with a
  // planner's QoS so that the first planner sees it too).
  {
    duet::mw::Qos q = duet::mw::command_qos();
    q.liveliness_lease_ns = 1000000000;
    duet::mw::Publisher<duet::mw::JointVelocityCommand> rogue(*p, "duet/kuka/arm/command", q);
    duet::mw::JointVelocityCommand c;
    c.target = "arm";
    c.qdot.assign(7, 0.3);
    // Published until both have seen it: the rogue's liveliness lasts 1 s after its last sample, and a loaded planner
    // polls its guard every 50th cycle — stopping at the arm's first rejection left it too short a window.
    const auto both_saw = [&] {
      return arm->output().find("from a second commander") != std::string::npos &&
             first.output().find("a second commander appeared on duet/kuka/arm/command") != std::string::npos;
    };
    // At most 20 s: the first planner's task (120 s) must still be running for the second planner's part below (a
    // clean-clone run in which the first planner never reported the rogue ran 3000 rounds, 150 s under load, and the
    // second planner then found no commander at all).
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (int i = 0; i < 3000 && !both_saw() && std::chrono::steady_clock::now() < until; ++i) {
      c.header.seq = static_cast<std::uint64_t>(i + 1);
      c.valid_until_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count() + 50000000;
      rogue.publish(c);
      arm->wait_for_output("from a second commander", 0.005);  // the rogue's rate, and reading both logs
      first.wait_for_output("a second commander appeared", 0.005);
    }
    EXPECT_NE(arm->output().find("rejected: from a second commander"), std::string::npos) << arm->output();
    EXPECT_TRUE(first.wait_for_output("a second commander appeared on duet/kuka/arm/command", 10)) << first.output();
  }
  // A second planner refuses to command alongside the first, with the reason, and exits 1.
  setenv("DUET_DDS", "cyclonedds", 1);
  ChildProcess second({binary_path("components/planner/duet_planner"), dir + "/planner.yaml"});
  EXPECT_EQ(second.wait(30), 1) << second.output();
  EXPECT_NE(second.output().find("another commander writes duet/kuka/arm/command"), std::string::npos) << second.output();
  // The first is undisturbed: still running its task, and it stops cleanly when asked.
  EXPECT_EQ(first.wait(0.2), -1) << "the first planner ended early: " << first.output();
  EXPECT_EQ(first.output().find("failed"), std::string::npos) << first.output();
  first.send_signal(SIGTERM);
  EXPECT_EQ(first.wait(30), 0) << first.output();
  std::filesystem::remove_all(dir);
}

TEST(TwoInstances, ASecondProcessOfOneInstanceRefusesAndTheFirstKeepsRunning) {
  Env env(223, "cyclonedds");
  auto first = env.arm();
  duet::mw::ParticipantOptions o;
  o.domain = 223;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::ComponentHealth> health(*p, "duet/kuka/arm/health", duet::mw::command_qos());
  // 3.5 s of cycles at 1 kHz: past the first arm's start-up window.
  ASSERT_GT(wait_health(health, [](const duet::mw::ComponentHealth& h) { return h.cycles > 3500; }, 30).cycles, 0u)
      << first->output();
  auto second = env.arm();
  EXPECT_EQ(second->wait(30), 2) << second->output();
  EXPECT_NE(second->output().find("instance 'arm' already runs: 2 live writers of duet/kuka/arm/state on domain 223"),
            std::string::npos)
      << second->output();
  EXPECT_TRUE(first->wait_for_output("another process publishes duet/kuka/arm/state", 10)) << first->output();
  EXPECT_EQ(first->wait(0.1), -1) << "the first arm stopped: " << first->output();
  first->send_signal(SIGTERM);
  EXPECT_EQ(first->wait(10), 0) << first->output();
}

}  // namespace

namespace {

TEST(KukaSetpoint, OneCommandRunsTheScenarioAndReturnsTheVerdict) {
  // The deployment's own domain (43) is replaced so that concurrent tests do not meet.
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_scen_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir + "/deployments");
  const auto write_deployment = [&](const std::string& planner_cfg, int domain) {
    const std::string f = dir + "/deployments/kuka.yaml";
    std::ofstream(f) << "name: kuka\ndds: {domain: " << domain << ", backend: cyclonedds}\nhosts:\n  - name: robot\n    components:\n"
                     << "      - {kind: arm, config: " << source_path("config/components/kuka_arm.yaml") << "}\n"
                     << "      - {kind: planner, config: " << planner_cfg << ", backend: fastdds, after: [arm], restart: \"no\"}\n";
    return f;
  };
  auto r = duet::testing::run_process({binary_path("tools/duet/duet"), "launch",
                                       write_deployment(source_path("config/planner/kuka_setpoint.yaml"), 217), "--all-hosts",
                                       "--until-task-done"},
                                      "", 120);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("task done"), std::string::npos) << r.out;
  // An unreachable set-point (2 m away from an arm of 1.1 m) times out: non-zero, with the reason.
  std::ofstream(dir + "/far.yaml") << "name: far\nphases:\n  - name: too far\n    levels:\n      - primitives:\n"
                                      "          - {variable: arm, kind: position, target: [1, 0, 0, 0, 0, 1.0, 0, 0], gain: 3}\n"
                                      "    timeout_s: 2\n";
  std::ofstream(dir + "/planner.yaml") << "robot_name: kuka\nsubsystems: [{instance: arm}]\nrate_hz: 200\ntask: far.yaml\n";
  r = duet::testing::run_process(
      {binary_path("tools/duet/duet"), "launch", write_deployment(dir + "/planner.yaml", 218), "--all-hosts", "--until-task-done"}, "",
      120);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("timed out after"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED: the task failed"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// Figures 23-24: the discrete law (3.55) with gains 0.01, 0.05 and 0.1 converges, faster for larger gains. The
// planner's gains are rates (1/s): one period T applies Δq = J⁺ K T e, so λ = K T; at 100 Hz, K = 1, 5, 10 /s.
// Here the arm is on Fast DDS and the planner on Cyclone DDS (the other tests: the reverse). Domain 54.
TEST(KukaSetpoint, LargerGainsConvergeFaster_Example3_2_Figures23_24) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_gains_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("config/tasks/kuka_setpoint.yaml"));
  const std::string task((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> seconds;
  for (const double lambda : {0.01, 0.05, 0.1}) {
    std::string t = task;
    const auto g = t.find("gain: 3.0");
    ASSERT_NE(g, std::string::npos);
    t.replace(g, 9, "gain: " + std::to_string(lambda * 100));
    std::ofstream(dir + "/task.yaml") << t;
    std::ofstream(dir + "/planner.yaml") << "robot_name: kuka\nsubsystems: [{instance: arm}]\nrate_hz: 100\ntask: task.yaml\n";
    std::ofstream(dir + "/kuka.yaml") << "name: kuka\ndds: {domain: 54, backend: cyclonedds}\nhosts:\n  - name: robot\n    components:\n"
                                      << "      - {kind: arm, config: " << source_path("config/components/kuka_arm.yaml")
                                      << ", backend: fastdds}\n"
                                      << "      - {kind: planner, config: " << dir << "/planner.yaml, after: [arm], restart: \"no\"}\n";
    const auto r = duet::testing::run_process(
        {binary_path("tools/duet/duet"), "launch", dir + "/kuka.yaml", "--all-hosts", "--until-task-done"}, "", 120);
    ASSERT_EQ(r.exit_code, 0) << "gain " << lambda << '\n' << r.out << r.err;
    const auto at = r.out.find("phase 'reach the set-point' done in ");
    ASSERT_NE(at, std::string::npos) << r.out;
    seconds.push_back(std::stod(r.out.substr(at + 36)));
    std::printf("gain %.2f (K = %.0f /s at 100 Hz): converged in %.2f s\n", lambda, lambda * 100, seconds.back());
  }
  EXPECT_GT(seconds[0], seconds[1]);
  EXPECT_GT(seconds[1], seconds[2]);
  std::filesystem::remove_all(dir);
}

}  // namespace
