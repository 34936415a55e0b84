// SPDX-License-Identifier: Apache-2.0
// Every deployment of deployments/ under `duet sim` (issue #12): the task completes with every phase, twice with
// byte-identical status CSV and MCAP recording; with measurement noise configured, --seed N repeats exactly and
// another seed differs; the recording reads back with `duet bag info`; the thesis's broom claim holds in lockstep too;
// bad options are refused with the reason; --realtime publishes on DDS (domain 227).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/mw/participant.hpp"
#include <regex>

#include "lockstep.hpp"

namespace {

using duet::testing::binary_path;
using duet::testing::run_process;
using duet::testing::source_path;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class EveryDeployment : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryDeployment, CompletesInLockstepWithIdenticalOutputsOnEveryRun) {
  const std::string deployment = source_path(std::string("deployments/") + GetParam() + ".yaml");
  const std::string tag = std::string(GetParam());
  const auto a = duet::testing::run_sim(deployment, tag + "_a", {"--record", "/dev/null"});  // recording path exercised
  std::filesystem::create_directories(std::filesystem::temp_directory_path() / "duet_sim_rec");
  const std::string rec_a = (std::filesystem::temp_directory_path() / "duet_sim_rec" / (tag + "_a.mcap")).string();
  const std::string rec_b = (std::filesystem::temp_directory_path() / "duet_sim_rec" / (tag + "_b.mcap")).string();
  const auto b = duet::testing::run_sim(deployment, tag + "_b", {"--record", rec_a});
  const auto c = duet::testing::run_sim(deployment, tag + "_c", {"--record", rec_b});
  for (const auto* r : {&a, &b, &c}) {
    ASSERT_EQ(r->process.exit_code, 0) << r->process.out << r->process.err;
    EXPECT_NE(r->process.out.find("[sim] task done: planner"), std::string::npos) << r->process.out;
  }
  const duet::plan::PlannerSetup setup = duet::plan::load_planner(duet::testing::planner_of(deployment));
  ASSERT_EQ(b.phases.size(), static_cast<std::size_t>(setup.task.phases_size())) << b.process.out;
  for (std::size_t i = 0; i < b.phases.size(); ++i) EXPECT_EQ(b.phases[i].name, setup.task.phases(static_cast<int>(i)).name());
  ASSERT_GT(b.status.size(), 10u);
  EXPECT_EQ(b.status.back()[2], "done");
  // Deterministic: byte for byte.
  EXPECT_EQ(slurp(b.out_dir + "/planner_status.csv"), slurp(c.out_dir + "/planner_status.csv"));
  EXPECT_EQ(slurp(rec_a), slurp(rec_b));
  EXPECT_GT(std::filesystem::file_size(rec_a), 10000u);
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "info", rec_a}, "", 60);
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  EXPECT_NE(info.out.find("complete, indexed"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("/planner/status"), std::string::npos) << info.out;
  for (const auto* r : {&a, &b, &c}) std::filesystem::remove_all(r->out_dir);
  std::filesystem::remove(rec_a);
  std::filesystem::remove(rec_b);
}

INSTANTIATE_TEST_SUITE_P(Deployments, EveryDeployment,
                         ::testing::Values("kuka_setpoint", "broom_augmented", "broom_prioritized", "balloon", "pouring_two_arm",
                                           "handover", "assist_reach", "mobile_pouring", "kuka_setpoint_mujoco",
                                           "broom_mujoco_augmented", "broom_mujoco_prioritized", "mobile_pouring_mujoco"));

// Examples 3.4-3.5 in lockstep: the prioritized law keeps the grasp at least ten times better.
double peak_relative_drift(const duet::testing::SimRun& r) {
  // Columns 7..14: x_r (w x y z dw dx dy dz).
  double peak = 0;
  bool have0 = false;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < r.status.size(); ++i) {
    if (r.status[i][2] != "running") continue;
    duet::Vector8d v;
    for (int k = 0; k < 8; ++k) v[k] = std::stod(r.status[i][static_cast<std::size_t>(7 + k)]);
    const Eigen::Vector3d p = duet::dq::translation(duet::dq::DualQuaternion::from_vec8(v)).vec3();
    if (!have0) p0 = p, have0 = true;
    peak = std::max(peak, (p - p0).norm());
  }
  return peak;
}

