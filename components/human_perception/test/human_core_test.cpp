// SPDX-License-Identifier: Apache-2.0
// The person as a subsystem (issue #15, item 1): the hand's KinematicState — x_H and J_H, 8 × 0 for a tracked-only
// person and 8 × 1 for the fes_arm model of table 5 ((5.3)–(5.4), x_H = x_elbow x_wrist^elbow x_H^wrist) — and the
// fes_arm's joint-rate command path (integrated into the PI's set-point; flexion only, extension by relaxation).
#include <gtest/gtest.h>

#include <cmath>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/kin/serial_chain.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/finite_difference.hpp"
#include "human_core.hpp"

using namespace duet;

namespace {

config::HumanComponentConfig config_of(const std::string& yaml) {
  config::HumanComponentConfig c;
  cfg::parse_yaml(yaml, c, "test.yaml");
  c.set_instance("human");
  c.set_command_timeout_s(0.5);
  return c;
}
constexpr std::int64_t kS = 1000000000;

mw::JointVelocityCommand rate(double v, std::uint64_t seq, std::int64_t now) {
  mw::JointVelocityCommand c;
  c.header.seq = seq;
  c.target = "human";
  c.qdot = {v};
  c.valid_until_ns = now + 50000000;
  return c;
}

// Instants on the driver's clock, t s after activation at 0.
rt::MonoTime at(double t) { return rt::MonoTime(static_cast<std::int64_t>(t * 1e9)); }

}  // namespace

TEST(HumanSubsystem, ATrackedOnlyPersonIsASubsystemWithoutJoints) {
  components::HumanCore core(config_of("robot_name: r\ndriver: sim\n"), "test.yaml", ".");
  core.activate(at(0));
  ASSERT_TRUE(core.step(at(0.1), rt::WallTime(5 * kS)));
  const mw::KinematicState& h = core.hand_state();
  EXPECT_EQ(h.subsystem, "human");
  EXPECT_TRUE(h.q.empty());
  EXPECT_TRUE(h.jacobian.empty());  // 8 × 0
  EXPECT_EQ(h.pose, core.state().hand);
  EXPECT_FALSE(mw::check_sample(h, 16, "human")) << mw::check_sample(h, 16, "human").str();
  // Nothing commands a person without joints.
  core.offer_rates(rate(0.3, 1, 5 * kS), rt::WallTime(5 * kS), 7);
  EXPECT_EQ(core.rejected(), 1u);
  EXPECT_NE(core.last_error().find("wrong size"), std::string::npos) << core.last_error();
}

TEST(HumanSubsystem, TheFesArmsHandJacobianIsTheDerivativeOfItsPose_Table5) {
  const std::string yaml = "robot_name: r\ndriver: fes_arm\nrate_hz: 100\nfes_arm: {initial_angle: 0.7, elbow_pose: [1, 0, 0, 0, 0, 0.25, 0.15, 0.5]}\n";
  components::HumanCore core(config_of(yaml), "test.yaml", ".");
  core.activate(at(0));
  ASSERT_TRUE(core.step(at(0.0), rt::WallTime(kS)));
  const mw::KinematicState& h = core.hand_state();
  ASSERT_EQ(h.q.size(), 1u);
  ASSERT_EQ(h.jacobian.size(), 8u);
  EXPECT_EQ(h.joint_names, std::vector<std::string>{"elbow"});
  EXPECT_FALSE(mw::check_sample(h, 16, "human")) << mw::check_sample(h, 16, "human").str();
  // Table 5 rebuilt here: one revolute joint, d = 0, a = 0.3 m, α = 0, from the elbow frame (x_elbow).
  const kin::SerialChain forearm = kin::SerialChain::from_dh(
      "table5", {kin::DhRow{0, 0, 0.3, 0, kin::JointType::kRevolute}}, kin::DhConvention::kStandard,
      dq::normalize(dq::DualQuaternion::from_vec8((Vector8d() << 1, 0, 0, 0, 0, 0.25, 0.15, 0.5).finished())));
  Eigen::VectorXd q(1);
  q << h.q[0];
  EXPECT_TRUE(duet::testing::compare_dq(forearm.fkm(q), h.pose.to_dq(), 1e-12));
  const auto J_fd = duet::testing::numerical_jacobian<8>([&](const Eigen::VectorXd& x) { return forearm.fkm(x).vec8(); }, q);
  Eigen::Matrix<double, 8, 1> J;
  for (int r = 0; r < 8; ++r) J(r) = h.jacobian[static_cast<std::size_t>(r)];
  EXPECT_TRUE(duet::testing::compare_matrices(J, J_fd.col(0), 1e-7));
}

