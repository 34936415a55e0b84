// SPDX-License-Identifier: Apache-2.0
// The dense QP solver against Ipopt on 1000 seeded random QPs (7–40 variables, 0–120 rows; degenerate and infeasible
// ones among them): the same verdict, and where feasible the same solution and objective within 1e-6 (relative);
// independently of Ipopt, the KKT conditions at every optimum. Worked examples with known answers, the refusals
// (NaN, not convex, wrong sizes), the warm start, and no allocation once sized.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "duet/ctrl/qp_solver.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "ipopt_qp.hpp"

namespace duet::ctrl {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Qp {
  MatrixXd H, A_eq, A_in;
  VectorXd f, b_eq, b_in;
  bool feasible{true};  // by construction
  const char* kind{"plain"};
};

// Seed k → one QP. Feasible ones are built around a point x_f that satisfies every row (a third of the inequalities
// active there); kinds by k mod 10: 1 duplicated inequality rows, 2 a dependent (consistent) equality, 3 zero rows,
// 5 two contradicting inequalities, 6 two contradicting equalities.
Qp random_qp(unsigned k) {
  std::mt19937 rng(k);
  const auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  const int n = integer(7, 40);
  const int me = integer(0, n / 3);
  const int mi = integer(0, 120);
  Qp q;
  const MatrixXd M = MatrixXd::NullaryExpr(n, n, [&] { return uni(-1, 1); });
  q.H = M.transpose() * M / n + 1e-3 * MatrixXd::Identity(n, n);  // the classic controller's λ = 1e-3
  q.f = VectorXd::NullaryExpr(n, [&] { return uni(-3, 3); });
  const VectorXd xf = VectorXd::NullaryExpr(n, [&] { return uni(-1, 1); });
  q.A_eq = MatrixXd::NullaryExpr(me, n, [&] { return uni(-1, 1); });
  q.b_eq = q.A_eq * xf;
  q.A_in = MatrixXd::NullaryExpr(mi, n, [&] { return uni(-1, 1); });
  q.b_in = q.A_in * xf + VectorXd::NullaryExpr(mi, [&] { return uni(0, 1) < 0.33 ? 0.0 : uni(0, 1); });
  const int kind = static_cast<int>(k % 10);
  if (kind == 1 && mi >= 4) {
    q.kind = "duplicated rows";
    for (int i = 0; i < mi / 4; ++i) {
      const int a = integer(0, mi - 1), b = integer(0, mi - 1);
      q.A_in.row(b) = q.A_in.row(a);
      q.b_in(b) = q.b_in(a);
    }
  } else if (kind == 2 && me >= 2) {
    q.kind = "dependent equality";
    q.A_eq.row(me - 1) = 0.5 * q.A_eq.row(0) - 2 * q.A_eq.row(1);
    q.b_eq(me - 1) = 0.5 * q.b_eq(0) - 2 * q.b_eq(1);
  } else if (kind == 3 && mi >= 2) {
    q.kind = "zero rows";
    q.A_in.row(0).setZero();
    q.b_in(0) = 0.5;
  } else if (kind == 5) {
    q.kind = "contradicting inequalities";
    const VectorXd a = VectorXd::NullaryExpr(n, [&] { return uni(-1, 1); });
    q.A_in.conservativeResize(mi + 2, n);
    q.b_in.conservativeResize(mi + 2);
    q.A_in.row(mi) = a.transpose();          // a·x ≤ β
    q.b_in(mi) = a.dot(xf);
    q.A_in.row(mi + 1) = -a.transpose();     // a·x ≥ β + 0.5
    q.b_in(mi + 1) = -a.dot(xf) - 0.5;
    q.feasible = false;
  } else if (kind == 6 && me >= 1) {
    q.kind = "contradicting equalities";
    q.A_eq.conservativeResize(me + 1, n);
    q.b_eq.conservativeResize(me + 1);
    q.A_eq.row(me) = q.A_eq.row(0);
    q.b_eq(me) = q.b_eq(0) + 0.5;
    q.feasible = false;
  }
  return q;
}

QpResult solve(QpSolver& s, const Qp& q, VectorXd& x) {
  s.resize(static_cast<int>(q.H.rows()), static_cast<int>(q.A_eq.rows()), static_cast<int>(q.A_in.rows()));
  x.resize(q.H.rows());
  return s.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x);
}

