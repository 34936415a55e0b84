// SPDX-License-Identifier: Apache-2.0
// `duet_base_odometry` as deployed: holonomic vs differential by configuration, published x/J against
// libs/kinematics, commands executed (the differential base cannot move sideways), bad configs. Domains 195-198.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "duet/kin/mobile_base.hpp"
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

struct BaseUnderTest {
  std::string dir, config;
  std::unique_ptr<ChildProcess> proc;
  std::unique_ptr<mw::Participant> p;
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Subscriber<mw::BaseOdometry>> odom;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> cmd;
  std::unique_ptr<mw::Subscriber<mw::ComponentHealth>> health;
  BaseUnderTest(const std::string& yaml, const std::string& backend, const std::string& test_backend, int domain) {
    dir = (std::filesystem::temp_directory_path() / ("duet_base_" + std::to_string(getpid()) + "_" + std::to_string(domain))).string();
    std::filesystem::create_directories(dir);
    config = dir + "/base.yaml";
    std::ofstream(config) << "robot_name: testbot\nrate_hz: 500\ncommand_timeout_s: 0.1\ndds: {backend: " << backend
                          << ", domain: " << domain << ", interface: lo}\n"
                          << yaml;
    mw::ParticipantOptions o;
    o.backend = mw::parse_backend(test_backend);
    o.domain = domain;
    o.interface = "lo";
    p = mw::Participant::create(o);
    state = std::make_unique<mw::Subscriber<mw::KinematicState>>(*p, "duet/testbot/base/state", mw::state_qos(2000000));
    odom = std::make_unique<mw::Subscriber<mw::BaseOdometry>>(*p, "duet/testbot/base/odometry", mw::state_qos(2000000));
    cmd = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*p, "duet/testbot/base/command", mw::command_qos());
    health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(*p, "duet/testbot/base/health", mw::command_qos());
    proc = std::make_unique<ChildProcess>(
        std::vector<std::string>{duet::testing::binary_path("components/base_odometry/duet_base_odometry"), config});
  }
  ~BaseUnderTest() {
    proc->send_signal(SIGTERM);
    proc->wait(10);
    std::filesystem::remove_all(dir);
  }
  mw::KinematicState latest() {
    mw::KinematicState s;
    for (int i = 0; i < 200; ++i)
      if (state->wait_for_data(100000000) && state->take_latest(s)) return s;
    ADD_FAILURE() << "no state\n" << proc->output();
    return s;
  }
  double window = 0;  // how long the last drive() really sent commands (s)
  void drive(std::vector<double> u, int ms) {
    const auto t_first = std::chrono::steady_clock::now();
    for (int i = 0; i * 20 < ms; ++i) {
      mw::JointVelocityCommand c;
      c.target = "base";
      c.qdot = u;
      c.valid_until_ns = wall_ns() + 100000000;
      cmd->publish(c);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
    }
    window = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_first).count();
    std::this_thread::sleep_for(std::chrono::milliseconds(250));  // > timeout: the base has stopped
  }
  // Until the base's health counts an accepted (zero) command, its reader may not know our writer yet.
  bool matched() {
    for (int i = 0; i < 400 && cmd->status().matched_readers < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    const std::size_t n = latest().qdot.size();
    mw::ComponentHealth h;
    for (int i = 0; i < 100; ++i) {
      for (int k = 0; k < 5; ++k) {
        mw::JointVelocityCommand c;
        c.target = "base";
        c.qdot.assign(n, 0.0);
        c.valid_until_ns = wall_ns() + 100000000;
        cmd->publish(c);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
      }
      while (health->take(h)) {
      }
      if (h.commands_accepted > 0) return true;
    }
    return false;
  }
};

template <typename Model>
void expect_matches(const mw::KinematicState& s, const Model& m) {
  ASSERT_EQ(s.q.size(), 3u);
  const Eigen::Vector3d q(s.q[0], s.q[1], s.q[2]);
  EXPECT_TRUE(duet::testing::compare_dq(s.pose.to_dq(), m.fkm(q), 1e-15));
  const Jacobian8 J = m.pose_jacobian(q);
  ASSERT_EQ(s.jacobian.size(), static_cast<std::size_t>(8 * J.cols()));
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < J.cols(); ++c) EXPECT_EQ(s.jacobian[static_cast<std::size_t>(r * J.cols() + c)], J(r, c));
}

