// SPDX-License-Identifier: Apache-2.0
// Constrained control (docs/constraints.md), hrc_keep_distance: the KUKA holds its tool while a tracked hand passes
// through that spot; the task's distance constraint keeps the tool d_safe = 0.10 m from the hand. The distance is
// measured the way anyone reading the recording would: every published arm state against the last hand sample
// published at or before its stamp. Under `duet sim` (and without the constraint, the comparison), then over DDS on
// each vendor — real processes from `duet launch`, recorded by an ordinary `duet record`. And kuka_joint_limits: a
// target beyond joint a3's limit, the limit as a vector-field inequality (q̇ >= η (q_min − q)) against the prioritized
// law's lock at the horizon. And mobile_pouring_constrained: the chapter-4 robot's task with both hands kept above a
// table top and the base off a wall ahead, hands composed from the published base, torso and arm states. And
// two_arm_crossing: two arms swap sides; their forearms — segments from the elbow frame each arm publishes to its
// tip — kept 0.05 m apart, measured from the published poses by sampling (not the planner's closed form); also with
// the arms simulated by MuJoCo.
// Domains 80-83, 151-152 and 154-156 (84-85 are physics_scenarios_test's, which may run beside it).
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "duet/bag/bag_tools.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "duet/testing/scratch.hpp"

namespace {

namespace fs = std::filesystem;
using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;

constexpr double kSafe = 0.10;

struct Stamped {
  std::int64_t stamp;
  Eigen::Vector3d p, elbow;  // the tip; the elbow frame the arm publishes (a hand sample: unused)
};

duet::dq::DualQuaternion dq_of(const nlohmann::json& x) {
  return {{x["w"], x["x"], x["y"], x["z"]}, {x["dw"], x["dx"], x["dy"], x["dz"]}};
}

Eigen::Vector3d translation_of(const nlohmann::json& x) {
  const duet::dq::DualQuaternion q{{x["w"], x["x"], x["y"], x["z"]}, {x["dw"], x["dx"], x["dy"], x["dz"]}};
  return duet::dq::translation(q).vec3();
}

struct Approach {
  double tool{1e9}, elbow{1e9};  // closest hand–tool and hand–elbow distances
  std::size_t compared{0};       // arm states with a hand sample before them
};

// The closest approaches from a recording of duet/kuka/arm/state (tip and elbow frame) and duet/kuka/human/state.
Approach closest_approach(const std::string& mcap) {
  std::ostringstream lines;
  duet::bag::export_jsonl(mcap, {"duet/kuka/arm/state", "duet/kuka/human/state"}, lines);
  std::vector<Stamped> arm, hand;
  std::istringstream in(lines.str());
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const auto& m = j["message"];
    const std::int64_t stamp = m["header"]["stamp_ns"];
    if (j["topic"] == "duet/kuka/arm/state") {
      EXPECT_EQ(m["frames"].size(), 1u) << "the arm publishes its elbow frame";
      if (m["frames"].empty()) continue;
      arm.push_back({stamp, translation_of(m["pose"]), translation_of(m["frames"][0]["pose"])});
    } else {
      hand.push_back({stamp, translation_of(m["hand"]), Eigen::Vector3d::Zero()});
    }
  }
  std::sort(hand.begin(), hand.end(), [](const Stamped& a, const Stamped& b) { return a.stamp < b.stamp; });
  Approach r;
  for (const Stamped& a : arm) {
    const auto after = std::upper_bound(hand.begin(), hand.end(), a.stamp, [](std::int64_t t, const Stamped& h) { return t < h.stamp; });
    if (after == hand.begin()) continue;
    r.tool = std::min(r.tool, (a.p - std::prev(after)->p).norm());
    r.elbow = std::min(r.elbow, (a.elbow - std::prev(after)->p).norm());
    ++r.compared;
  }
  return r;
}

std::string temp_file(const std::string& name) {
  return (duet::testing::scratch_dir("constraints") / name).string();
}