TEST(Lockstep, PrioritizedKeepsTheGraspTenTimesBetterThanAugmented_Examples3_4_3_5) {
  const auto aug = duet::testing::run_sim(source_path("deployments/broom_augmented.yaml"), "broom_aug");
  const auto pri = duet::testing::run_sim(source_path("deployments/broom_prioritized.yaml"), "broom_pri");
  ASSERT_EQ(aug.process.exit_code, 0) << aug.process.out;
  ASSERT_EQ(pri.process.exit_code, 0) << pri.process.out;
  const double a = peak_relative_drift(aug), p = peak_relative_drift(pri);
  std::printf("lockstep: peak relative-translation deviation augmented %.2f mm, prioritized %.3f mm\n", 1e3 * a, 1e3 * p);
  EXPECT_GT(a, 0.005);
  EXPECT_GE(a, 10 * p);
}

TEST(Lockstep, BadOptionsAndUnsimulatableDeploymentsAreRefusedWithTheReason) {
  const std::string duet = binary_path("tools/duet/duet"), d = source_path("deployments/kuka_setpoint.yaml");
  const struct {
    std::vector<std::string> args;
    const char* says;
  } cases[] = {
      {{"sim"}, "usage: duet sim DEPLOYMENT"},
      {{"sim", d, "--delay-ticks", "-1"}, "--delay-ticks: -1, expected an integer 0..1000"},
      {{"sim", d, "--seed", "x"}, "--seed: expected a finite number, got 'x'"},
      {{"sim", d, "--duration", "nan"}, "--duration: expected a finite number, got 'nan'"},
      {{"sim", d, "--duration", "0"}, "--duration: 0, expected 0 < S <= 86400 s"},
      {{"sim", d, "--frobnicate"}, "unknown option '--frobnicate'"},
      {{"sim", d, "--event", "grasp"}, "--event: 'grasp': expected T:NAME or T:PLANNER/NAME"},
      {{"sim", d, "--event", "-1:grasp"}, "--event: -1"},
      {{"sim", d, "--event", "inf:grasp"}, "--event: expected a finite number, got 'inf'"},
      {{"sim", d, "--event", "3:gr asp"}, "event name: 'gr asp'"},
      {{"sim", d, "--event", "3:"}, "event name: ''"},
      {{"sim", d, "--event", "3:nobody/grasp"}, "--event 3:nobody/grasp: no planner 'nobody' in"},
      {{"sim", source_path("deployments/assist_components.yaml"), "--until-task-done"}, "--until-task-done needs a planner"},
      {{"sim", "/nonexistent.yaml"}, "/nonexistent.yaml"},
      // Deployments of real drivers and their device emulators run only on the wall clock.
      {{"sim", source_path("deployments/kuka_setpoint_fri.yaml")}, "kind 'fri_emulator' cannot be simulated"},
      {{"sim", source_path("deployments/mobile_pouring_real_drivers.yaml")}, "kind 'kobuki_emulator' cannot be simulated"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {duet};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = run_process(argv, "", 30);
    EXPECT_EQ(r.exit_code, 2) << c.says << '\n' << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
}

// Thesis §5.5.3 with the operator's grasp: "meet at the object" waits for the task event `grasp` (as over DDS with
// `duet task event grasp`). Without the event the phase times out; `--event 9:grasp` ends it at t = 9 s exactly,
// freezes x_task there, the task completes, and the recording has the event on the planner's event topic.
TEST(Lockstep, AnEventAtItsSimulatedTimeEndsThePhaseWaitingForIt_Section5_5_3) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_sim_event_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::string task = slurp(source_path("config/tasks/hrc_mirrored_handling.yaml"));
  const std::string meet = "    tolerance: 4.0e-3\n    dwell_s: 0.3\n    on_done: [{event: grasp}]\n";
  ASSERT_NE(task.find(meet), std::string::npos);
  task.replace(task.find(meet), meet.size(), "    until: {event: grasp}\n");
  std::ofstream(dir + "/task.yaml") << task;
  std::string planner = slurp(source_path("config/planner/hrc_mirrored_handling.yaml"));
  planner = std::regex_replace(planner, std::regex("task: \\.\\./tasks/hrc_mirrored_handling.yaml"), "task: " + dir + "/task.yaml");
  std::ofstream(dir + "/planner.yaml") << std::regex_replace(planner, std::regex("\\.\\./"), source_path("config/"));
  std::string dep = slurp(source_path("deployments/hrc_mirrored_handling.yaml"));
  dep = std::regex_replace(dep, std::regex("\\.\\./config/planner/hrc_mirrored_handling.yaml"), dir + "/planner.yaml");
  std::ofstream(dir + "/d.yaml") << std::regex_replace(dep, std::regex("\\.\\./config/"), source_path("config/"));
  const std::string duet = binary_path("tools/duet/duet");
  const auto without = run_process({duet, "sim", dir + "/d.yaml", "--until-task-done", "--duration", "60"}, "", 60);
  EXPECT_EQ(without.exit_code, 1) << without.out << without.err;
  EXPECT_NE(without.out.find("phase 'meet at the object' timed out"), std::string::npos) << without.out;
  const auto with = run_process({duet, "sim", dir + "/d.yaml", "--until-task-done", "--duration", "60", "--event", "9:grasp",
                                 "--record", dir + "/run.mcap"}, "", 60);
  ASSERT_EQ(with.exit_code, 0) << with.out << with.err;
  EXPECT_NE(with.out.find("t=    9.000 INFO planner: event 'grasp': task poses frozen at the measured relative pose"), std::string::npos) << with.out;
  EXPECT_NE(with.out.find("t=    9.000 INFO planner: phase 'meet at the object' done"), std::string::npos) << with.out;
  EXPECT_NE(with.out.find("done: all phases complete"), std::string::npos) << with.out;
  const auto info = run_process({duet, "bag", "info", dir + "/run.mcap"}, "", 30);
  EXPECT_TRUE(std::regex_search(info.out, std::regex("duet/hoap3/planner/event +duet::msg::TaskEvent +reliable +1 "))) << info.out;
  // The same event addressed to the planner by its instance.
  const auto named = run_process({duet, "sim", dir + "/d.yaml", "--until-task-done", "--duration", "60", "--event", "9:planner/grasp"}, "", 60);
  EXPECT_EQ(named.exit_code, 0) << named.out << named.err;
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// Thesis §5.5.4: "whenever the human arm left the cooperation zone, it was impossible to return". The ball-in-the-hoop
// subject starts flexed past the zone (1.35 rad; the zone is about 0.84 ± 0.17 rad); the planner asks for extension,
// which only relaxation gives. With the forearm's friction on the surface putting its return limit at 1.2 rad, it
// never gets there and the trial times out; the same subject without that friction relaxes into the zone and the
// ball is dropped.
TEST(Lockstep, AForearmFlexedPastItsReturnLimitNeverReachesTheZone_Section5_5_4) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_sim_fes_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::string person = slurp(source_path("config/components/hrc/ball_in_hoop_person.yaml"));
  person = std::regex_replace(person, std::regex("\\.\\./\\.\\./calibration/"), source_path("config/calibration/"));
  person = std::regex_replace(person, std::regex("initial_angle: 0.2"), "initial_angle: 1.35");
  ASSERT_NE(person.find("relaxation_rate: 0.3"), std::string::npos);
  std::string dep = slurp(source_path("deployments/hrc_ball_in_hoop.yaml"));
  dep = std::regex_replace(dep, std::regex("\\.\\./config/components/hrc/ball_in_hoop_person.yaml"), dir + "/person.yaml");
  std::ofstream(dir + "/d.yaml") << std::regex_replace(dep, std::regex("\\.\\./config/"), source_path("config/"));
  const std::string duet = binary_path("tools/duet/duet");
  std::ofstream(dir + "/person.yaml") << std::regex_replace(person, std::regex("relaxation_rate: 0.3\n"),
                                                            "relaxation_rate: 0.3\n  extension_friction: 0.36\n");
  const auto stuck = run_process({duet, "sim", dir + "/d.yaml", "--until-task-done", "--duration", "40"}, "", 60);
  EXPECT_EQ(stuck.exit_code, 1) << stuck.out << stuck.err;
  EXPECT_NE(stuck.out.find("phase 'reaching' timed out"), std::string::npos) << stuck.out;
  std::ofstream(dir + "/person.yaml") << person;
  const auto free = run_process({duet, "sim", dir + "/d.yaml", "--until-task-done", "--duration", "40"}, "", 60);
  EXPECT_EQ(free.exit_code, 0) << free.out << free.err;
  EXPECT_NE(free.out.find("phase 'reaching' done"), std::string::npos) << free.out;
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

TEST(Lockstep, ARealDriverIsNotSimulatedSilently) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_sim_driver_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("config/components/kuka_arm.yaml"));
  std::string arm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // fri: a real device; mujoco without a mujoco_world in the deployment: nothing would simulate the arm (refused
  // when the deployment is read, as by duet launch).
  for (const auto& [driver, says] : {std::pair{"fri", "driver: 'fri'"}, {"mujoco", "arm has driver: mujoco"}}) {
    std::ofstream(dir + "/arm.yaml") << "robot: " << source_path("config/robots/kuka_lwr4.yaml") << "\ninstance: arm\nrobot_name: kuka\n"
                                     << "driver: " << driver << "\n";
    std::ofstream(dir + "/d.yaml") << "name: d\nhosts:\n  - name: h\n    components:\n      - {kind: arm, config: arm.yaml}\n";
    const auto r = run_process({binary_path("tools/duet/duet"), "sim", dir + "/d.yaml"}, "", 30);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  std::filesystem::remove_all(dir);
}

TEST(Lockstep, TheSeedDrivesTheNoiseAndNothingElse) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_sim_seed_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("config/components/kuka_arm.yaml"));
  std::string arm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  arm = std::regex_replace(arm, std::regex("\\.\\./robots/"), source_path("config/robots/"));
  std::ofstream(dir + "/arm.yaml") << arm << "sim: {noise_std: 0.0005}\n";
  std::ofstream(dir + "/d.yaml") << "name: d\nhosts:\n  - name: h\n    components:\n      - {kind: arm, config: arm.yaml}\n"
                                 << "      - {kind: planner, config: " << source_path("config/planner/kuka_setpoint.yaml") << ", after: [arm]}\n";
  const auto one = duet::testing::run_sim(dir + "/d.yaml", "seed1", {"--seed", "1"});
  const auto again = duet::testing::run_sim(dir + "/d.yaml", "seed1b", {"--seed", "1"});
  const auto two = duet::testing::run_sim(dir + "/d.yaml", "seed2", {"--seed", "2"});
  ASSERT_EQ(one.process.exit_code, 0) << one.process.out << one.process.err;
  EXPECT_EQ(slurp(one.out_dir + "/planner_status.csv"), slurp(again.out_dir + "/planner_status.csv"));
  EXPECT_NE(slurp(one.out_dir + "/planner_status.csv"), slurp(two.out_dir + "/planner_status.csv"));
  for (const auto* r : {&one, &again, &two}) std::filesystem::remove_all(r->out_dir);
  std::filesystem::remove_all(dir);
}