TEST(BaseOdometry, HolonomicBaseMovesInAnyDirection_Eq4_11) {
  BaseUnderTest b("kind: holonomic\ninitial_pose: [1.0, 2.0, 0.5]\n", "fastdds", "cyclonedds", 195);
  const mw::KinematicState s0 = b.latest();
  expect_matches(s0, kin::HolonomicBase{});
  EXPECT_NEAR(s0.q[0], 1.0, 1e-12);
  ASSERT_TRUE(b.matched());
  b.drive({0.0, 0.4, 0.0}, 500);  // straight sideways in the world
  const mw::KinematicState s1 = b.latest();
  expect_matches(s1, kin::HolonomicBase{});
  EXPECT_NEAR(s1.q[0], 1.0, 1e-9);
  EXPECT_GT(s1.q[1] - 2.0, 0.4 * (b.window - 0.02) * 0.6) << b.window;
  EXPECT_LT(s1.q[1] - 2.0, 0.4 * (b.window + 0.1) + 0.01) << b.window;
  EXPECT_NEAR(s1.q[2], 0.5, 1e-9);
}

TEST(BaseOdometry, DifferentialBaseDrivesAndTurnsButNeverSlidesSideways_Eq4_12) {
  BaseUnderTest b("kind: differential\nwheel_radius: 0.1\nhalf_track: 0.2\n", "cyclonedds", "fastdds", 196);
  const kin::DifferentialDriveBase model(0.1, 0.2);
  const mw::KinematicState s0 = b.latest();
  expect_matches(s0, model);
  ASSERT_TRUE(b.matched());
  b.drive({4.0, 4.0}, 500);  // both wheels: straight ahead along x (heading 0) at 0.4 m/s
  mw::KinematicState s1 = b.latest();
  expect_matches(s1, model);
  EXPECT_GT(s1.q[0], 0.4 * (b.window - 0.02) * 0.6) << b.window;
  EXPECT_NEAR(s1.q[1], 0.0, 1e-9);
  EXPECT_NEAR(s1.q[2], 0.0, 1e-9);
  b.drive({2.0, -2.0}, 400);  // turn on the spot: φ̇ = r(ω_r − ω_l)/(2b) = 1 rad/s
  const mw::KinematicState s2 = b.latest();
  EXPECT_NEAR(s2.q[0], s1.q[0], 1e-9);
  EXPECT_NEAR(s2.q[1], s1.q[1], 1e-9);
  EXPECT_GT(s2.q[2], 1.0 * (b.window - 0.02) * 0.6) << b.window;
  // A holonomic-style command (3 inputs) is rejected: the base holds still.
  b.drive({0.0, 0.4, 0.0}, 200);
  const mw::KinematicState s3 = b.latest();
  EXPECT_NEAR(s3.q[0], s2.q[0], 1e-9);
  EXPECT_NEAR(s3.q[1], s2.q[1], 1e-9);
  EXPECT_TRUE(b.proc->wait_for_output("qdot has 3 entries, expected 2", 10)) << b.proc->output();
  mw::BaseOdometry o;
  ASSERT_TRUE(b.odom->wait_for_data(2000000000) && b.odom->take_latest(o));
  EXPECT_EQ(o.wheel_rates.size(), 2u);
}

TEST(BaseOdometry, BadConfigurationNamesTheField) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_base_cfg_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robot_name: r\nkind: tracked\n", "kind: 'tracked', expected holonomic or differential"},
      {"robot_name: r\nkind: differential\nwheel_radius: 0.1\n", "half_track: 0, expected > 0"},
      {"robot_name: r\nkind: holonomic\ninitial_pose: [1, 2]\n", "initial_pose: has 2 entries, expected 3"},
      {"robot_name: r\nkind: holonomic\nwheel_radus: 1\n", "base.yaml:3:1: wheel_radus: unknown key"},
  };
  for (const auto& [yaml, expected] : cases) {
    std::ofstream(dir + "/base.yaml") << yaml;
    const auto r = duet::testing::run_process(
        {duet::testing::binary_path("components/base_odometry/duet_base_odometry"), dir + "/base.yaml"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace duet

// The hostile pass: a Kobuki base whose device cannot be opened logged only `active`; its fault showed on the
// health topic alone. The refused activation is logged with the driver's reason.
namespace duet {
namespace {
TEST(BaseOdometry, ADriverThatRefusesFromTheStartIsLoggedAsAFault) {
  BaseUnderTest b("kind: differential\nwheel_radius: 0.035\nhalf_track: 0.115\ndriver: kobuki\nkobuki: {device: /nonexistent/ttyKobuki9}\n",
                  "cyclonedds", "cyclonedds", 198);
  ASSERT_TRUE(b.proc->wait_for_output("fault: ", 30)) << b.proc->output();
  EXPECT_NE(b.proc->output().find("/nonexistent/ttyKobuki9"), std::string::npos) << b.proc->output();
}
}  // namespace
}  // namespace duet