// Runs `deployment` under `duet sim` (backend "") or over DDS with `duet launch` beside an ordinary `duet record` of
// `topics`; returns the recording.
std::string run_recorded(const std::string& deployment, const std::vector<std::string>& topics, const std::string& backend = "",
                         int domain = 0) {
  const std::string file = temp_file(deployment + (backend.empty() ? "_sim" : "_" + backend) + ".mcap");
  const std::string dep = source_path("deployments/" + deployment + ".yaml");
  if (backend.empty()) {
    const auto r = duet::testing::run_process({binary_path("tools/duet/duet"), "sim", dep, "--until-task-done", "--record", file}, "", 120);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("task done"), std::string::npos) << r.out;
    return file;
  }
  std::vector<std::string> rec_args{binary_path("tools/duet/duet"), "record", "-o", file};
  rec_args.insert(rec_args.end(), topics.begin(), topics.end());
  rec_args.insert(rec_args.end(), {"--backend", backend, "--domain", std::to_string(domain), "--status-period", "0.5"});
  ChildProcess rec(rec_args);
  ChildProcess launch({binary_path("tools/duet/duet"), "launch", dep, "--all-hosts", "--until-task-done", "--domain", std::to_string(domain),
                       "--backend", backend});
  EXPECT_EQ(launch.wait(120), 0) << launch.output();
  EXPECT_NE(launch.output().find("task done"), std::string::npos) << launch.output();
  EXPECT_TRUE(rec.wait_for_output("record: matched " + topics.back(), 1)) << rec.output();
  rec.send_signal(SIGINT);
  EXPECT_EQ(rec.wait(30), 0) << rec.output();
  return file;
}

// A recording over DDS holds the whole motion: the first recorded state of each topic is at rest (before the planner
// moved anything) and at most 10 % of a topic's ticks are missing after it (best-effort states on a loaded machine).
// Counts of samples stood for this before and depended on when discovery matched the recorder: Fast DDS matched its
// reader of one arm 2.7 s after the others in a run here beside two busy loops (not traced; docs/recording.md),
// and that run's count of 16 758 came within 1 758 of a bound that a little more delay would have failed.
void expect_recorded_from_rest(const std::string& mcap, const std::vector<std::string>& topics) {
  std::ostringstream lines;
  duet::bag::export_jsonl(mcap, topics, lines);
  struct Seen {
    std::int64_t first_seq{-1}, last_seq{0};
    double first_speed{0};
    std::size_t count{0};
  };
  std::map<std::string, Seen> seen;
  std::istringstream in(lines.str());
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const auto& m = j["message"];
    Seen& t = seen[j["topic"]];
    const std::int64_t seq = m["header"]["seq"];
    if (t.first_seq < 0) {
      t.first_seq = seq;
      for (const auto& v : m["qdot"]) t.first_speed = std::max(t.first_speed, std::abs(v.get<double>()));
    }
    t.last_seq = std::max(t.last_seq, seq);
    ++t.count;
  }
  std::string summary;
  for (const std::string& topic : topics) {
    const Seen& t = seen[topic];
    ASSERT_GT(t.count, 0u) << mcap << ": nothing recorded on " << topic;
    EXPECT_LT(t.first_speed, 1e-3) << mcap << ": " << topic << " was recorded only from seq " << t.first_seq
                                   << ", already moving (|q̇| " << t.first_speed << "): the recorder matched it after the motion began";
    const auto ticks = static_cast<std::size_t>(t.last_seq - t.first_seq + 1);
    EXPECT_GE(t.count, ticks * 9 / 10) << mcap << ": " << topic << ": " << t.count << " of " << ticks << " ticks recorded";
    summary += (summary.empty() ? "" : ", ") + topic + " from tick " + std::to_string(t.first_seq) +
               (t.count < ticks ? " (" + std::to_string(ticks - t.count) + " missing)" : "");
  }
  std::printf("[ measured ] %s recorded %s\n", fs::path(mcap).filename().c_str(), summary.c_str());
}

const std::vector<std::string> kKeepDistanceTopics{"duet/kuka/arm/state", "duet/kuka/human/state"};

Approach simulated(const std::string& deployment) { return closest_approach(run_recorded(deployment, kKeepDistanceTopics)); }

TEST(KeepDistance, UnderSimTheToolAndElbowStayDSafeFromTheHandAndUnconstrainedTheyDoNot) {
  const Approach with = simulated("hrc_keep_distance");
  const Approach without = simulated("hrc_keep_distance_unconstrained");
  std::printf("[ measured ] duet sim: closest hand-tool / hand-elbow distance %.4f / %.4f m with the constraints (d_safe %.2f), "
              "%.4f / %.4f m without (%zu and %zu arm states)\n", with.tool, with.elbow, kSafe, without.tool, without.elbow, with.compared,
              without.compared);
  EXPECT_GT(with.compared, 20000u);
  EXPECT_GE(with.tool, kSafe - 1e-3);
  EXPECT_GE(with.elbow, kSafe - 1e-3);
  EXPECT_LT(without.tool, 0.02) << "the script brings the hand to the tool";
  EXPECT_LT(without.elbow, 0.02) << "and to the elbow";
}

