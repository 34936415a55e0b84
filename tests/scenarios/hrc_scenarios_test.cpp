// SPDX-License-Identifier: Apache-2.0
// Chapter 5 over DDS: real component processes (the Hoap-3 right arm, the person, the planner) started by
// `duet launch … --until-task-done`, on each vendor and mixed. Water pouring: the robot reaches the glass at four
// spots within the task's tolerance (the planner's own phases). Ball in the hoop (algorithm 5.1): the test listens
// to the hand, the arm and the FES on the wire, lets the ball fall from the hand at the opening and scores the
// trial with table 7; the person's component on the other vendor than the planner, and each vendor alone. A
// tracker dropout of 1 s: the robot's commands are zero and the elbow unstimulated (it only relaxes) until poses
// return, then the task resumes and completes. Each DDS run agrees with `duet sim` of the same deployment.
// Teleoperation (x_task = 1 through algorithm C.1, the operator seen by a tracker in its own frame): the robot hand
// moves by the operator's hand motion expressed in the robot's axes. Mirrored handling (5.7): the robot mirrors the
// approach, x_task is frozen at the grasp, the pair moves together. A planner that joins late still meets every spot:
// the person reacts, waiting for the robot at each. Domains 30-40 and 47.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/hrc/ball_in_hoop_trial.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "duet/testing/scratch.hpp"
#include "lockstep.hpp"

