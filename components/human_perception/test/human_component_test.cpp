// SPDX-License-Identifier: Apache-2.0
// `duet_human_perception` with its three drivers swapped by configuration: a scripted walking person, a
// replayed tracker log, and the FES-actuated elbow of chapter 5. Real processes, real DDS. Domains 200-209.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "duet/kin/serial_chain.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace duet {
namespace {

using duet::testing::ChildProcess;

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
std::string exe() { return duet::testing::binary_path("components/human_perception/duet_human_perception"); }

struct Human {
  std::string dir;
  std::unique_ptr<ChildProcess> proc;
  std::unique_ptr<mw::Participant> p;
  std::unique_ptr<mw::Subscriber<mw::HumanState>> state;
  std::unique_ptr<mw::Publisher<mw::FesCommand>> fes;
  Human(const std::string& yaml, int domain, const std::string& extra_file = "", const std::string& extra_text = "") {
    dir = (std::filesystem::temp_directory_path() / ("duet_human_" + std::to_string(getpid()) + "_" + std::to_string(domain))).string();
    std::filesystem::create_directories(dir);
    if (!extra_file.empty()) std::ofstream(dir + "/" + extra_file) << extra_text;
    std::ofstream(dir + "/human.yaml") << "robot_name: testbot\ndds: {backend: fastdds, domain: " << domain << ", interface: lo}\n" << yaml;
    mw::ParticipantOptions o;
    o.backend = mw::Backend::kCycloneDds;  // the other vendor than the component
    o.domain = domain;
    o.interface = "lo";
    p = mw::Participant::create(o);
    mw::Qos q = mw::state_qos(100000000);
    q.depth = 100;  // keep every sample: the tests count them
    state = std::make_unique<mw::Subscriber<mw::HumanState>>(*p, "duet/testbot/human/state", q);
    fes = std::make_unique<mw::Publisher<mw::FesCommand>>(*p, "duet/testbot/human/fes", mw::command_qos());
    proc = std::make_unique<ChildProcess>(std::vector<std::string>{exe(), dir + "/human.yaml"});
  }
  ~Human() {
    proc->send_signal(SIGTERM);
    proc->wait(10);
    std::filesystem::remove_all(dir);
  }
  // Every sample received within `seconds`.
  std::vector<mw::HumanState> collect(double seconds) {
    std::vector<mw::HumanState> v;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    mw::HumanState s;
    while (std::chrono::steady_clock::now() < end) {
      if (state->wait_for_data(50000000))
        while (state->take(s)) v.push_back(s);
    }
    return v;
  }
};

Vector3d hand_position(const mw::HumanState& s) { return dq::translation(s.hand.to_dq()).vec3(); }

TEST(HumanPerception, ScriptedPersonWalksThenStopsAtTheTrackersRate_Chapter4) {
  Human h("driver: sim\nrate_hz: 10\nsim: {start: [2.0, 0.0, pi], goal: [1.0, 0.0], walk_speed: 0.5}\n", 200);
  const auto v = h.collect(3.5);
  ASSERT_GE(v.size(), 20u) << h.proc->output();
  EXPECT_LE(v.size(), 45u);  // about 10 Hz
  // The person faces −x, so the hand (0.3 ahead) is at person_x − 0.3; it ends at 1.0 − 0.3.
  EXPECT_GT(hand_position(v.front()).x(), 1.0);
  EXPECT_NEAR(hand_position(v.back()).x(), 0.7, 1e-9);
  EXPECT_NEAR(hand_position(v.back()).z(), 1.0, 1e-9);
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_LE(hand_position(v[i]).x(), hand_position(v[i - 1]).x() + 1e-12);
  EXPECT_TRUE(v.back().has_elbow);
  EXPECT_EQ(v.back().header.frame_id, "world");
}

TEST(HumanPerception, ReplayPlaysTheLogAtItsOwnTimes) {
  std::string csv = "t,w,x,y,z,dw,dx,dy,dz\n";
  for (int i = 0; i < 5; ++i) csv += std::to_string(0.1 * i) + ",1,0,0,0,0," + std::to_string(0.05 * i) + ",0.1,0.2\n";
  Human h("driver: replay\nrate_hz: 100\nreplay: {file: log.csv}\n", 201, "log.csv", csv);
  const auto v = h.collect(2.0);
  // One per log line, none invented. The first may go out before this best-effort reader is matched (the
  // replay starts at once), so the check is by sequence number: sample seq k carries log line k.
  ASSERT_GE(v.size(), 3u) << h.proc->output();
  ASSERT_LE(v.size(), 5u) << h.proc->output();
  EXPECT_EQ(v.back().header.seq, 5u);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double line = static_cast<double>(v[i].header.seq - 1);
    if (i > 0) {
      EXPECT_EQ(v[i].header.seq, v[i - 1].header.seq + 1);
    }
    EXPECT_NEAR(hand_position(v[i]).x(), 0.1 * line, 1e-12);  // p = 2 D P*
  }
  // Published at the log's times: consecutive stamps ~100 ms apart.
  const double dt = static_cast<double>(v.back().header.stamp_ns - v.front().header.stamp_ns) /
                    (1e9 * static_cast<double>(v.back().header.seq - v.front().header.seq));
  EXPECT_GT(dt, 0.07);
  EXPECT_LT(dt, 0.2);
}