class KeepDistanceOverDds : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(KeepDistanceOverDds, TheToolAndElbowStayDSafeFromTheHandAtEveryPublishedSample) {
  const auto [backend, domain] = GetParam();
  const std::string mcap = run_recorded("hrc_keep_distance", kKeepDistanceTopics, backend, domain);
  expect_recorded_from_rest(mcap, {"duet/kuka/arm/state"});
  const Approach r = closest_approach(mcap);
  std::printf("[ measured ] %s: closest hand-tool / hand-elbow distance %.4f / %.4f m over %zu published arm states (d_safe %.2f)\n",
              backend, r.tool, r.elbow, r.compared, kSafe);
  EXPECT_LT(r.tool, kSafe + 5e-3) << "the recording holds the hand's approach: the constraint bound";
  EXPECT_GE(r.tool, kSafe - 1e-3);
  EXPECT_GE(r.elbow, kSafe - 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Vendors, KeepDistanceOverDds, ::testing::Values(std::make_pair("cyclonedds", 80), std::make_pair("fastdds", 81)),
                         [](const auto& i) { return std::string(i.param.first); });

// Joint a3 (index 3) of the published states: position, velocity, lower limit.
struct JointRun {
  std::vector<double> q, qdot;
  std::vector<std::int64_t> seq;    // the arm's tick count: a recorder that lost samples leaves a gap here
  std::vector<std::int64_t> stamp;  // when the arm's loop woke for that tick (wall ns)
  double lower{0};
};

JointRun joint_run(const std::string& mcap) {
  std::ostringstream lines;
  duet::bag::export_jsonl(mcap, {"duet/kuka/arm/state"}, lines);
  JointRun r;
  std::istringstream in(lines.str());
  for (std::string line; std::getline(in, line);) {
    const auto m = nlohmann::json::parse(line)["message"];
    r.q.push_back(m["q"][3]);
    r.qdot.push_back(m["qdot"][3]);
    r.seq.push_back(m["header"]["seq"]);
    r.stamp.push_back(m["header"]["stamp_ns"]);
    r.lower = m["lower_limits"][3];
  }
  return r;
}

// No limit crossed by either law; the vector field slows the joint in proportion to its distance from the limit
// (q̇ >= −η (q − q_min), η = 5/s, against the gap of 20 ms before: the delay from state to applied command) and reaches it, where the lock stops the joint
// at once, short of the limit, from speed.
void expect_vfi_against_lock(const JointRun& vfi, const JointRun& lock, const std::string& where) {
  ASSERT_GT(vfi.q.size(), 3000u) << where;
  ASSERT_GT(lock.q.size(), 3000u) << where;
  EXPECT_NEAR(vfi.q.front(), -1.2, 1e-6) << where << ": recorded from before the motion";
  EXPECT_NEAR(lock.q.front(), -1.2, 1e-6) << where << ": recorded from before the motion";
  double worst_ratio = 0, vfi_jump = 0, lock_jump = 0, vfi_gap = 1e9, lock_gap = 1e9;
  std::size_t lost = 0;  // ticks the recorder missed (best-effort states on a loaded machine)
  // A velocity step is between two consecutive ticks of the arm: across a hole in the recording the velocity changed
  // over several ticks (a CI run: 0.57 rad/s across a hole of ~100 ms on Fast DDS, the arm itself smooth).
  const auto adjacent = [](const JointRun& r, std::size_t k) { return k > 0 && r.seq[k] == r.seq[k - 1] + 1; };
  // The 1 kHz arm loop itself late: in two clean-clone runs it got no CPU for 16.3 and 11.6 ms (ticks stamped
  // that far apart, no tick lost), once at normal priority and once at SCHED_FIFO 50 — SCHED_FIFO does not bound a wake-up
  // on this VM, whose kernel is built without preemption (PREEMPT_NONE: an RT thread waits for the kernel path
  // running on its CPU to end; not traced further). The planner's command of that moment then reached the arm
  // expired and it held still for a tick, as its gate must. That step is the machine's, not the field's: the
  // field's steps within kAfterStall ticks of one stamped more than 2 periods after its predecessor are left out,
  // counted and bounded.
  constexpr std::int64_t kLateNs = 2000000, kAfterStall = 10;
  std::int64_t stalled_until = -1, worst_stall = 0;
  std::size_t left_out = 0;
  std::size_t back = 0, jump_at = 0;
  for (std::size_t k = 0; k < vfi.q.size(); ++k) {
    if (adjacent(vfi, k) && vfi.stamp[k] - vfi.stamp[k - 1] > kLateNs) {
      stalled_until = vfi.seq[k] + kAfterStall;
      worst_stall = std::max(worst_stall, vfi.stamp[k] - vfi.stamp[k - 1]);
    }
    const bool beside_stall = vfi.seq[k] <= stalled_until;
    left_out += beside_stall ? 1 : 0;
    const double gap = vfi.q[k] - vfi.lower;
    vfi_gap = std::min(vfi_gap, gap);
    if (k > 0 && vfi.seq[k] > vfi.seq[k - 1]) lost += static_cast<std::size_t>(vfi.seq[k] - vfi.seq[k - 1] - 1);
    // The velocity in a state was computed from an earlier state (transport both ways, the planner's period): held
    // against the gap of 20 ticks (20 ms) before — the newest recorded state at most 20 ticks older — the most delay
    // this allows.
    while (back < k && vfi.seq[back + 1] <= vfi.seq[k] - 20) ++back;
    const double earlier = vfi.q[back] - vfi.lower;
    if (gap > 1e-3 && vfi.qdot[k] < 0) worst_ratio = std::max(worst_ratio, -vfi.qdot[k] / (5.0 * earlier));
    if (adjacent(vfi, k) && !beside_stall && gap < 0.3 && std::abs(vfi.qdot[k] - vfi.qdot[k - 1]) > vfi_jump) {  // near the limit
      vfi_jump = std::abs(vfi.qdot[k] - vfi.qdot[k - 1]);
      jump_at = k;
    }
  }
  for (std::size_t k = 0; k < lock.q.size(); ++k) {
    lock_gap = std::min(lock_gap, lock.q[k] - lock.lower);
    if (adjacent(lock, k) && lock.q[k] - lock.lower < 0.3) lock_jump = std::max(lock_jump, std::abs(lock.qdot[k] - lock.qdot[k - 1]));
  }
  if (lost > 0) std::printf("[ measured ] %s: the recording missed %zu of the arm's ticks (velocity steps taken between adjacent ticks only)\n", where.c_str(), lost);
  if (left_out > 0)
    std::printf("[ measured ] %s: the arm's loop was late by up to %.1f ms; the field's steps of %zu ticks beside it left out\n", where.c_str(),
                static_cast<double>(worst_stall) * 1e-6, left_out);
  EXPECT_LE(left_out * 50, vfi.q.size()) << where << ": the arm's loop was late too often to judge the field (" << left_out << " ticks)";
  if (jump_at > 0)
    std::printf("[ measured ] %s: the field's largest step at tick %lld: q̇ %.4f -> %.4f rad/s, %.4f rad from the limit\n", where.c_str(),
                static_cast<long long>(vfi.seq[jump_at]), vfi.qdot[jump_at - 1], vfi.qdot[jump_at], vfi.q[jump_at] - vfi.lower);
  std::printf("[ measured ] %s: qp + VFI closest %.5f rad to a3's limit, peak |q̇|/(η gap 20 ms before) %.3f, largest velocity step within 0.3 rad "
              "of it %.3f rad/s; prioritized lock closest %.4f rad, largest step %.3f rad/s\n", where.c_str(), vfi_gap, worst_ratio, vfi_jump, lock_gap,
              lock_jump);
  EXPECT_GE(vfi_gap, -1e-9) << where << ": the VFI crossed the limit";
  EXPECT_GE(lock_gap, -1e-9) << where << ": the lock crossed the limit";
  EXPECT_LT(vfi_gap, 5e-3) << where << ": the VFI lets the joint reach its limit";
  EXPECT_LE(worst_ratio, 1.0 + 1e-6) << where << ": q̇ >= −η (q − q_min) of the state 20 ms before";
  EXPECT_GT(lock_gap, 0.03) << where << ": the lock stops short";
  EXPECT_GT(lock_jump, 5 * vfi_jump) << where << ": the lock stops from speed, the field does not";
}

TEST(JointLimits, UnderSimTheVectorFieldReachesTheLimitSmoothlyAndTheLockStopsShort) {
  expect_vfi_against_lock(joint_run(run_recorded("kuka_joint_limits", {})), joint_run(run_recorded("kuka_joint_limits_lock", {})), "duet sim");
}

class JointLimitsOverDds : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(JointLimitsOverDds, TheVectorFieldReachesTheLimitSmoothlyAndTheLockStopsShort) {
  const auto [backend, domain] = GetParam();
  const std::vector<std::string> topics{"duet/kuka/arm/state"};
  expect_vfi_against_lock(joint_run(run_recorded("kuka_joint_limits", topics, backend, domain)),
                          joint_run(run_recorded("kuka_joint_limits_lock", topics, backend, domain)), backend);
}

INSTANTIATE_TEST_SUITE_P(Vendors, JointLimitsOverDds, ::testing::Values(std::make_pair("cyclonedds", 82), std::make_pair("fastdds", 83)),
                         [](const auto& i) { return std::string(i.param.first); });

// Per arm state: the two hands' and elbows' heights (base ⊗ torso mount ⊗ torso ⊗ arm or its elbow frame, the planner
// file's chain) and the base's x, each from the last sample of its topic at or before the arm state's stamp.
struct PouringRun {
  double lowest_hand{1e9}, lowest_elbow{1e9}, base_x_max{-1e9}, base_x_end{0};
  std::size_t samples{0};
};

PouringRun pouring_run(const std::string& mcap) {
  namespace dq = duet::dq;
  std::ostringstream lines;
  const std::string r = "duet/chapter4/";
  duet::bag::export_jsonl(mcap, {r + "base/state", r + "torso/state", r + "arm_left/state", r + "arm_right/state"}, lines);
  std::map<std::string, std::vector<std::pair<std::int64_t, dq::DualQuaternion>>> poses;  // "…/elbow": the arms' frames
  std::istringstream in(lines.str());
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const auto& m = j["message"];
    const std::int64_t stamp = m["header"]["stamp_ns"];
    poses[j["topic"]].push_back({stamp, dq_of(m["pose"])});
    const std::string topic = j["topic"];
    if (topic.find("/arm_") != std::string::npos) {
      EXPECT_EQ(m["frames"].size(), 1u) << topic << ": the arm publishes its elbow frame";
      if (!m["frames"].empty()) poses[topic + "/elbow"].push_back({stamp, dq_of(m["frames"][0]["pose"])});
    }
  }
  const auto at = [&](const std::string& topic, std::int64_t stamp) {
    const auto& v = poses[r + topic];
    auto it = std::upper_bound(v.begin(), v.end(), stamp, [](std::int64_t t, const auto& p) { return t < p.first; });
    return it == v.begin() ? v.front().second : std::prev(it)->second;
  };
  const dq::DualQuaternion torso_mount{{1, 0, 0, 0}, {0, 0, 0, 0.175}};  // config/planner/mobile_pouring.yaml
  PouringRun out;
  for (const auto& [stamp, left] : poses[r + "arm_left/state"]) {
    const dq::DualQuaternion base = at("base/state", stamp), chest = base * torso_mount * at("torso/state", stamp);
    out.lowest_hand = std::min({out.lowest_hand, dq::translation(chest * left).vec3().z(), dq::translation(chest * at("arm_right/state", stamp)).vec3().z()});
    out.lowest_elbow = std::min({out.lowest_elbow, dq::translation(chest * at("arm_left/state/elbow", stamp)).vec3().z(),
                                 dq::translation(chest * at("arm_right/state/elbow", stamp)).vec3().z()});
    out.base_x_max = std::max(out.base_x_max, dq::translation(base).vec3().x());
    out.base_x_end = dq::translation(base).vec3().x();
    ++out.samples;
  }
  return out;
}

