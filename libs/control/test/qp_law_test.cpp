// SPDX-License-Identifier: Apache-2.0
// `law: qp`: with no bound active it is the prioritized law (the same step within 1e-6: to rounding, in fact); with
// bounds it keeps every joint inside its limit field and its velocity limit, exactly, at every level, and a joint
// a higher level holds at a bound stays there for the levels below.
#include "duet/ctrl/qp_law.hpp"

#include <gtest/gtest.h>

#include "duet/kin/robot_description.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/random.hpp"

namespace duet::ctrl {
namespace {

Task random_task(duet::testing::Rng& rng, int rows, int n, double gain) {
  Task t;
  t.J = MatrixXt::Zero(rows, n);
  for (int r = 0; r < rows; ++r) t.J.row(r) = rng.vector(n, -1, 1).transpose();
  t.error = VectorXt::Zero(rows);
  const VectorXq e = rng.vector(rows, -0.2, 0.2);
  for (int r = 0; r < rows; ++r) t.error[r] = e[r];
  t.gain = gain;
  return t;
}

SolverOptions dls(double damping) {
  SolverOptions o;
  o.inverse.kind = InverseKind::kDampedLeastSquares;
  o.inverse.damping = damping;
  return o;
}

TEST(QpLaw, WithNoBoundActiveItIsThePrioritizedLaw) {
  duet::testing::Rng rng(7);
  QpLawWorkspace ws;
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 7 + trial % 11;  // 7..17 joints
    const Task levels[] = {random_task(rng, 4 + trial % 5, n, 1.0), random_task(rng, 8, n, 0.5), random_task(rng, 3, n, 2.0)};
    const std::size_t count = 1 + static_cast<std::size_t>(trial % 3);
    StepLimits lim;
    lim.q = VectorXq::Zero(n);
    lim.lower = VectorXq::Constant(n, -100);
    lim.upper = VectorXq::Constant(n, 100);
    lim.max_step = VectorXq::Constant(n, 100);
    const SolverOptions o = dls(0.01);
    const SolveResult p = solve(std::span<const Task>(levels, count), o, lim);
    const SolveResult q = solve_qp(std::span<const Task>(levels, count), o, lim, ws);
    ASSERT_EQ(p.status, SolveStatus::kOk);
    ASSERT_EQ(q.status, SolveStatus::kOk) << "trial " << trial;
    worst = std::max(worst, (p.dq - q.dq).cwiseAbs().maxCoeff());
    ASSERT_LT((p.dq - q.dq).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
  std::printf("qp vs prioritized, 200 problems (1-3 levels, 7-17 joints, no bound active): worst |Δ| %.2e\n", worst);
}

// One joint driven towards a target beyond its limit, as the planner drives it (rates over a period): the field lets
// it approach the limit, never cross it, and the velocity limit holds at every step.
TEST(QpLaw, JointLimitsAsVectorFieldsAreNeverCrossed) {
  const int n = 3;
  const double h = 0.5, dt = 0.01, vmax = 1.0, q_max = 1.0;
  VectorXq q = VectorXq::Zero(n);
  QpLawWorkspace ws;
  double peak = -1;
  for (int k = 0; k < 1000; ++k) {
    Task t;
    t.J = MatrixXt::Identity(n, n);
    t.error = VectorXt::Zero(n);
    t.error[0] = 2.0 - q[0];  // the target is beyond q_max
    t.gain = 5.0;
    StepLimits lim;  // as the planner gives them: positions divided by the horizon, the step is a rate
    lim.q = q / h;
    lim.lower = VectorXq::Constant(n, -q_max / h);
    lim.upper = VectorXq::Constant(n, q_max / h);
    lim.max_step = VectorXq::Constant(n, vmax);
    const Task levels[] = {t};
    const SolveResult r = solve_qp(levels, dls(0.01), lim, ws);
    ASSERT_NE(r.status, SolveStatus::kInvalid);
    ASSERT_LE(std::abs(r.dq[0]), vmax + 1e-12);
    q += dt * r.dq;
    peak = std::max(peak, q[0]);
    ASSERT_LE(q[0], q_max + 1e-12) << "step " << k;
  }
  EXPECT_GT(peak, q_max - 1e-3) << "it reaches the limit";
}

// Level 1 pushes joint 0 into its velocity bound; level 2 wants joint 0 back: it may not touch it.
TEST(QpLaw, AJointHeldAtABoundByAHigherLevelStaysThereBelow) {
  const int n = 4;
  Task a, b;
  a.J = MatrixXt::Zero(1, n);
  a.J(0, 0) = 1;
  a.error = VectorXt::Constant(1, 5.0);  // wants Δq₀ = 5, bounded at 1
  b.J = MatrixXt::Zero(2, n);
  b.J(0, 0) = 1, b.J(0, 1) = 1;
  b.J(1, 2) = 1;
  b.error = VectorXt::Zero(2);
  b.error[0] = -3.0, b.error[1] = 0.5;
  StepLimits lim;
  lim.max_step = VectorXq::Constant(n, 1.0);
  const Task levels[] = {a, b};
  QpLawWorkspace ws;
  const SolveResult r = solve_qp(levels, dls(0.01), lim, ws);
  ASSERT_EQ(r.status, SolveStatus::kLimited);
  EXPECT_NEAR(r.dq[0], 1.0, 1e-9) << "level 1's bound kept";
  EXPECT_NEAR(r.dq[2], 0.5 / (1 + 1e-4), 1e-6) << "level 2 still acts where it may";
  EXPECT_LE(r.dq.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
}

// A tabletop (the plane z = 0.35 in the arm's frame) kept out of by the LWR 4's tool with a vector-field inequality
// (d_safe 0.05 m, η = 2 /s) while its task drives the tool through it: the distance never drops below d_safe − 1 mm;
// without the row the tool goes through.
double lowest_height(bool with_table) {
  const kin::SerialChain arm = kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  Eigen::VectorXd q(7);
  q << 0.1, 0.6, 0.0, -1.2, 0.0, 0.8, 0.0;
  const double dt = 0.002, table = 0.35;
  dq::DualQuaternion x = arm.fkm(q);
  const Vector3d start = dq::translation(x).vec3();
  const dq::DualQuaternion target = dq::from_translation(Vector3d(start.x(), start.y(), table - 0.2)) * dq::DualQuaternion{x.p, dq::Quaternion{0, 0, 0, 0}};
  QpLawWorkspace ws;
  StepLimits lim;
  lim.max_step = VectorXq::Constant(7, 1.5);
  double lowest = 1e9;
  for (int k = 0; k < 2000; ++k) {
    x = arm.fkm(q);
    const Jacobian8 J = arm.pose_jacobian(q);
    const Task levels[] = {make_task(PrimitiveKind::kPosition, x, J, target, 4.0)};
    const LinearConstraint row =
        vector_field_inequality(kin::point_plane_distance(J, x, Vector3d::UnitZ(), table), 0.05, 2.0, VfiSide::kKeepOut);
    const SolveResult r = with_table ? solve_qp(levels, dls(0.01), lim, ws, std::span<const LinearConstraint>(&row, 1))
                                     : solve_qp(levels, dls(0.01), lim, ws);
    EXPECT_NE(r.status, SolveStatus::kInvalid) << "step " << k;
    q += dt * r.dq.head(7);
    lowest = std::min(lowest, dq::translation(arm.fkm(q)).vec3().z() - table);
  }
  return lowest;
}

TEST(QpLaw, ADistanceVectorFieldKeepsTheToolOffATable) {
  const double with = lowest_height(true), without = lowest_height(false);
  std::printf("tool above the table: lowest %.4f m with the keep-out row (d_safe 0.05), %.4f m without\n", with, without);
  EXPECT_GE(with, 0.05 - 1e-3);
  EXPECT_LT(with, 0.06) << "it works right up to the margin";
  EXPECT_LT(without, 0.0) << "unconstrained, the task goes through the table";
}

// A keep-out row the bounds cannot satisfy (the tool 2 cm inside the margin, the joints frozen): no step, the row named.
TEST(QpLaw, AnUnsatisfiableConstraintGivesAZeroStepAndNamesTheRow) {
  const int n = 3;
  Task t;
  t.J = MatrixXt::Identity(n, n);
  t.error = VectorXt::Zero(n);
  StepLimits lim;
  lim.max_step = VectorXq::Constant(n, 0.0);  // nothing may move
  LinearConstraint ok{Jacobian1::Zero(1, n), 1.0}, impossible{Jacobian1::Zero(1, n), -0.04};  // 0 ≤ −0.04
  impossible.a(0, 0) = -1;
  const LinearConstraint rows[] = {ok, impossible};
  const Task levels[] = {t};
  QpLawWorkspace ws;
  const SolveResult r = solve_qp(levels, dls(0.01), lim, ws, rows);
  EXPECT_EQ(r.status, SolveStatus::kInvalid);
  EXPECT_EQ(r.infeasible_constraint, 1);
  EXPECT_EQ(r.dq.norm(), 0.0);
}

// A soft row that a hard one contradicts: the hard row holds exactly, the soft one is relaxed by the least slack
// (w₀ ≤ 0.1 hard, w₀ ≥ 0.3 soft: w₀ = 0.1, relaxed by 0.2) and named; one the step meets anyway is not relaxed.
TEST(QpLaw, ASoftRowIsRelaxedByTheLeastSlackAndHardRowsHold) {
  const int n = 3;
  Task t;
  t.J = MatrixXt::Identity(n, n);
  t.error = VectorXt::Zero(n);
  t.error[0] = 0.5;
  t.gain = 1;
  StepLimits lim;
  LinearConstraint hard{Jacobian1::Zero(1, n), 0.1}, soft{Jacobian1::Zero(1, n), -0.3, 1e4};
  hard.a(0, 0) = 1, soft.a(0, 0) = -1;
  const LinearConstraint rows[] = {hard, soft};
  const Task levels[] = {t};
  QpLawWorkspace ws;
  const SolveResult r = solve_qp(levels, dls(0.01), lim, ws, rows);
  ASSERT_NE(r.status, SolveStatus::kInvalid);
  EXPECT_NEAR(r.dq[0], 0.1, 1e-9) << "the hard row holds, the task pulls up to it";
  EXPECT_EQ(r.relaxed_constraint, 1);
  EXPECT_NEAR(r.relaxed_by, 0.2, 1e-9);
  // Made hard, the pair has no solution: the same rows without slack are refused and named.
  const LinearConstraint both_hard[] = {hard, {soft.a, soft.b}};
  const SolveResult refused = solve_qp(levels, dls(0.01), lim, ws, both_hard);
  EXPECT_EQ(refused.status, SolveStatus::kInvalid);
  EXPECT_GE(refused.infeasible_constraint, 0);
  // A soft row the step meets anyway: nothing relaxed, the same step as without it.
  LinearConstraint loose{Jacobian1::Zero(1, n), 0.6, 1e4};
  loose.a(0, 0) = 1;
  const LinearConstraint met[] = {loose};
  const SolveResult free = solve_qp(levels, dls(0.01), lim, ws, met);
  const SolveResult none = solve_qp(levels, dls(0.01), lim, ws);
  EXPECT_EQ(free.relaxed_constraint, -1);
  EXPECT_LT((free.dq - none.dq).cwiseAbs().maxCoeff(), 1e-12);
}

// Against the task alone, a soft row trades its slack at its weight ρ: min ½(w−0.5)² + ½λ²w² + ½ρ(w−0.2)² gives
// w = (0.5 + 0.2ρ)/(1 + λ² + ρ).
TEST(QpLaw, ASoftRowTradesItsSlackAgainstTheTaskAtItsWeight) {
  Task t;
  t.J = MatrixXt::Identity(1, 1);
  t.error = VectorXt::Constant(1, 0.5);
  t.gain = 1;
  const Task levels[] = {t};
  QpLawWorkspace ws;
  for (const double rho : {0.5, 10.0, 1000.0}) {
    LinearConstraint soft{Jacobian1::Constant(1, 1, 1.0), 0.2, rho};  // w ≤ 0.2
    const LinearConstraint rows[] = {soft};
    const SolveResult r = solve_qp(levels, dls(0.01), {}, ws, rows);
    const double expected = (0.5 + 0.2 * rho) / (1 + 1e-4 + rho);
    EXPECT_NEAR(r.dq[0], expected, 1e-9) << "rho " << rho;
    EXPECT_NEAR(r.relaxed_by, expected - 0.2, 1e-9) << "rho " << rho;
  }
}

// What the first level relaxed, a lower level does not relax further, however hard its own task pulls.
TEST(QpLaw, ALowerLevelKeepsTheFirstLevelsRelaxation) {
  duet::testing::Rng rng(11);
  QpLawWorkspace ws;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 7;
    const Task levels[] = {random_task(rng, 3, n, 1.0), random_task(rng, 3, n, 5.0)};
    LinearConstraint hard{Jacobian1::Zero(1, n), 0.0}, soft{Jacobian1::Zero(1, n), 0.0, 100.0};
    const VectorXq a = rng.vector(n, -1, 1);
    for (int i = 0; i < n; ++i) hard.a(0, i) = a[i], soft.a(0, i) = -a[i];
    hard.b = 0.05, soft.b = -0.15;  // a·w ≤ 0.05 hard, a·w ≥ 0.15 soft: at least 0.1 of slack
    const LinearConstraint rows[] = {hard, soft};
    const SolveResult r = solve_qp(levels, dls(0.01), {}, ws, rows);
    ASSERT_NE(r.status, SolveStatus::kInvalid) << trial;
    double a_dq = 0;
    for (int i = 0; i < n; ++i) a_dq += a[i] * r.dq[i];
    EXPECT_LE(a_dq, 0.05 + 1e-9) << "the hard row, trial " << trial;
    EXPECT_EQ(r.relaxed_constraint, 1) << trial;
    EXPECT_GE(r.relaxed_by, 0.1 - 1e-9) << trial;
    EXPECT_LE(-a_dq - (-0.15), r.relaxed_by + 1e-9) << "no more than the first level's relaxation, trial " << trial;
  }
}

TEST(QpLaw, BadInputGivesAZeroStep) {
  Task t;
  t.J = MatrixXt::Identity(2, 2);
  t.error = VectorXt::Constant(2, std::numeric_limits<double>::quiet_NaN());
  const Task levels[] = {t};
  QpLawWorkspace ws;
  const SolveResult r = solve_qp(levels, dls(0.01), {}, ws);
  EXPECT_EQ(r.status, SolveStatus::kInvalid);
  EXPECT_EQ(r.dq.norm(), 0.0);
}

}  // namespace
}  // namespace duet::ctrl
