// SPDX-License-Identifier: Apache-2.0
// The planner features of chapter 5 driven directly on simulated time: the person as a subsystem of the chain
// (a tracked hand, 8×0; the FES forearm of table 5, 8×1), the robot law (5.2), the human law (5.5) with the
// reference (5.6), the mirrored task (5.7), the freeze on an event, the d_coll gate (5.8), the δ_stop phase end
// and the hand-open action of algorithm 5.1. Expected values are computed here from the equations, never by the
// planner's code paths.
#include <gtest/gtest.h>

#include <cmath>

#include "duet/error.hpp"
#include "plant.hpp"

namespace duet::plan {
namespace {

using testing::Arm;
using testing::kQ0;
using testing::pose_yaml;
using testing::write_setup;

// The forearm of table 5: θ variable, d = 0, a = 0.3, α = 0, from the elbow's pose.
const dq::DualQuaternion kElbow = dq::from_translation(Vector3d(0.55, 0.25, 0.6));
kin::SerialChain forearm_chain() {
  return kin::SerialChain::from_dh("forearm", {kin::DhRow{0.0, 0.0, 0.3, 0.0, kin::JointType::kRevolute}}, kin::DhConvention::kStandard,
                                   kElbow);
}

// A subsystem of the test plant: a 7-DOF LWR 4, a tracked hand (no joint) or the FES forearm (one).
struct Part {
  std::string name;
  enum class Kind { kArm, kHand, kForearm } kind;
  Arm arm{"arm", kQ0};
  kin::SerialChain forearm = forearm_chain();
  double theta{0.6};
  dq::DualQuaternion hand = dq::DualQuaternion::identity();
  mw::KinematicState state(std::int64_t stamp) const {
    if (kind == Kind::kArm) {
      mw::KinematicState s = arm.state(stamp);
      s.subsystem = name;
      return s;
    }
    mw::KinematicState s;
    s.header.stamp_ns = stamp;
    s.subsystem = name;
    if (kind == Kind::kHand) {
      s.pose = mw::DualQuaternion::from(hand);
      return s;
    }
    dq::DualQuaternion x;
    Jacobian8 J;
    forearm.fkm_and_jacobian(Eigen::Matrix<double, 1, 1>(theta), x, J);
    s.pose = mw::DualQuaternion::from(x);
    for (int r = 0; r < 8; ++r) s.jacobian.push_back(J(r, 0));
    s.q = {theta};
    s.qdot = {0.0};
    s.lower_limits = {0.0};
    s.upper_limits = {2.4};
    s.velocity_limits = {100.0};
    return s;
  }
  void apply(const CommandOutput& c, double dt) {
    if (!c.send) return;
    if (kind == Kind::kArm) arm.apply(c, dt);
    if (kind == Kind::kForearm) theta += c.msg.qdot.at(0) * dt;
  }
};

Part arm_part() {
  Part p{"arm", Part::Kind::kArm};
  // Fast joints: no velocity-limit scaling in one step of these tests.
  return p;
}
Part hand_part(const dq::DualQuaternion& x) {
  Part p{"human", Part::Kind::kHand};
  p.hand = x;
  return p;
}
Part forearm_part(double theta) {
  Part p{"human", Part::Kind::kForearm};
  p.theta = theta;
  return p;
}

struct HrcRig {
  Planner planner;
  std::vector<Part> parts;
  Inputs in;
  Outputs out;
  std::int64_t now{1000000000};
  std::int64_t period;
  std::vector<std::string> log;
  std::vector<FesOutput> fes;  // every FES command sent
  HrcRig(PlannerSetup s, std::vector<Part> p)
      : planner(std::move(s)), parts(std::move(p)), in(planner.make_inputs()), out(planner.make_outputs()),
        period(static_cast<std::int64_t>(1e9 / planner.setup().planner.rate_hz())) {}
  void step() {
    now += period;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      mw::KinematicState s = parts[i].state(now);
      in.offer_state(i, s, parts[i].name, now);
    }
    in.now_ns = in.stamp_ns = now;
    planner.step(in, out);
    in.events.clear();
    for (std::size_t i = 0; i < parts.size(); ++i) parts[i].apply(out.commands[i], 1e-9 * static_cast<double>(period));
    for (const FesOutput& f : out.fes)
      if (f.send) fes.push_back(f);
    for (std::size_t l = 0; l < out.log_count; ++l) log.push_back(out.log[l].text);
  }
  Verdict run(double seconds) {
    for (std::int64_t end = now + static_cast<std::int64_t>(seconds * 1e9); now < end && !planner.finished();) step();
    return planner.verdict();
  }
  bool logged(const std::string& part) const {
    for (const auto& l : log)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  dq::DualQuaternion pose(std::size_t i) const { return parts[i].state(0).pose.to_dq(); }
};

// The person first (arm 1 of the pair, x_1 = x_H), the robot second (x_2 = x_R): x_r = x_R* x_H = x_task (5.1).
std::string hrc_planner(const char* person_extra = "") {
  return std::string("robot_name: t\nrate_hz: 100\nsubsystems:\n  - {instance: human, state_topic: hand_state") + person_extra +
         "}\n  - {instance: arm}\nleft_arm: human\nright_arm: arm\n";
}

dq::DualQuaternion rx(double a) { return {{std::cos(a / 2), std::sin(a / 2), 0, 0}, {}}; }
dq::DualQuaternion rz(double a) { return {{std::cos(a / 2), 0, 0, std::sin(a / 2)}, {}}; }

// Table 6, water pouring: p_task = 0.01 î − 0.05 ĵ, r_task = r_{x,π} r_{z,−π/4}.
dq::DualQuaternion water_pouring_task() {
  const dq::DualQuaternion r = rx(M_PI) * rz(-M_PI / 4);
  return dq::from_rotation_translation(r.p, dq::Quaternion::pure(Vector3d(0.01, -0.05, 0)));
}

dq::DualQuaternion arm_tip(const std::vector<double>& q) {
  Arm a("arm", q);
  dq::DualQuaternion x;
  Jacobian8 J;
  a.chain.fkm_and_jacobian(a.q, x, J);
  return x;
}

// A hand the arm can meet: x_H = x_R0 · (a few cm away) · x_task, so x_H x_task* is near the arm's tip.
dq::DualQuaternion pose_of_arm_tip_shifted() {
  return arm_tip(kQ0) * dq::from_translation(Vector3d(0.03, -0.02, 0.04)) * water_pouring_task();
}

std::string robot_law_task(double gain, const std::string& extra = "") {
  return "name: t\nposes:\n  - {name: x_task, value: " + pose_yaml(water_pouring_task()) +
         "}\nphases:\n  - name: follow\n    inverse: pinv\n    levels:\n      - primitives:\n          - {variable: arm, of: "
         "{variable: human, pose: x_task, conjugate: true}, gain: " +
         std::to_string(gain) + "}\n    tolerance: 1.0e-4\n    timeout_s: 30\n" + extra;
}

TEST(HrcPlanner, RobotLaw_5_2_IsThePseudoInverseOfJRTimesTheErrorToXHXTaskConj) {
  const dq::DualQuaternion x_h = pose_of_arm_tip_shifted();
  HrcRig r(write_setup(hrc_planner(), robot_law_task(2.0)), {hand_part(x_h), arm_part()});
  // What (5.2) gives for the first step, from the arm's own x_R and J_R.
  dq::DualQuaternion x_r;
  Jacobian8 J;
  r.parts[1].arm.chain.fkm_and_jacobian(r.parts[1].arm.q, x_r, J);
  const Eigen::Matrix<double, 8, 1> e = (x_h * dq::conj(water_pouring_task())).vec8() - x_r.vec8();
  const Eigen::MatrixXd Jd = J;
  const Eigen::VectorXd expected = Jd.completeOrthogonalDecomposition().pseudoInverse() * (2.0 * e);
  r.step();
  ASSERT_TRUE(r.out.commands[1].send);
  ASSERT_EQ(r.out.commands[1].msg.qdot.size(), 7u);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(r.out.commands[1].msg.qdot[static_cast<std::size_t>(j)], expected[j], 1e-8) << j;
  // The tracked person has no joint: nothing is commanded to it.
  EXPECT_FALSE(r.out.commands[0].send);
  // Run to the end: the measured relative pose x_R* x_H reaches x_task.
  ASSERT_EQ(r.run(30), Verdict::kDone) << (r.log.empty() ? "" : r.log.back());
  const dq::DualQuaternion rel = dq::conj(r.pose(1)) * r.pose(0);
  EXPECT_LT((rel.vec8() - water_pouring_task().vec8()).norm(), 2e-4);
}

// Position Jacobian of the forearm's hand by central differences (independent of the chain's analytic Jacobian).
Vector3d forearm_dp_dtheta(double theta) {
  const kin::SerialChain c = forearm_chain();
  const auto p = [&](double t) {
    dq::DualQuaternion x;
    Jacobian8 J;
    c.fkm_and_jacobian(Eigen::Matrix<double, 1, 1>(t), x, J);
    return dq::translation(x).vec3();
  };
  const double h = 1e-6;
  return (p(theta + h) - p(theta - h)) / (2 * h);
}

std::string human_law_task(double gain, const std::string& x_task, const std::string& extra = "") {
  return "name: t\nposes:\n  - {name: x_task, value: " + x_task +
         "}\nphases:\n  - name: reach\n    inverse: pinv\n    levels:\n      - move: [human]\n        primitives:\n          - {variable: "
         "human, kind: position, of: {variable: arm, pose: x_task}, gain: " +
         std::to_string(gain) + "}\n" + extra + "    tolerance: 1.0e-4\n    timeout_s: 30\n";
}

TEST(HrcPlanner, HumanLaw_5_5_MovesTheElbowByThePseudoInverseOfJpTowardsXRXTask_5_6) {
  // x_task puts the hand 0.1 m above the robot's tip; the robot does not move (its level is the person's only).
  const dq::DualQuaternion x_task = dq::from_translation(Vector3d(0, 0, 0.1));
  HrcRig r(write_setup(hrc_planner(), human_law_task(1.5, pose_yaml(x_task))), {forearm_part(0.6), arm_part()});
  const Vector3d p_hd = dq::translation(arm_tip(kQ0) * x_task).vec3();  // (5.6)
  dq::DualQuaternion x_h;
  Jacobian8 J;
  forearm_chain().fkm_and_jacobian(Eigen::Matrix<double, 1, 1>(0.6), x_h, J);
  const Vector3d e = p_hd - dq::translation(x_h).vec3();
  const Vector3d jp = forearm_dp_dtheta(0.6);
  const double expected = 1.5 * jp.dot(e) / jp.squaredNorm();  // J_p⁺ K (p_Hd − p_Hm) for one column
  r.step();
  ASSERT_TRUE(r.out.commands[0].send);
  ASSERT_EQ(r.out.commands[0].msg.qdot.size(), 1u);
  EXPECT_NEAR(r.out.commands[0].msg.qdot[0], expected, 1e-6);
  for (double v : r.out.commands[1].msg.qdot) EXPECT_EQ(v, 0.0);  // the robot is not in this level
}

TEST(HrcPlanner, TheForearmJacobianPublishedAsTheSubsystemMatchesFiniteDifferences) {
  for (double theta : {0.0, 0.4, 1.3, 2.2}) {
    Part p = forearm_part(theta);
    const mw::KinematicState s = p.state(0);
    // The position rows of J (4 × 1 through (3.x): J_p = 2 (J_D P* + D J_P*)) checked through dp/dθ.
    const dq::DualQuaternion x = s.pose.to_dq();
    Jacobian8 J(8, 1);
    for (int r = 0; r < 8; ++r) J(r, 0) = s.jacobian[static_cast<std::size_t>(r)];
    const double h = 1e-6;
    Part a = forearm_part(theta + h), b = forearm_part(theta - h);
    const Eigen::Matrix<double, 8, 1> fd = (a.state(0).pose.to_dq().vec8() - b.state(0).pose.to_dq().vec8()) / (2 * h);
    EXPECT_LT((J.col(0) - fd).norm(), 1e-8) << theta;
    (void)x;
  }
}

TEST(HrcPlanner, MirroredTask_5_7_FollowsTheHandAlongAnotherAxisAndFreezesOnTheEvent) {
  const std::string task =
      "name: t\nposes:\n  - {name: x_task, value: " + pose_yaml(rx(M_PI)) +
      ", mirror: {of: human, from_axis: x, to_axis: z, gain: 2}, freeze_on: grasp}\nphases:\n  - name: mirror\n    levels:\n"
      "      - primitives:\n          - {variable: arm, of: {variable: human, pose: x_task, conjugate: true}, gain: 1}\n"
      "    timeout_s: 60\n";
  const dq::DualQuaternion h0 = pose_of_arm_tip_shifted();
  HrcRig r(write_setup(hrc_planner(), task), {hand_part(h0), arm_part()});
  r.step();
  // At the first use p = p_0: x_task = r_x(π), no translation.
  EXPECT_LT((r.planner.task_pose("x_task").vec8() - rx(M_PI).vec8()).norm(), 1e-12);
  // The hand moves 5 cm backwards along x (and 3 cm sideways, which the mirror ignores): p_task = k̂ 2 (0.05).
  r.parts[0].hand = dq::from_translation(Vector3d(0.05, 0.03, 0)) * h0;
  r.step();
  const dq::DualQuaternion expected = dq::from_rotation_translation(rx(M_PI).p, dq::Quaternion::pure(Vector3d(0, 0, 0.1)));
  EXPECT_LT((r.planner.task_pose("x_task").vec8() - expected.vec8()).norm(), 1e-12);
  EXPECT_FALSE(r.planner.task_pose_frozen("x_task"));
  // The grasp: x_task takes the measured x_R* x_H and keeps it while the hand moves on.
  for (int i = 0; i < 20; ++i) r.step();
  const dq::DualQuaternion measured = dq::conj(r.pose(1)) * r.pose(0);
  r.in.events.push_back("grasp");
  r.step();
  EXPECT_TRUE(r.planner.task_pose_frozen("x_task"));
  EXPECT_LT((r.planner.task_pose("x_task").vec8() - measured.vec8()).norm(), 1e-12);
  EXPECT_TRUE(r.logged("event 'grasp': task poses frozen"));
  r.parts[0].hand = dq::from_translation(Vector3d(-0.2, 0, 0)) * r.parts[0].hand;
  r.step();
  EXPECT_LT((r.planner.task_pose("x_task").vec8() - measured.vec8()).norm(), 1e-12);
}

// Algorithm 5.1 on the plant: the person's law always, the robot's only within d_coll of p_Hd, the phase ends on
// ‖vec(x_R* x_H − x_task)‖ < δ_stop, then the hand opens.
std::string ball_in_hoop_task(const dq::DualQuaternion& x_task, double d_coll, double delta_stop) {
  const std::string xt = pose_yaml(x_task);
  char d[64], s[64];
  std::snprintf(d, sizeof d, "%.6g", d_coll);
  std::snprintf(s, sizeof s, "%.6g", delta_stop);
  return "name: t\nposes:\n  - {name: x_task, value: " + xt +
         "}\nphases:\n  - name: reaching\n    inverse: pinv\n    levels:\n"
         "      - move: [human]\n        primitives:\n          - {variable: human, kind: position, of: {variable: arm, pose: x_task}, gain: 2}\n"
         "      - move: [arm]\n        when: {measure: {variable: human, kind: position, of: {variable: arm, pose: x_task}}, below: " +
         std::string(d) +
         "}\n        primitives:\n          - {variable: arm, of: {variable: human, pose: x_task, conjugate: true}, gain: 2}\n"
         "    until: {measure: {variable: relative, pose: x_task}, below: " +
         std::string(s) +
         "}\n    on_done: [{fes: human, hand_open: true}]\n    timeout_s: 30\n"
         "  - name: dropping the ball\n    levels:\n      - primitives:\n          - {variable: arm, hold: true}\n    duration_s: 0.5\n";
}

TEST(HrcPlanner, BallInHoop_Algorithm5_1_GatesTheRobotOnDcollEndsOnDeltaStopAndOpensTheHand) {
  // The hoop (robot's tip) and the ball (hand) meet when the hand is 0.12 m above the tip, same orientation
  // as the forearm has at θ = 1.0 (a configuration the elbow can reach).
  dq::DualQuaternion x_h1;
  Jacobian8 J;
  forearm_chain().fkm_and_jacobian(Eigen::Matrix<double, 1, 1>(1.0), x_h1, J);
  const dq::DualQuaternion x_r0 = arm_tip(kQ0);
  // x_task such that the goal configuration is x_R = x_r0 shifted 2 cm: x_task = x_Rgoal* x_H1.
  const dq::DualQuaternion x_rgoal = dq::from_translation(Vector3d(0.0, 0.02, 0.0)) * x_r0;
  const dq::DualQuaternion x_task = dq::conj(x_rgoal) * x_h1;
  HrcRig r(write_setup(hrc_planner(", stale_after_s: 0.35"), ball_in_hoop_task(x_task, 0.05, 0.01)), {forearm_part(0.3), arm_part()});
  // Far from the cooperation zone: the robot holds still, the elbow moves.
  r.step();
  const Vector3d p_hd = dq::translation(x_r0 * x_task).vec3();
  const double far = (p_hd - dq::translation(r.pose(0)).vec3()).norm();
  ASSERT_GT(far, 0.05);
  for (double v : r.out.commands[1].msg.qdot) EXPECT_EQ(v, 0.0);
  EXPECT_NE(r.out.commands[0].msg.qdot[0], 0.0);
  EXPECT_TRUE(r.fes.empty());
  // On to the end: δ_stop reached, the hand opens (the elbow held at its angle), the last phase holds, done.
  ASSERT_EQ(r.run(30), Verdict::kDone) << (r.log.empty() ? "" : r.log.back());
  EXPECT_TRUE(r.logged("phase 'reaching' done"));
  EXPECT_TRUE(r.logged("FES of 'human': hand open"));
  ASSERT_FALSE(r.fes.empty());
  EXPECT_TRUE(r.fes.front().msg.hand_open);
  EXPECT_NEAR(r.fes.front().msg.elbow_flexion_angle, r.parts[0].theta, 0.05);
  EXPECT_GE(r.fes.size(), 40u);  // every cycle of the 0.5 s drop at 100 Hz
  for (std::size_t i = 1; i < r.fes.size(); ++i) EXPECT_EQ(r.fes[i].msg.header.seq, r.fes[i - 1].msg.header.seq + 1);
  const dq::DualQuaternion rel = dq::conj(r.pose(1)) * r.pose(0);
  EXPECT_LT((rel.vec8() - x_task.vec8()).norm(), 0.01 + 1e-3);
}

TEST(HrcPlanner, TheRobotMovesOnlyOnceTheHandIsWithinDcoll_5_8) {
  dq::DualQuaternion x_h1;
  Jacobian8 J;
  forearm_chain().fkm_and_jacobian(Eigen::Matrix<double, 1, 1>(1.0), x_h1, J);
  const dq::DualQuaternion x_task = dq::conj(arm_tip(kQ0)) * x_h1;
  HrcRig r(write_setup(hrc_planner(), ball_in_hoop_task(x_task, 0.05, 0.001)), {forearm_part(0.3), arm_part()});
  const Vector3d p_hd = dq::translation(arm_tip(kQ0) * x_task).vec3();
  bool robot_moved_outside = false, robot_moved_inside = false;
  for (int i = 0; i < 1500 && !r.planner.finished(); ++i) {
    const double d = (p_hd - dq::translation(r.pose(0)).vec3()).norm();
    r.step();
    double speed = 0;
    for (double v : r.out.commands[1].msg.qdot) speed += std::abs(v);
    if (speed > 0 && d >= 0.05 + 1e-3 && r.planner.phase() == 0) {
      robot_moved_outside = true;
      ADD_FAILURE() << "step " << i << " d " << d << " speed " << speed;
      break;
    }
    if (speed > 0 && d < 0.05) robot_moved_inside = true;
  }
  EXPECT_FALSE(robot_moved_outside);
  EXPECT_TRUE(robot_moved_inside) << "waited " << r.planner.waited_steps() << " verdict " << static_cast<int>(r.planner.verdict()) << " phase " << r.planner.phase()
                                  << (r.log.empty() ? "" : r.log.back());
}

TEST(HrcPlanner, BadChapter5TasksAreRefusedWithFileAndField) {
  const auto refused = [](const std::string& task, const std::string& part) {
    try {
      write_setup(hrc_planner(), task);
      ADD_FAILURE() << "accepted: " << task;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const std::string head = "name: t\nposes:\n  - {name: x_task}\nphases:\n  - name: p\n    levels:\n      - primitives:\n          - ";
  refused(head + "{variable: arm, pose: x_tusk}\n", "pose: 'x_tusk' is not one of the task's poses");
  refused(head + "{variable: arm, of: {variable: nobody}}\n", ".of.variable: 'nobody'");
  refused(head + "{variable: arm, of: {variable: human, pose: x_task, offset: [1,0,0,0,0,0,0,0]}}\n", "give offset or pose, not both");
  refused(head + "{variable: arm, hold: true}\n    until: {measure: {variable: relative, hold: true}, below: 0.01}\n",
          "a condition measures against target, of or pose");
  refused(head + "{variable: arm, hold: true}\n    until: {measure: {variable: relative, pose: x_task}, below: .nan}\n",
          ".until.below");
  refused(head + "{variable: arm, hold: true}\n    on_done: [{hand_open: true}]\n", "give fes");
  refused(head + "{variable: arm, hold: true}\n        move: [nobody]\n", ".move: 'nobody'");
  refused("name: t\nposes:\n  - {name: x_task, mirror: {of: human, from_axis: w}}\nphases:\n  - name: p\n    levels:\n      - primitives:\n"
          "          - {variable: arm, hold: true}\n", "mirror.from_axis: 'w', expected x, y or z");
  refused("name: t\nposes:\n  - {name: x_task, file: no_such_calibration.yaml}\nphases:\n  - name: p\n    levels:\n      - primitives:\n"
          "          - {variable: arm, hold: true}\n", "no_such_calibration.yaml");
}

}  // namespace
}  // namespace duet::plan