const std::vector<std::string> kPouringTopics{"duet/chapter4/base/state", "duet/chapter4/torso/state", "duet/chapter4/arm_left/state",
                                              "duet/chapter4/arm_right/state"};

// The table top at z = 0.78 m with d_safe 0.02 for hands and elbows, the wall at x = 2.37 m with d_safe 0.3 (the task file).
void expect_pouring_constrained(const PouringRun& r, const std::string& where) {
  std::printf("[ measured ] %s: lowest hand %.5f m, lowest elbow %.5f m (>= 0.80), base x at most %.5f m (<= 2.07), %zu arm states\n",
              where.c_str(), r.lowest_hand, r.lowest_elbow, r.base_x_max, r.samples);
  EXPECT_GE(r.lowest_hand, 0.80 - 1e-3) << where;
  EXPECT_GE(r.lowest_elbow, 0.80 - 1e-3) << where;
  EXPECT_LE(r.base_x_max, 2.07 + 1e-3) << where;
  EXPECT_LT(r.lowest_elbow, 0.80 + 5e-3) << where << ": an elbow came down to the table (the constraint bound)";
  EXPECT_GT(r.base_x_max, 2.07 - 5e-3) << where << ": the base came up to the wall's bound";
  EXPECT_GT(r.base_x_end, 2.0) << where << ": the base followed the person up to the wall";
}