namespace {

namespace fs = std::filesystem;
using duet::testing::binary_path;
using duet::testing::source_path;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

duet::testing::ProcessResult launch(const std::string& deployment, int domain, const std::string& backend) {
  std::vector<std::string> args{binary_path("tools/duet/duet"), "launch", deployment, "--all-hosts", "--until-task-done",
                                "--domain", std::to_string(domain)};
  if (!backend.empty()) args.insert(args.end(), {"--backend", backend});
  return duet::testing::run_process(args, "", 240);
}

class WaterPouring : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(WaterPouring, TheRobotMeetsTheGlassAtEverySpotWithinTolerance_Table6) {
  const auto [backend, domain] = GetParam();
  const std::string dep = source_path("deployments/hrc_water_pouring.yaml");
  const auto r = launch(dep, domain, backend);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto phases = duet::testing::phases_done(r.out);
  int poured = 0;
  for (const auto& p : phases)
    if (p.name.rfind("pour at spot", 0) == 0) {
      ++poured;
      EXPECT_LT(p.error, 5e-3) << p.name;
    }
  EXPECT_EQ(poured, 4) << r.out;
  duet::testing::expect_lockstep_agrees(dep, r.out, std::string("hrc_water_pouring_") + backend);
}

INSTANTIATE_TEST_SUITE_P(Vendors, WaterPouring, ::testing::Values(std::make_pair("cyclonedds", 30), std::make_pair("fastdds", 31)),
                         [](const auto& i) { return std::string(i.param.first); });

// The person who reacts (sim.react): the arm and the person start alone, the planner only once she has been seen for
// 4 s — four times her first spot's hold. She waited there for the robot (a timed script would have carried the
// glass through every spot by then, and the planner's first phase would wait for a glass that is gone), so the late
// planner meets all four spots. The start-up race the holds of 6-8 s used to hide is gone by construction.
TEST(WaterPouringLatePlanner, ThePersonWaitsForTheRobotSoALatePlannerStillMeetsEverySpot) {
  const int domain = 47;
  const fs::path dir = fs::temp_directory_path() / ("duet_hrc_late_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string head = "dds: {domain: 60, backend: cyclonedds}\nhosts:\n  - name: robot\n    components:\n";
  std::ofstream(dir / "people.yaml") << "name: hrc_people\n" << head << "      - {kind: arm, config: "
                                     << source_path("config/components/hrc/arm_right.yaml") << "}\n      - {kind: human_perception, config: "
                                     << source_path("config/components/hrc/water_pouring_person.yaml") << "}\n";
  std::ofstream(dir / "planner.yaml") << "name: hrc_late_planner\n" << head << "      - {kind: planner, config: "
                                      << source_path("config/planner/hrc_water_pouring.yaml") << ", restart: \"no\"}\n";
  duet::testing::ChildProcess people({binary_path("tools/duet/duet"), "launch", (dir / "people.yaml").string(), "--all-hosts",
                                      "--domain", std::to_string(domain)});
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::HumanState> person(*p, "duet/hoap3/human/state", duet::mw::state_qos(100000000));
  duet::mw::HumanState s;
  std::int64_t first = 0, last = 0;
  Eigen::Vector3d at_first, moved = Eigen::Vector3d::Zero();
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (last - first < 4'000'000'000 && std::chrono::steady_clock::now() < until)
    if (person.wait_for_data(100000000))
      while (person.take(s)) {
        const Eigen::Vector3d x = duet::dq::translation(s.hand.to_dq()).vec3();
        if (first == 0) first = s.header.stamp_ns, at_first = x;
        last = s.header.stamp_ns;
        if ((x - at_first).norm() > moved.norm()) moved = x - at_first;
      }
  ASSERT_GE(last - first, 4'000'000'000) << people.output();
  EXPECT_LT(moved.norm(), 5e-3) << "she stays at her first spot while no robot meets it (0.5 mm tracker noise)";
  const auto r = launch((dir / "planner.yaml").string(), domain, "cyclonedds");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err << people.output();
  int poured = 0;
  for (const auto& ph : duet::testing::phases_done(r.out))
    if (ph.name.rfind("pour at spot", 0) == 0) {
      ++poured;
      EXPECT_LT(ph.error, 5e-3) << ph.name;
    }
  EXPECT_EQ(poured, 4) << r.out;
  people.send_signal(SIGINT);
  EXPECT_EQ(people.wait(30), 0) << people.output();
  if (!HasFailure()) fs::remove_all(dir);
}

// What the test hears of one ball-in-the-hoop trial.
struct Trial {
  std::mutex m;
  std::vector<duet::hrc::TrialSample> samples;
  duet::dq::DualQuaternion x_r = duet::dq::DualQuaternion::identity();
  bool have_r{false};
  double t0{-1}, t_open{-1};
  std::vector<std::pair<double, double>> elbow;   // (t, θ_H) of every hand state
  std::vector<double> hand_times;                 // of every hand state
  std::vector<std::pair<double, double>> robot;   // (t, Σ|θ̇_R|) of every arm command
};

double seconds(const Trial& t, std::int64_t stamp) { return static_cast<double>(stamp) * 1e-9 - t.t0; }

// Listens on `backend` (both vendors interoperate: the mixed deployment is heard from one side).
struct Listener {
  std::unique_ptr<duet::mw::Participant> p;
  std::unique_ptr<duet::mw::Subscriber<duet::mw::KinematicState>> hand, arm;
  std::unique_ptr<duet::mw::Subscriber<duet::mw::FesCommand>> fes;
  std::unique_ptr<duet::mw::Subscriber<duet::mw::JointVelocityCommand>> commands;
  Listener(const std::string& backend, int domain, Trial& t) {
    duet::mw::ParticipantOptions o;
    o.backend = duet::mw::parse_backend(backend);
    o.domain = domain;
    p = duet::mw::Participant::create(o);
    duet::mw::Qos q{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 1, 0, 0};
    hand = std::make_unique<duet::mw::Subscriber<duet::mw::KinematicState>>(*p, "duet/hoap3/human/hand_state", q);
    arm = std::make_unique<duet::mw::Subscriber<duet::mw::KinematicState>>(*p, "duet/hoap3/arm_right/state", q);
    duet::mw::Qos deep = duet::mw::command_reader_qos();
    fes = std::make_unique<duet::mw::Subscriber<duet::mw::FesCommand>>(*p, "duet/hoap3/human/fes", deep);
    commands = std::make_unique<duet::mw::Subscriber<duet::mw::JointVelocityCommand>>(*p, "duet/hoap3/arm_right/command", deep);
    arm->on_sample([&t](const duet::mw::KinematicState& s) {
      std::lock_guard<std::mutex> l(t.m);
      t.x_r = s.pose.to_dq();
      t.have_r = true;
    });
    hand->on_sample([&t](const duet::mw::KinematicState& s) {
      std::lock_guard<std::mutex> l(t.m);
      if (t.t0 < 0) t.t0 = static_cast<double>(s.header.stamp_ns) * 1e-9;
      const double at = seconds(t, s.header.stamp_ns);
      t.hand_times.push_back(at);
      if (!s.q.empty()) t.elbow.emplace_back(at, s.q[0]);
      if (t.have_r && (t.samples.empty() || at > t.samples.back().t)) t.samples.push_back({at, s.pose.to_dq(), t.x_r});
    });
    fes->on_sample([&t](const duet::mw::FesCommand& c) {
      std::lock_guard<std::mutex> l(t.m);
      if (c.hand_open && t.t_open < 0 && t.t0 >= 0) t.t_open = seconds(t, c.header.stamp_ns);
    });
    commands->on_sample([&t](const duet::mw::JointVelocityCommand& c) {
      std::lock_guard<std::mutex> l(t.m);
      double s = 0;
      for (double v : c.qdot) s += std::abs(v);
      if (t.t0 >= 0) t.robot.emplace_back(seconds(t, c.header.stamp_ns), s);
    });
  }
};

duet::dq::DualQuaternion calibrated_x_task() {
  const std::string path = source_path("config/calibration/ball_in_hoop.yaml");
  duet::config::BallInHoopCalibrationFile cal;
  duet::cfg::load_yaml_file(path, cal);
  return duet::kin::frame_from_config(cal.x_task(), path, "x_task");
}

// The deployment with the repository's configs by absolute path; `person` replaces the person's file when given.
std::string deployment_copy(const std::string& name, const std::string& person = "") {
  std::string text = slurp(source_path("deployments/" + name + ".yaml"));
  if (!person.empty()) {
    const std::string from = "../config/components/hrc/ball_in_hoop_person.yaml";
    text.replace(text.find(from), from.size(), person);
  }
  std::size_t at;
  while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, source_path("config/"));
  const fs::path dir = duet::testing::scratch_dir("hrc");
  const fs::path f = dir / (name + (person.empty() ? "" : "_variant") + ".yaml");
  std::ofstream(f) << text;
  return f.string();
}

class BallInHoop : public ::testing::TestWithParam<std::tuple<const char*, const char*, int>> {};

TEST_P(BallInHoop, TheBallFallsIntoTheHoopAfterAnEffectiveCooperation_Algorithm5_1) {
  const auto [listen, backend, domain] = GetParam();
  Trial t;
  Listener l(listen, domain, t);
  const std::string dep = deployment_copy("hrc_ball_in_hoop");
  const auto r = launch(dep, domain, backend);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("FES of 'human': hand open"), std::string::npos) << r.out;
  std::lock_guard<std::mutex> g(t.m);
  ASSERT_GE(t.samples.size(), 20u) << r.out;
  ASSERT_GE(t.t_open, 0) << "no FesCommand with the hand open was heard";
  duet::hrc::HoopGeometry hoop;
  hoop.d_coll = 0.05;  // config/tasks/hrc_ball_in_hoop.yaml
  const duet::dq::DualQuaternion x_task = calibrated_x_task();  // read once: the score and the exit's path use it
  const duet::hrc::TrialScore s = duet::hrc::score_trial(t.samples, t.t_open, x_task, hoop);
  std::printf("[ measured ] %s (%s): hand opened at %.2f s, entered the zone at %.2f s (%.1f mm in a %.0f mm zone, "
              "farthest after it %.1f mm), robot error %.4f, ball lands %.1f mm from the hoop's centre\n", backend[0] ? backend : "mixed", listen,
              s.t_open, s.t_enter, s.entry_gap * 1e3, hoop.d_coll * 1e3, s.farthest * 1e3, s.robot_error, s.miss * 1e3);
  if (!s.human_good)  // the path around the exit, for the mechanism
    for (const auto& m : t.samples)
      if (m.t >= s.t_enter - 0.2 && m.t <= s.t_left + 0.5)
        std::printf("    t %.2f s  gap %.1f mm\n", m.t, 1e3 * (duet::dq::translation(m.x_R * x_task).vec3() - duet::dq::translation(m.x_H).vec3()).norm());
  EXPECT_TRUE(s.human_good) << "entered the zone at " << s.t_enter << " s, left it at " << s.t_left << " s; farthest after entering "
                            << s.farthest << " m (zone " << hoop.d_coll << " m); the launch said (a stale planner, an expired "
                               "FES command — stimulation off, the forearm relaxes — would be here):\n" << r.out;
  EXPECT_TRUE(s.robot_role);
  EXPECT_TRUE(s.effective);
  EXPECT_TRUE(s.accomplished) << "miss " << s.miss;
  duet::testing::expect_lockstep_agrees(source_path("deployments/hrc_ball_in_hoop.yaml"), r.out,
                                        std::string("hrc_ball_in_hoop_") + (backend[0] ? backend : "mixed"));
}

// The deployment as written puts the person on Fast DDS and the planner on Cyclone DDS.
INSTANTIATE_TEST_SUITE_P(Vendors, BallInHoop,
                         ::testing::Values(std::make_tuple("cyclonedds", "", 32), std::make_tuple("cyclonedds", "cyclonedds", 33),
                                           std::make_tuple("fastdds", "fastdds", 34)),
                         [](const auto& i) { return std::string(std::get<1>(i.param)[0] ? std::get<1>(i.param) : "mixed"); });

TEST(BallInHoopDropout, NoPoseForOneSecondStopsTheRobotAndTheStimulationThenTheTaskResumes) {
  const int domain = 35;
  std::string person = slurp(source_path("config/components/hrc/ball_in_hoop_person.yaml"));
  person.replace(person.find("calibration: ../../calibration/"), 31, "calibration: " + source_path("config/calibration/"));
  person.replace(person.find("tracker: {noise_std: 0.0005, seed: 11}"), 38,
                 "tracker: {noise_std: 0.0005, seed: 11, dropouts: [{at_s: 1.5, for_s: 1.0}]}");
  const fs::path dir = duet::testing::scratch_dir("hrc");
  std::ofstream(dir / "person_dropout.yaml") << person;
  // The person's clock starts when the first reader of its hand matches: the test listens only once the planner
  // has been started, so that the dropout (at 1.5 s of that clock) falls within the reaching.
  Trial t;
  duet::testing::ChildProcess child({binary_path("tools/duet/duet"), "launch",
                                     deployment_copy("hrc_ball_in_hoop", (dir / "person_dropout.yaml").string()), "--all-hosts",
                                     "--until-task-done", "--domain", std::to_string(domain)});
  ASSERT_TRUE(child.wait_for_output("started planner", 60)) << child.output();
  Listener l("cyclonedds", domain, t);
  struct {
    int exit_code;
    std::string out;
    std::string err;
  } r{child.wait(240), child.output(), ""};
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("'human' reports a fault (tracker dropout"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("states fresh again"), std::string::npos) << r.out;
  std::lock_guard<std::mutex> g(t.m);
  // The gap in the hand's states: one of about a second (at 1.5 s of the person's own clock).
  double gap_from = -1, gap_to = -1;
  for (std::size_t i = 1; i < t.hand_times.size(); ++i)
    if (t.hand_times[i] - t.hand_times[i - 1] > 0.9) gap_from = t.hand_times[i - 1], gap_to = t.hand_times[i];
  ASSERT_GE(gap_from, 0) << "no gap in the hand's states";
  // 1 s without a pose, between two tracker samples 100 ms apart (the test's clock starts at the first sample it
  // heard, not at the person's own start: only the gap's length is compared).
  EXPECT_NEAR(gap_to - gap_from, 1.1, 0.15);
  EXPECT_NE(r.out.find("states fresh again: resuming phase 1"), std::string::npos) << "the dropout was not within reaching: " << r.out;
  // The robot: every command stamped inside the gap (after the planner noticed) is zero.
  int zero = 0, moving = 0;
  for (const auto& [at, speed] : t.robot)
    if (at > gap_from + 0.45 && at < gap_to) (speed == 0 ? zero : moving) += 1;
  EXPECT_GT(zero, 10);
  EXPECT_EQ(moving, 0);
  // The elbow: unstimulated during the gap, it can only relax (extend): the first angle after it is not larger.
  double before = -1, after = -1;
  for (const auto& [at, q] : t.elbow) {
    if (at <= gap_from + 1e-6) before = q;
    if (after < 0 && at >= gap_to - 1e-6) after = q;
  }
  ASSERT_GE(before, 0);
  ASSERT_GE(after, 0);
  EXPECT_LT(after, before) << "the elbow flexed while the FES should have been off";
  EXPECT_GE(t.t_open, 0) << "the task did not get as far as opening the hand";
}

// The robot hand's translation: the first and the last state heard.
struct Tip {
  std::mutex m;
  bool have{false};
  Eigen::Vector3d first, last;
};

class Teleoperation : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(Teleoperation, TheRobotHandMovesAsTheOperatorsHandInTheRobotsAxes_AlgorithmC1) {
  const auto [backend, domain] = GetParam();
  duet::mw::ParticipantOptions o;
  o.backend = duet::mw::parse_backend(backend);
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  Tip tip;
  duet::mw::Subscriber<duet::mw::KinematicState> arm(*p, "duet/hoap3/arm_right/state",
                                                     duet::mw::Qos{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 1, 0, 0});
  arm.on_sample([&tip](const duet::mw::KinematicState& s) {
    std::lock_guard<std::mutex> l(tip.m);
    const Eigen::Vector3d t = duet::dq::translation(s.pose.to_dq()).vec3();
    if (!tip.have) tip.first = t, tip.have = true;
    tip.last = t;
  });
  const std::string dep = source_path("deployments/hrc_teleoperation.yaml");
  const auto r = launch(dep, domain, backend);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 'robot follows 3' done"), std::string::npos) << r.out;
  std::lock_guard<std::mutex> l(tip.m);
  ASSERT_TRUE(tip.have);
  // The operator's hand ends 2 cm back, 2 cm right and 3 cm up of where it started, in the robot's axes (the
  // tracker sees it in its own, turned and tilted frame): so does the robot hand.
  const Eigen::Vector3d moved = tip.last - tip.first, expected(-0.02, -0.02, 0.03);
  std::printf("[ measured ] %s: robot hand moved (%.4f, %.4f, %.4f) m, the operator's (%.4f, %.4f, %.4f) m\n", backend, moved.x(),
              moved.y(), moved.z(), expected.x(), expected.y(), expected.z());
  EXPECT_LT((moved - expected).norm(), 3e-3);
  duet::testing::expect_lockstep_agrees(dep, r.out, std::string("hrc_teleoperation_") + backend);
}

INSTANTIATE_TEST_SUITE_P(Vendors, Teleoperation, ::testing::Values(std::make_pair("cyclonedds", 36), std::make_pair("fastdds", 37)),
                         [](const auto& i) { return std::string(i.param.first); });

class MirroredHandling : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(MirroredHandling, TheRobotMirrorsTheApproachThenKeepsTheGraspWhileThePersonCarries_5_7) {
  const auto [backend, domain] = GetParam();
  duet::mw::ParticipantOptions o;
  o.backend = duet::mw::parse_backend(backend);
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  std::mutex m;
  std::map<std::string, Eigen::Vector3d> at_phase_end;  // the relative translation of the last status of each phase
  Eigen::Vector3d last_rel = Eigen::Vector3d::Zero();
  std::string phase;
  duet::mw::Qos q = duet::mw::command_qos();
  q.depth = 1000;
  duet::mw::Subscriber<duet::mw::TaskStatus> status(*p, "duet/hoap3/planner/status", q);
  status.on_sample([&](const duet::mw::TaskStatus& s) {
    std::lock_guard<std::mutex> l(m);
    if (s.state != "running" && s.state != "done") return;
    if (!phase.empty() && s.phase != phase) at_phase_end[phase] = last_rel;
    phase = s.phase;
    last_rel = duet::dq::translation(s.x_r.to_dq()).vec3();
  });
  const std::string dep = source_path("deployments/hrc_mirrored_handling.yaml");
  const auto r = launch(dep, domain, backend);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("event 'grasp': task poses frozen at the measured relative pose"), std::string::npos) << r.out;
  std::lock_guard<std::mutex> l(m);
  at_phase_end[phase] = last_rel;
  ASSERT_TRUE(at_phase_end.count("meet at the object")) << r.out;
  ASSERT_TRUE(at_phase_end.count("hold together")) << r.out;
  // (5.7): the hand came 4 cm closer along x, so the hands are 0.15 − 2·0.04 = 0.07 m apart along the robot hand's z.
  const Eigen::Vector3d met = at_phase_end["meet at the object"];
  std::printf("[ measured ] %s: relative position at the grasp (%.4f, %.4f, %.4f) m, at the end (%.4f, %.4f, %.4f) m\n", backend,
              met.x(), met.y(), met.z(), at_phase_end["hold together"].x(), at_phase_end["hold together"].y(),
              at_phase_end["hold together"].z());
  EXPECT_NEAR(met.z(), 0.07, 4e-3);
  EXPECT_LT(met.head<2>().norm(), 4e-3);
  // Frozen: after carrying the object 2 cm aside and 2 cm up, the pair is as it was at the grasp.
  EXPECT_LT((at_phase_end["hold together"] - met).norm(), 5e-3);
  duet::testing::expect_lockstep_agrees(dep, r.out, std::string("hrc_mirrored_handling_") + backend);
}

INSTANTIATE_TEST_SUITE_P(Vendors, MirroredHandling, ::testing::Values(std::make_pair("cyclonedds", 38), std::make_pair("fastdds", 39)),
                         [](const auto& i) { return std::string(i.param.first); });

// The grasp from the command line of the running task: the task's "meet at the object" waits for the event
// `grasp`; the test sends `duet task event grasp` once the robot has met the hand (its status says so).
TEST(MirroredHandlingOperator, TheGraspComesFromDuetTaskEventAndFreezesXTask) {
  const int domain = 40;
  const fs::path dir = fs::temp_directory_path() / ("duet_hrc_event_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string task = slurp(source_path("config/tasks/hrc_mirrored_handling.yaml"));
  const std::string meet = "    tolerance: 4.0e-3\n    dwell_s: 0.3\n    on_done: [{event: grasp}]\n";
  ASSERT_NE(task.find(meet), std::string::npos);
  task.replace(task.find(meet), meet.size(), "    until: {event: grasp}\n");
  std::ofstream(dir / "task.yaml") << task;
  std::string planner = slurp(source_path("config/planner/hrc_mirrored_handling.yaml"));
  planner.replace(planner.find("task: ../tasks/hrc_mirrored_handling.yaml"), 41, "task: " + (dir / "task.yaml").string());
  std::ofstream(dir / "planner.yaml") << planner;
  std::string dep = slurp(source_path("deployments/hrc_mirrored_handling.yaml"));
  dep.replace(dep.find("../config/planner/hrc_mirrored_handling.yaml"), 44, (dir / "planner.yaml").string());
  std::size_t at;
  while ((at = dep.find("../config/")) != std::string::npos) dep.replace(at, 10, source_path("config/"));
  std::ofstream(dir / "deployment.yaml") << dep;
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Subscriber<duet::mw::TaskStatus> status(*p, "duet/hoap3/planner/status", duet::mw::command_qos());
  duet::testing::ChildProcess l({binary_path("tools/duet/duet"), "launch", (dir / "deployment.yaml").string(), "--all-hosts",
                                 "--until-task-done", "--domain", std::to_string(domain), "--backend", "cyclonedds"});
  // Await the robot at the object: the phase waiting for the event, its relative-position error below 4 mm.
  bool met = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  duet::mw::TaskStatus s;
  while (!met && std::chrono::steady_clock::now() < until)
    if (status.wait_for_data(100000000))
      while (status.take(s))
        met = met || (s.phase == "meet at the object" && !s.errors.empty() && s.errors[0].error_norm < 4e-3);
  ASSERT_TRUE(met) << l.output();
  const auto e = duet::testing::run_process({binary_path("tools/duet/duet"), "task", "event", "grasp", "--robot", "hoap3", "--domain",
                                            std::to_string(domain), "--backend", "cyclonedds"}, "", 30);
  EXPECT_EQ(e.exit_code, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("event 'grasp' sent on duet/hoap3/planner/event (1 reader(s))"), std::string::npos) << e.out;
  ASSERT_EQ(l.wait(120), 0) << l.output();
  EXPECT_NE(l.output().find("event 'grasp': task poses frozen at the measured relative pose"), std::string::npos) << l.output();
  EXPECT_NE(l.output().find("phase 'hold together' done"), std::string::npos) << l.output();
  // Bad input: a name that is not one, no planner to hear it.
  const auto bad = duet::testing::run_process({binary_path("tools/duet/duet"), "task", "event", "gr asp", "--robot", "hoap3"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("expected 1..64 of [A-Za-z0-9_]"), std::string::npos) << bad.err;
  const auto none = duet::testing::run_process({binary_path("tools/duet/duet"), "task", "event", "grasp", "--robot", "hoap3", "--domain",
                                               std::to_string(domain), "--backend", "cyclonedds", "--timeout", "1"});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("no planner reads duet/hoap3/planner/event within 1 s"), std::string::npos) << none.err;
  fs::remove_all(dir);
}

}  // namespace