// The driver contract (rt::DriverStatus) end to end in lockstep: the arm's driver faults 0.5 s in for 0.8 s; the
// arm stops publishing, says `fault` on its health topic, the planner zeroes every command naming the fault, and
// the task resumes and completes once re-activation succeeds (at most a second after the fault, then each second).
TEST(Lockstep, AnArmFaultStopsTheTaskAndItResumesWhenTheDriverRecovers) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_sim_faultcfg_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("config/components/kuka_arm.yaml"));
  std::string arm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  arm = std::regex_replace(arm, std::regex("\\.\\./robots/"), source_path("config/robots/"));
  const auto deployment = [&](const std::string& name, const std::string& fault) {
    std::ofstream(dir + "/" + name + "_arm.yaml") << arm << "sim: {" << fault << "}\n";
    std::ofstream(dir + "/" + name + ".yaml") << "name: " << name << "\nhosts:\n  - name: h\n    components:\n"
                                              << "      - {kind: arm, config: " << name << "_arm.yaml}\n"
                                              << "      - {kind: planner, config: " << source_path("config/planner/kuka_setpoint.yaml")
                                              << ", after: [arm]}\n";
    return dir + "/" + name + ".yaml";
  };
  const auto r = duet::testing::run_sim(deployment("recovers", "fault_at_s: 0.5, fault_for_s: 0.8"), "fault", {"--record", dir + "/f.mcap"});
  ASSERT_EQ(r.process.exit_code, 0) << r.process.out << r.process.err;
  EXPECT_NE(r.process.out.find("stale: 'arm' reports a fault (simulated fault"), std::string::npos) << r.process.out;
  EXPECT_NE(r.process.out.find("states fresh again"), std::string::npos) << r.process.out;
  double first_fault = -1, last_fault = -1;
  for (std::size_t i = 1; i < r.status.size(); ++i)
    if (r.status[i].back().find("reports a fault") != std::string::npos) {
      if (first_fault < 0) first_fault = std::stod(r.status[i][0]);
      last_fault = std::stod(r.status[i][0]);
    }
  EXPECT_NEAR(first_fault, 0.5, 0.01) << "the planner names the fault in the cycle its health arrives";
  EXPECT_GT(last_fault, 1.2);  // until the re-activation after the condition ended (1.5 s: one second after the fault)
  EXPECT_LT(last_fault, 1.6);
  const auto info = run_process({binary_path("tools/duet/duet"), "bag", "export", dir + "/f.mcap", "--topics", "duet/kuka/arm/health"});
  EXPECT_NE(info.out.find("\"fault\""), std::string::npos) << info.out.substr(0, 1000);
  // A fault for good: the task cannot end (exit 1, the verdict says why).
  const auto stuck = duet::testing::run_sim(deployment("stuck", "fault_at_s: 0.5"), "stuck", {"--duration", "5"});
  EXPECT_EQ(stuck.process.exit_code, 1) << stuck.process.out;
  EXPECT_NE(stuck.process.out.find("did not end within 5 s"), std::string::npos) << stuck.process.out;
  EXPECT_NE(stuck.status.back().back().find("reports a fault"), std::string::npos);
  for (const auto* x : {&r, &stuck}) std::filesystem::remove_all(x->out_dir);
  std::filesystem::remove_all(dir);
}

TEST(Lockstep, RealtimeModePacesToTheWallClockAndPublishesOnDds) {
  duet::mw::ParticipantOptions o;
  o.domain = 227;
  o.backend = duet::mw::Backend::kCycloneDds;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::TaskStatus> status(*p, "duet/kuka/planner/status", duet::mw::Qos{duet::mw::Reliability::kReliable, duet::mw::Durability::kVolatile, 1000, 0, 0});
  duet::mw::Subscriber<duet::mw::KinematicState> state(*p, "duet/kuka/arm/state", duet::mw::Qos{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 1000, 0, 0});
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_process({binary_path("tools/duet/duet"), "sim", source_path("deployments/kuka_setpoint.yaml"), "--until-task-done",
                              "--realtime", "--domain", "227", "--backend", "cyclonedds"},
                             "", 60);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_GT(wall, 2.0) << "the task takes 2.1 s of simulated time: paced, it cannot end sooner";
  std::size_t statuses = 0, states = 0;
  duet::mw::TaskStatus s;
  duet::mw::KinematicState k;
  while (status.take(s)) ++statuses;
  while (state.take(k)) ++states;
  EXPECT_GT(statuses, 20u);
  EXPECT_GT(states, 500u);
}

}  // namespace