TEST(MobilePouringConstrained, UnderSimTheTaskCompletesWithTheHandsAboveTheTableAndTheBaseOffTheWall) {
  const std::string mcap = run_recorded("mobile_pouring_constrained", kPouringTopics);
  const PouringRun with = pouring_run(mcap);
  expect_pouring_constrained(with, "duet sim");
  // The plot script of docs/constraints.md reads the same from the recording's export.
  const auto exported = duet::testing::run_process({binary_path("tools/duet/duet"), "bag", "export", mcap}, "", 60);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  const std::string jsonl = temp_file("mobile_pouring_constrained.jsonl");
  std::ofstream(jsonl) << exported.out;
  const auto script = duet::testing::run_process({"python3", source_path("tools/constraints/table_heights.py"), "sim=" + jsonl}, "", 120);
  ASSERT_EQ(script.exit_code, 0) << script.err;
  char expected[96];
  std::snprintf(expected, sizeof expected, "lowest elbow %.5f m", with.lowest_elbow);
  EXPECT_NE(script.out.find(expected), std::string::npos) << script.out << " (expected " << expected << ")";
  const PouringRun without = pouring_run(run_recorded("mobile_pouring", kPouringTopics));
  std::printf("[ measured ] duet sim, mobile_pouring unconstrained: lowest hand %.4f m, lowest elbow %.4f m, base x up to %.4f m\n",
              without.lowest_hand, without.lowest_elbow, without.base_x_max);
  EXPECT_LT(without.lowest_elbow, 0.80 - 1e-3) << "unconstrained, an elbow sinks below where the table allows";
  EXPECT_GT(without.base_x_max, 2.07) << "unconstrained, the base goes closer to the wall than the constraint allows";
}