// KKT at an optimum, scaled: primal feasibility, λ ≥ 0, complementarity, stationarity.
void expect_kkt(const QpSolver& s, const Qp& q, const VectorXd& x, const std::string& what) {
  const double scale = 1 + x.norm() + q.f.norm();
  if (q.A_eq.rows() > 0) {
    EXPECT_LT((q.A_eq * x - q.b_eq).cwiseAbs().maxCoeff(), 1e-8 * scale) << what;
  }
  const VectorXd& lambda = s.inequality_multipliers();
  if (q.A_in.rows() > 0) {
    const VectorXd slack = q.b_in - q.A_in * x;
    EXPECT_GT(slack.minCoeff(), -1e-8 * scale) << what;
    EXPECT_GE(lambda.minCoeff(), 0.0) << what;
    EXPECT_LT(slack.cwiseProduct(lambda).cwiseAbs().maxCoeff(), 1e-8 * scale * (1 + lambda.norm())) << what;
  }
  VectorXd g = q.H * x + q.f;
  if (q.A_eq.rows() > 0) g += q.A_eq.transpose() * s.equality_multipliers();
  if (q.A_in.rows() > 0) g += q.A_in.transpose() * lambda;
  EXPECT_LT(g.norm(), 1e-8 * scale * (1 + lambda.norm() + s.equality_multipliers().norm())) << what;
}

TEST(QpSolver, AgreesWithIpoptOn1000RandomQps) {
  int feasible = 0, infeasible = 0, same_verdict = 0, compared = 0, ipopt_gave_up = 0, degenerate = 0;
  double worst_x = 0, worst_obj = 0;
  QpSolver s;
  VectorXd x;
  for (unsigned k = 0; k < 1000; ++k) {
    const Qp q = random_qp(k);
    const std::string what = "seed " + std::to_string(k) + " (" + q.kind + ", n " + std::to_string(q.H.rows()) + ", " +
                             std::to_string(q.A_eq.rows()) + " eq, " + std::to_string(q.A_in.rows()) + " in)";
    const QpResult r = solve(s, q, x);
    const testing::IpoptAnswer ip = testing::solve_with_ipopt(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in);
    degenerate += std::string(q.kind) != "plain" && q.feasible;
    (q.feasible ? feasible : infeasible) += 1;
    // The verdict the construction knows, for both solvers.
    EXPECT_EQ(r.status, q.feasible ? QpStatus::kOptimal : QpStatus::kInfeasible) << what << ": " << to_string(r.status);
    if (q.feasible) {
      expect_kkt(s, q, x, what);
      if (!ip.solved) {  // then the KKT conditions above are the proof
        EXPECT_FALSE(ip.infeasible) << what << ": Ipopt calls a feasible QP infeasible (" << ip.status << ")";
        std::printf("%s: Ipopt %s (objective %.9g, here %.9g)\n", what.c_str(), ip.status.c_str(), ip.objective, r.objective);
        ++ipopt_gave_up;
        continue;
      }
      ++same_verdict;
      ++compared;
      const double dx = (x - ip.x).norm() / (1 + x.norm());
      const double dobj = std::abs(r.objective - ip.objective) / (1 + std::abs(r.objective));
      worst_x = std::max(worst_x, dx), worst_obj = std::max(worst_obj, dobj);
      EXPECT_LT(dx, 1e-6) << what << ": objective " << r.objective << " here, " << ip.objective << " Ipopt (" << ip.status << ")";
      EXPECT_LT(dobj, 1e-6) << what;
    } else {
      same_verdict += ip.infeasible;
      EXPECT_TRUE(ip.infeasible) << what << ": Ipopt says " << ip.status;
    }
  }
  std::printf("QPs: %d feasible (%d degenerate), %d infeasible; same verdict as Ipopt %d of %d; compared %d solutions: "
              "worst |dx|/(1+|x|) %.2e, worst objective %.2e; Ipopt did not reach its tolerance on %d feasible ones\n",
              feasible, degenerate, infeasible, same_verdict, feasible + infeasible, compared, worst_x, worst_obj, ipopt_gave_up);
  EXPECT_GE(feasible + infeasible, 1000);
  EXPECT_GT(infeasible, 100);
  EXPECT_GT(degenerate, 100);
  EXPECT_LE(ipopt_gave_up, 20) << "the comparison must cover nearly all feasible QPs";
}