// A forearm tilted out of the elbow's plane (fes_arm.out_of_plane_std): the published hand leaves the plane, and its
// Jacobian is still the derivative of the published pose with respect to the elbow, the tilt held.
TEST(HumanSubsystem, ATiltedForearmsJacobianIsStillTheDerivativeOfItsPose) {
  const std::string yaml = "robot_name: r\ndriver: fes_arm\nrate_hz: 100\nfes_arm: {initial_angle: 0.7, out_of_plane_std: 0.5, seed: 3, "
                           "elbow_pose: [1, 0, 0, 0, 0, 0.25, 0.15, 0.5]}\n";
  components::HumanCore core(config_of(yaml), "test.yaml", ".");
  core.activate(at(0));
  for (int i = 0; i <= 100; ++i) ASSERT_TRUE(core.step(at(0.01 * i), rt::WallTime(kS + i * kS / 100)));
  const mw::KinematicState& h = core.hand_state();
  const kin::SerialChain forearm = kin::SerialChain::from_dh(
      "table5", {kin::DhRow{0, 0, 0.3, 0, kin::JointType::kRevolute}}, kin::DhConvention::kStandard,
      dq::normalize(dq::DualQuaternion::from_vec8((Vector8d() << 1, 0, 0, 0, 0, 0.25, 0.15, 0.5).finished())));
  Eigen::VectorXd q(1);
  q << h.q[0];
  const dq::DualQuaternion turn = h.pose.to_dq() * dq::conj(forearm.fkm(q));  // x_H = turn · fkm(θ)
  EXPECT_GT((turn.vec8() - dq::DualQuaternion::identity().vec8()).norm(), 1e-3) << "out of the plane";
  const auto J_fd = duet::testing::numerical_jacobian<8>([&](const Eigen::VectorXd& x) { return (turn * forearm.fkm(x)).vec8(); }, q);
  Eigen::Matrix<double, 8, 1> J;
  for (int r = 0; r < 8; ++r) J(r) = h.jacobian[static_cast<std::size_t>(r)];
  EXPECT_TRUE(duet::testing::compare_matrices(J, J_fd.col(0), 1e-7));
}

TEST(HumanSubsystem, RateCommandsFlexTheElbowAndExtensionIsOnlyPassive) {
  const std::string yaml = "robot_name: r\ndriver: fes_arm\nrate_hz: 100\nfes_arm: {initial_angle: 0.3}\n";
  components::HumanCore core(config_of(yaml), "test.yaml", ".");
  core.activate(at(0));
  std::int64_t now = 10 * kS;
  std::uint64_t seq = 0;
  double t = 0;
  ASSERT_TRUE(core.step(at(t), rt::WallTime(now)));
  const double start = core.hand_state().q[0];
  // Flex at 0.4 rad/s for 1 s.
  for (int i = 0; i < 100; ++i) {
    t += 0.01, now += kS / 100;
    core.offer_rates(rate(0.4, ++seq, now), rt::WallTime(now), 7);
    ASSERT_TRUE(core.step(at(t), rt::WallTime(now)));
  }
  const double flexed = core.hand_state().q[0];
  EXPECT_GT(flexed, start + 0.25) << "the muscle follows the commanded flexion (PI + first-order response)";
  EXPECT_LT(flexed, start + 0.45);
  EXPECT_GT(core.hand_state().qdot[0], 0.1);
  // Command extension as fast as flexion: the biceps cannot push; the arm relaxes at 0.5 (θ − θ_min) per second.
  for (int i = 0; i < 100; ++i) {
    t += 0.01, now += kS / 100;
    core.offer_rates(rate(-0.4, ++seq, now), rt::WallTime(now), 7);
    ASSERT_TRUE(core.step(at(t), rt::WallTime(now)));
  }
  const double relaxed = core.hand_state().q[0];
  EXPECT_LT(relaxed, flexed);
  EXPECT_GT(relaxed, flexed * std::exp(-0.5 * 1.0) - 0.02) << "no faster than passive relaxation";
  // Commands stop: the stimulation goes off after their validity; the arm keeps relaxing, nothing flexes it.
  const double before = core.hand_state().q[0];
  for (int i = 0; i < 100; ++i) {
    t += 0.01, now += kS / 100;
    ASSERT_TRUE(core.step(at(t), rt::WallTime(now)));
  }
  EXPECT_LT(core.hand_state().q[0], before);
  // A second commander, a stale command and a too fast one are refused by the gate (and counted).
  const std::uint64_t rejected = core.rejected();
  core.offer_rates(rate(0.1, ++seq, now), rt::WallTime(now), 9);               // another writer while 7 owns the stream
  core.offer_rates(rate(0.1, ++seq, now - kS), rt::WallTime(now), 7);          // past its validity
  core.offer_rates(rate(std::nan(""), ++seq, now), rt::WallTime(now), 7);       // not finite
  core.offer_rates(rate(50.0, ++seq, now), rt::WallTime(now), 7);               // beyond the elbow's velocity limit
  EXPECT_EQ(core.rejected(), rejected + 4) << core.last_error();
}