class MobilePouringConstrainedOverDds : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(MobilePouringConstrainedOverDds, TheTaskCompletesWithTheHandsAboveTheTableAndTheBaseOffTheWall) {
  const auto [backend, domain] = GetParam();
  const std::string mcap = run_recorded("mobile_pouring_constrained", kPouringTopics, backend, domain);
  expect_recorded_from_rest(mcap, kPouringTopics);
  expect_pouring_constrained(pouring_run(mcap), backend);
}

INSTANTIATE_TEST_SUITE_P(Vendors, MobilePouringConstrainedOverDds,
                         ::testing::Values(std::make_pair("cyclonedds", 151), std::make_pair("fastdds", 152)),
                         [](const auto& i) { return std::string(i.param.first); });


// two_arm_crossing: the two forearms from the published states — the elbow frame and the tip of each arm, put in the
// robot's frame by the planner file's mounts — every left state against the right's last state at or before it.
const std::vector<std::string> kCrossingTopics{"duet/crossing/arm_left/state", "duet/crossing/arm_right/state"};

struct Forearm {
  std::int64_t stamp;
  Eigen::Vector3d elbow, tip;
};


// Closest distance of two segments by sampling the first (2000 steps) and projecting onto the second.
double sampled_segment_distance(const Forearm& a, const Forearm& b) {
  const Eigen::Vector3d v = b.tip - b.elbow;
  double best = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    const Eigen::Vector3d p = a.elbow + (k / 2000.0) * (a.tip - a.elbow);
    const double t = std::clamp((p - b.elbow).dot(v) / v.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p - (b.elbow + t * v)).norm());
  }
  return best;
}

