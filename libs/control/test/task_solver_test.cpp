// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/task_solver.hpp"

#include <gtest/gtest.h>

#include "duet/kin/cdts.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/random.hpp"

namespace duet::ctrl {
namespace {

using duet::testing::compare_matrices;

kin::SerialChain lwr4() { return kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml")); }

// Example 3.2: one LWR 4 to a dual-position set-point with the discrete law (3.55), K = λ I.
double setpoint_error_after(double gain, int steps) {
  const kin::SerialChain arm = lwr4();
  Eigen::VectorXd q(7);
  q << 0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1;
  Eigen::VectorXd qf(7);
  qf << -0.6, 0.9, 0.4, -0.6, -0.5, 1.1, -0.7;
  const dq::DualQuaternion xd = arm.fkm(qf);
  for (int k = 0; k < steps; ++k) {
    const Task t = make_task(PrimitiveKind::kDualPosition, arm.fkm(q), arm.pose_jacobian(q), xd, gain);
    const Task levels[] = {t};
    q += solve(levels, {}).dq;
  }
  return (xd.vec8() - arm.fkm(q).vec8()).norm();
}

TEST(TaskSolver, SetPointLawConvergesFasterForLargerGains_Example3_2_Eq3_55) {
  const double e001 = setpoint_error_after(0.01, 300), e005 = setpoint_error_after(0.05, 300),
               e01 = setpoint_error_after(0.1, 300);
  EXPECT_LT(e01, e005);
  EXPECT_LT(e005, e001);
  EXPECT_LT(setpoint_error_after(0.1, 600), 1e-10);  // converges
}

TEST(TaskSolver, FeedforwardTracksAMovingReference_Eq3_53) {
  // With ẋ_d as feed-forward and a moving reference, the tracking error stays far below the no-feed-forward one.
  const kin::SerialChain arm = lwr4();
  Eigen::VectorXd q0(7);
  q0 << 0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1;
  const auto reference = [&](double t) {
    Eigen::VectorXd qr = q0;
    qr[0] += 0.3 * std::sin(t);
    qr[3] += 0.2 * t;
    return arm.fkm(qr);
  };
  const double dt = 0.01;
  double worst[2] = {0, 0};
  for (int ff = 0; ff < 2; ++ff) {
    Eigen::VectorXd q = q0;
    for (int k = 0; k < 100; ++k) {
      const double t = k * dt;
      Task task = make_task(PrimitiveKind::kDualPosition, arm.fkm(q), arm.pose_jacobian(q), reference(t), 0.2);
      if (ff) task.feedforward = reference(t + dt).vec8() - reference(t).vec8();
      const Task levels[] = {task};
      q += solve(levels, {}).dq;
      worst[ff] = std::max(worst[ff], (reference(t + dt).vec8() - arm.fkm(q).vec8()).norm());
    }
  }
  EXPECT_LT(worst[1], 0.1 * worst[0]);
}

struct TwoTaskFixture : ::testing::Test {
  Task high, low;
  void SetUp() override {
    duet::testing::Rng rng;
    high.J = MatrixXt(6, 14);
    low.J = MatrixXt(8, 14);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 14; ++j) high.J(i, j) = rng.uniform(-1, 1);
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 14; ++j) low.J(i, j) = rng.uniform(-1, 1);
    high.error = VectorXt::Constant(6, 0.1);
    low.error = VectorXt::Constant(8, -0.2);
    high.gain = 0.5;
    low.gain = 0.5;
  }
};

TEST_F(TwoTaskFixture, LowerPriorityNeverDisturbsTheHigher_Eq3_57) {
  for (const PriorityScheme scheme : {PriorityScheme::kThesis, PriorityScheme::kSicilianoSlotine}) {
    const Task only[] = {high};
    const Task both[] = {high, low};
    SolverOptions o;
    o.scheme = scheme;
    const SolveResult a = solve(only, o), b = solve(both, o);
    EXPECT_TRUE(compare_matrices(high.J * b.dq, high.J * a.dq, 1e-12));
    EXPECT_TRUE(compare_matrices(high.J * b.dq, high.input(), 1e-12));  // full-rank level: met exactly
    EXPECT_GT((b.dq - a.dq).norm(), 1e-3);                               // the low level did something
  }
}

TEST_F(TwoTaskFixture, SicilianoSlotineTracksTheLowerLevelAtLeastAsWell) {
  const Task both[] = {high, low};
  SolverOptions thesis, ss;
  ss.scheme = PriorityScheme::kSicilianoSlotine;
  const double e_thesis = (low.J * solve(both, thesis).dq - low.input()).norm();
  const double e_ss = (low.J * solve(both, ss).dq - low.input()).norm();
  EXPECT_LE(e_ss, e_thesis + 1e-12);
}

TEST_F(TwoTaskFixture, ThreeLevelsKeepTheOrder) {
  Task third;
  third.J = MatrixXt::Identity(14, 14).topRows(4);
  third.error = VectorXt::Constant(4, 1.0);
  const Task two[] = {high, low};
  const Task three[] = {high, low, third};
  SolverOptions o;
  o.scheme = PriorityScheme::kSicilianoSlotine;
  const SolveResult a = solve(two, o), b = solve(three, o);
  EXPECT_TRUE(compare_matrices(high.J * b.dq, high.input(), 1e-11));
  EXPECT_TRUE(compare_matrices(low.J * b.dq, low.J * a.dq, 1e-11));  // 6 + 8 = 14 rows: level 3 has no room left
}

TEST_F(TwoTaskFixture, PositionLimitsLockJointsAndVelocityLimitsScaleTheWholeStep) {
  const Task both[] = {high, low};
  const SolveResult free = solve(both, {});
  StepLimits lim;
  lim.q = VectorXq::Zero(14);
  lim.lower = VectorXq::Constant(14, -1.0);
  lim.upper = VectorXq::Constant(14, 1.0);
  // Joint 0 starts at its upper limit and the free solution pushes it further.
  const int j = 0;
  lim.q[j] = free.dq[j] > 0 ? 1.0 : -1.0;
  const SolveResult r = solve(both, {}, lim);
  EXPECT_EQ(r.status, SolveStatus::kLimited);
  EXPECT_GE(r.locked_joints, 1);
  EXPECT_EQ(r.dq[j], 0.0);
  for (int i = 0; i < 14; ++i) {
    EXPECT_LE(lim.q[i] + r.dq[i], 1.0 + 1e-15);
    EXPECT_GE(lim.q[i] + r.dq[i], -1.0 - 1e-15);
  }
  // With 13 joints left the 6-row top level is still met exactly: priorities survive the lock.
  EXPECT_TRUE(compare_matrices(high.J * r.dq, high.input(), 1e-11));
  // Velocity limits: one uniform factor, direction kept.
  StepLimits vel;
  vel.max_step = VectorXq::Constant(14, 0.5 * free.dq.cwiseAbs().maxCoeff());
  const SolveResult s = solve(both, {}, vel);
  EXPECT_NEAR(s.scale, 0.5, 1e-12);
  EXPECT_TRUE(compare_matrices(s.dq, 0.5 * free.dq, 1e-14));
  EXPECT_LE(s.dq.cwiseAbs().maxCoeff(), vel.max_step[0] + 1e-15);
}

TEST_F(TwoTaskFixture, BadInputGivesAZeroStepNotACrash) {
  Task bad = low;
  bad.error[2] = std::nan("");
  const Task with_nan[] = {high, bad};
  const SolveResult r = solve(with_nan, {});
  EXPECT_EQ(r.status, SolveStatus::kInvalid);
  EXPECT_TRUE(r.dq.isZero(0.0));
  Task wrong = low;
  wrong.J.conservativeResize(8, 13);
  const Task mismatched[] = {high, wrong};
  EXPECT_EQ(solve(mismatched, {}).status, SolveStatus::kInvalid);
  StepLimits lim;
  lim.q = VectorXq::Zero(3);
  lim.lower = lim.upper = VectorXq::Zero(3);
  const Task one[] = {high};
  EXPECT_EQ(solve(one, {}, lim).status, SolveStatus::kInvalid);
  EXPECT_EQ(solve(std::span<const Task>{}, {}).status, SolveStatus::kInvalid);
}

}  // namespace
}  // namespace duet::ctrl