// The tracker's own frame M: a scripted hand given as the tracker sees it is published in the robot's frame,
// x = (x_T^M)* x^M; a dropout publishes nothing and reports a fault; the model of fes_arm refuses a tracker frame.
TEST(HumanSubsystem, PosesInTheTrackersFrameArePublishedInTheRobotsAndADropoutIsAFault) {
  const dq::DualQuaternion x_t_m = dq::from_rotation_translation(dq::Quaternion{std::cos(1.05), 0, 0, std::sin(1.05)},
                                                                 dq::Quaternion::pure(Vector3d(1.8, -0.4, 1.2)));
  const dq::DualQuaternion hand_robot = dq::from_translation(Vector3d(0.3, -0.1, 0.2));
  const dq::DualQuaternion hand_m = x_t_m * hand_robot;
  const auto list = [](const dq::DualQuaternion& x) {
    std::string s = "[";
    char b[32];
    for (int i = 0; i < 8; ++i) std::snprintf(b, sizeof b, "%s%.17g", i ? ", " : "", x.vec8()[i]), s += b;
    return s + "]";
  };
  const std::string yaml = "robot_name: r\ndriver: sim\nsim: {hand_spots: [{pose: " + list(hand_m) +
                           ", hold_s: 10}]}\ntracker: {x_t_m: " + list(x_t_m) + ", dropouts: [{at_s: 1.0, for_s: 0.5}]}\n";
  components::HumanCore core(config_of(yaml), "test.yaml", ".");
  core.activate(at(0));
  ASSERT_TRUE(core.step(at(0.1), rt::WallTime(kS)));
  EXPECT_LT((core.hand_state().pose.to_dq().vec8() - hand_robot.vec8()).norm(), 1e-12);
  EXPECT_LT((core.state().hand.to_dq().vec8() - hand_robot.vec8()).norm(), 1e-12);
  EXPECT_FALSE(core.step(at(1.2), rt::WallTime(2 * kS)));  // in the dropout
  EXPECT_STREQ(core.driver_health().state(), "fault");
  EXPECT_TRUE(core.step(at(1.6), rt::WallTime(3 * kS)));   // after it
  EXPECT_STREQ(core.driver_health().state(), "active");
  EXPECT_THROW(components::HumanCore(config_of("robot_name: r\ndriver: fes_arm\ntracker: {x_t_m: " + list(x_t_m) + "}\n"), "test.yaml", "."),
               ConfigError);
  EXPECT_THROW(components::HumanCore(config_of("robot_name: r\ndriver: sim\ntracker: {dropouts: [{at_s: 1, for_s: -1}]}\n"), "test.yaml", "."),
               ConfigError);
}