TEST(QpSolver, WorkedExamplesHaveTheirKnownAnswers) {
  QpSolver s;
  VectorXd x(2);
  // min ½‖x − (2, 2)‖² s.t. x ≤ (1, 1): x = (1, 1), λ = (1, 1).
  s.resize(2, 0, 2);
  MatrixXd A_in = MatrixXd::Identity(2, 2), none(0, 2);
  QpResult r = s.solve(MatrixXd::Identity(2, 2), VectorXd::Constant(2, -2), none, VectorXd(0), A_in, VectorXd::Ones(2), x);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(x(0), 1, 1e-12);
  EXPECT_NEAR(x(1), 1, 1e-12);
  EXPECT_NEAR(s.inequality_multipliers()(0), 1, 1e-12);
  EXPECT_NEAR(r.objective, -3, 1e-12);  // ½·2 − 4
  // min ½‖x‖² s.t. x₀ + x₁ = 1: x = (½, ½), ν = −½.
  s.resize(2, 1, 0);
  MatrixXd A_eq(1, 2);
  A_eq << 1, 1;
  r = s.solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), A_eq, VectorXd::Ones(1), MatrixXd(0, 2), VectorXd(0), x);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(x(0), 0.5, 1e-12);
  EXPECT_NEAR(s.equality_multipliers()(0), -0.5, 1e-12);
  // x ≤ 0 and x ≥ 1 (as −x ≤ −1): infeasible, the second row named.
  s.resize(1, 0, 2);
  VectorXd y(1);
  MatrixXd A(2, 1);
  A << 1, -1;
  VectorXd b(2);
  b << 0, -1;
  r = s.solve(MatrixXd::Identity(1, 1), VectorXd::Constant(1, 0.5), MatrixXd(0, 1), VectorXd(0), A, b, y);
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_EQ(r.blocking, 0) << "x = −0.5 violates x ≥ 1 first, is added; then x ≤ 0 cannot be";
}

TEST(QpSolver, RefusesNanIndefiniteAndWrongSizes) {
  QpSolver s;
  s.resize(2, 0, 1);
  VectorXd x(2);
  const MatrixXd A = MatrixXd::Ones(1, 2);
  MatrixXd H = MatrixXd::Identity(2, 2);
  H(1, 1) = -1;
  EXPECT_EQ(s.solve(H, VectorXd::Zero(2), MatrixXd(0, 2), VectorXd(0), A, VectorXd::Ones(1), x).status, QpStatus::kNotConvex);
  H(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.solve(H, VectorXd::Zero(2), MatrixXd(0, 2), VectorXd(0), A, VectorXd::Ones(1), x).status, QpStatus::kBadInput);
  VectorXd b(1);
  b << std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), MatrixXd(0, 2), VectorXd(0), A, b, x).status, QpStatus::kBadInput);
  EXPECT_EQ(s.solve(MatrixXd::Identity(3, 3), VectorXd::Zero(3), MatrixXd(0, 3), VectorXd(0), A, VectorXd::Ones(1), x).status,
            QpStatus::kBadInput);
}

// Consecutive control cycles: the same constraints, a slowly moving target. The warm start adds the last optimum's
// active rows first: fewer iterations, the same solutions.
TEST(QpSolver, WarmStartFromThePreviousActiveSetSavesIterations) {
  Qp q = random_qp(4);  // plain
  while (q.A_in.rows() < 60) q = random_qp(static_cast<unsigned>(q.A_in.rows()) * 7 + 11);
  QpSolver warm, cold;
  VectorXd xw, xc;
  int iw = 0, ic = 0;
  for (int cycle = 0; cycle < 200; ++cycle) {
    q.f(0) += 1e-3;
    q.f(1) -= 2e-3;
    iw += solve(warm, q, xw).iterations;
    cold.forget_active_set();
    ic += solve(cold, q, xc).iterations;
    ASSERT_LT((xw - xc).norm(), 1e-9 * (1 + xc.norm())) << "cycle " << cycle;
  }
  std::printf("200 cycles, %d inequalities: %d iterations warm, %d cold\n", static_cast<int>(q.A_in.rows()), iw, ic);
  EXPECT_LT(iw, ic);
}

TEST(QpSolver, SolvesWithoutAllocatingOnceSized) {
  const Qp q = random_qp(40);
  QpSolver s;
  VectorXd x(q.H.rows());
  s.resize(static_cast<int>(q.H.rows()), static_cast<int>(q.A_eq.rows()), static_cast<int>(q.A_in.rows()));
  s.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x);
  duet::testing::AllocationScope scope;
  for (int i = 0; i < 50; ++i) s.solve(q.H, q.f, q.A_eq, q.b_eq, q.A_in, q.b_in, x);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace duet::ctrl