TEST(HumanPerception, FesArmFlexesUnderStimulationButOnlyRelaxesPassively_Chapter5) {
  Human h("driver: fes_arm\nrate_hz: 100\nfes_arm: {initial_angle: 0.2}\n", 202);
  for (int i = 0; i < 200 && h.fes->status().matched_readers < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(h.fes->status().matched_readers, 1);
  const auto send = [&](double angle, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::uint64_t seq = 0;
    while (std::chrono::steady_clock::now() < end) {
      mw::FesCommand c;
      c.header.seq = ++seq;
      c.elbow_flexion_angle = angle;
      c.valid_until_ns = wall_ns() + 200000000;
      h.fes->publish(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
    }
  };
  send(1.2, 3.0);
  auto v = h.collect(0.3);
  ASSERT_FALSE(v.empty());
  const double flexed = v.back().arm_q.at(0);
  EXPECT_NEAR(flexed, 1.2, 0.1) << "PI reaches the flexion target";
  // Ask for extension: the biceps cannot push, the arm only relaxes (rate 0.5/s): after 1 s it is well above 0.2.
  send(0.2, 1.0);
  v = h.collect(0.2);
  const double after = v.back().arm_q.at(0);
  EXPECT_LT(after, flexed - 0.05);
  EXPECT_GT(after, 0.2 + 0.3);
  // The published 1-DOF Jacobian is the derivative of the hand pose (table 5: a = 0.3), checked against the model.
  const mw::HumanState& s = v.back();
  ASSERT_EQ(s.arm_jacobian.size(), 8u);
  const kin::SerialChain forearm = kin::SerialChain::from_dh("forearm", {kin::DhRow{0, 0, 0.3, 0, kin::JointType::kRevolute}},
                                                             kin::DhConvention::kStandard, s.elbow.to_dq());
  const Eigen::Matrix<double, 1, 1> q(s.arm_q[0]);
  EXPECT_TRUE(duet::testing::compare_dq(s.hand.to_dq(), forearm.fkm(q), 1e-12));
  EXPECT_TRUE(duet::testing::compare_matrices(Eigen::Map<const Vector8d>(s.arm_jacobian.data()),
                                              Vector8d(forearm.pose_jacobian(q).col(0)), 1e-12));
}

// Issue #11, class 4: one commander of the person's muscles. The first writer holds the elbow at 0.6 rad; a second
// writer asking for 2.0 rad at the same time is refused and the arm stays with the owner.
TEST(HumanPerception, ASecondFesCommanderIsRefused) {
  Human h("driver: fes_arm\nrate_hz: 100\nfes_arm: {initial_angle: 0.2}\n", 208);
  mw::ParticipantOptions o;
  o.domain = 208;
  o.interface = "lo";
  auto p2 = mw::Participant::create(o);
  mw::Publisher<mw::FesCommand> second(*p2, "duet/testbot/human/fes", mw::command_qos());
  for (int i = 0; i < 200 && (h.fes->status().matched_readers < 1 || second.status().matched_readers < 1); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_GE(second.status().matched_readers, 1);
  std::uint64_t seq = 0;
  const auto send = [&](bool both, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      mw::FesCommand c;
      c.header.seq = ++seq;
      c.valid_until_ns = wall_ns() + 200000000;
      c.elbow_flexion_angle = 0.6;
      h.fes->publish(c);
      if (both) {
        c.elbow_flexion_angle = 2.0;
        second.publish(c);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
    }
  };
  // The owner's stream is established first: the elbow flexes towards 0.6 rad.
  for (int i = 0; i < 20; ++i) {
    send(false, 0.25);
    const auto v = h.collect(0.05);
    if (!v.empty() && v.back().arm_q.at(0) > 0.3) break;
  }
  send(true, 3.0);
  const auto v = h.collect(0.3);
  ASSERT_FALSE(v.empty());
  EXPECT_NEAR(v.back().arm_q.at(0), 0.6, 0.1) << "the owner's target, not the second commander's";
  EXPECT_TRUE(h.proc->wait_for_output("rejected: from a second commander", 5)) << h.proc->output();
}

TEST(HumanPerception, BadConfigurationNamesTheField) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_human_cfg_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.csv") << "0,1,0,0,0,0,0,0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robot_name: r\ndriver: kinect\n", "driver: unknown driver 'kinect' (known: sim, replay, fes_arm, natnet)"},
      {"robot_name: r\nsim: {start: [1, 2]}\n", "sim.start: has 2 entries, expected 3"},
      {"robot_name: r\ndriver: replay\nreplay: {file: bad.csv}\n", "bad.csv:1: has 8 values, expected 9"},
      {"robot_name: r\ndriver: replay\nreplay: {file: none.csv}\n", "none.csv: cannot open"},
      {"robot_name: r\ndriver: fes_arm\nfes_arm: {elbow_pose: [2, 0, 0, 0, 0, 0, 0, 0]}\n", "fes_arm.elbow_pose: expected a unit"},
      {"robot_name: r\nrate_hz: -3\n", "rate_hz: -3"},
  };
  for (const auto& [yaml, expected] : cases) {
    std::ofstream(dir + "/human.yaml") << yaml;
    const auto r = duet::testing::run_process({exe(), dir + "/human.yaml"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace duet