std::pair<double, std::size_t> forearm_closest(const std::string& mcap) {
  const duet::dq::DualQuaternion mount_left = duet::dq::from_translation(Eigen::Vector3d(0, 0.3, 0));
  const duet::dq::DualQuaternion mount_right = duet::dq::from_translation(Eigen::Vector3d(0, -0.3, 0));
  std::ostringstream lines;
  duet::bag::export_jsonl(mcap, kCrossingTopics, lines);
  std::vector<Forearm> left, right;
  std::istringstream in(lines.str());
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    const auto& m = j["message"];
    const bool is_left = j["topic"] == kCrossingTopics[0];
    const duet::dq::DualQuaternion& mount = is_left ? mount_left : mount_right;
    EXPECT_EQ(m["frames"].size(), 1u) << "each state carries the elbow frame";
    if (m["frames"].empty()) continue;
    EXPECT_EQ(m["frames"][0]["name"], "elbow");
    (is_left ? left : right)
        .push_back({m["header"]["stamp_ns"], duet::dq::translation(mount * dq_of(m["frames"][0]["pose"])).vec3(),
                    duet::dq::translation(mount * dq_of(m["pose"])).vec3()});
  }
  std::sort(right.begin(), right.end(), [](const Forearm& a, const Forearm& b) { return a.stamp < b.stamp; });
  double closest = 1e9;
  std::size_t compared = 0;
  for (const Forearm& a : left) {
    const auto after = std::upper_bound(right.begin(), right.end(), a.stamp, [](std::int64_t t, const Forearm& r) { return t < r.stamp; });
    if (after == right.begin()) continue;
    closest = std::min(closest, sampled_segment_distance(a, *std::prev(after)));
    ++compared;
  }
  return {closest, compared};
}

TEST(TwoArmCrossing, UnderSimTheForearmsStayApartAndUnconstrainedTheyPassThroughEachOther) {
  const auto [with, n_with] = forearm_closest(run_recorded("two_arm_crossing", kCrossingTopics));
  const auto [without, n_without] = forearm_closest(run_recorded("two_arm_crossing_unconstrained", kCrossingTopics));
  std::printf("[ measured ] duet sim: closest forearm distance %.5f m with the constraint (d_safe 0.05), %.5f m without "
              "(%zu and %zu left-arm states)\n", with, without, n_with, n_without);
  EXPECT_GT(n_with, 2000u);
  EXPECT_GE(with, 0.05 - 1e-3);
  EXPECT_LT(without, 0.02) << "the hands' straight ways pass the forearms through each other";
}

class TwoArmCrossingOverDds : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(TwoArmCrossingOverDds, TheForearmsStayApartAtEveryPublishedSample) {
  const auto [backend, domain] = GetParam();
  const std::string mcap = run_recorded("two_arm_crossing", kCrossingTopics, backend, domain);
  expect_recorded_from_rest(mcap, kCrossingTopics);
  const auto [closest, compared] = forearm_closest(mcap);
  std::printf("[ measured ] %s: closest forearm distance %.5f m (d_safe 0.05) over %zu left-arm states\n", backend, closest, compared);
  EXPECT_LT(closest, 0.05 + 5e-3) << "the recording holds the crossing: the constraint bound";
  EXPECT_GE(closest, 0.05 - 1e-3);
}

// The same task with the arms simulated by MuJoCo (deployments/two_arm_crossing_mujoco.yaml): joint servos, masses,
// gravity between the command and the published state. Domain 156.
TEST(TwoArmCrossingUnderMujoco, TheForearmsStayApartAndTheTaskCompletes) {
  const std::string mcap = run_recorded("two_arm_crossing_mujoco", kCrossingTopics, "cyclonedds", 156);
  expect_recorded_from_rest(mcap, kCrossingTopics);
  const auto [closest, compared] = forearm_closest(mcap);
  std::printf("[ measured ] MuJoCo world, Cyclone DDS: closest forearm distance %.5f m (d_safe 0.05) over %zu left-arm states\n",
              closest, compared);
  EXPECT_LT(closest, 0.05 + 5e-3) << "the recording holds the crossing: the constraint bound";
  EXPECT_GE(closest, 0.05 - 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Vendors, TwoArmCrossingOverDds, ::testing::Values(std::make_pair("cyclonedds", 154), std::make_pair("fastdds", 155)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
