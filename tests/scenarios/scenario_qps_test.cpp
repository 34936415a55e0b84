// SPDX-License-Identifier: Apache-2.0
// The QP solver on the QPs real tasks produce, against Ipopt: each constrained scenario (hrc_keep_distance,
// two_arm_crossing, mobile_pouring_constrained, kuka_joint_limits) runs under `duet sim` in this process (the same
// planner core its process wraps), every level's QP is watched (ctrl::set_qp_observer), and a sample of them —
// every QP with a constraint row or joint bound active at the solution, up to a quota, and a few with none — is
// handed to Ipopt: the same verdict, and the solution and objective within 1e-6 (relative), as the random QPs of
// libs/control/test/qp_solver_test.cpp are checked. No DDS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "duet/ctrl/qp_law.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/lockstep/simulation.hpp"
#include "duet/testing/paths.hpp"
#include "ipopt_qp.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace ctrl = duet::ctrl;

// Placeholder rows solve_qp leaves in a level's QP: unbounded joint bounds (b ~ 1e20, which Ipopt reads as no bound
// at all) and zero equality rows (joints no level above holds). Dropped before Ipopt sees the QP; they constrain
// nothing.
constexpr double kNoBound = 1e19;

struct Captured {
  MatrixXd H, A_eq, A_in;
  VectorXd f, b_eq, b_in, x;
  ctrl::QpStatus status;
  int level, n;
  bool constraint_active, bound_active;
};

struct Capture {
  std::vector<Captured> qps;
  long seen{0}, with_active_constraint{0}, with_active_bound{0};
  // Sampled: QPs with a distance row active, with a joint bound (limit field or velocity limit) active, and others.
  int constraint_quota{120}, bound_quota{40}, other_quota{20};
};

void observe(const ctrl::QpLevelRecord& r, void* user) {
  auto& c = *static_cast<Capture*>(user);
  ++c.seen;
  const int n = static_cast<int>(r.H.rows());
  bool constraint = false, bound = false;
  if (r.result.status == ctrl::QpStatus::kOptimal) {
    const VectorXd slack = r.b_in - r.A_in * r.x;
    for (int i = 0; i < slack.size(); ++i) {
      if (std::abs(r.b_in[i]) >= kNoBound || slack[i] > 1e-9 * (1 + std::abs(r.b_in[i]))) continue;
      (i >= 2 * n ? constraint : bound) = true;
    }
  }
  c.with_active_constraint += constraint, c.with_active_bound += bound;
  const bool failed = r.result.status != ctrl::QpStatus::kOptimal;
  int& quota = (constraint || failed) ? c.constraint_quota : bound ? c.bound_quota : c.other_quota;
  // Thinned so that the sample spreads over the run (consecutive cycles pose nearly the same QP): every 13th with a
  // distance row active, every 29th with a bound, every 97th of the others; each that failed.
  const long stride = failed ? 1 : constraint ? 13 : bound ? 29 : 97;
  const long index = constraint ? c.with_active_constraint : bound ? c.with_active_bound : c.seen;
  if (quota <= 0 || index % stride != 0) return;
  --quota;
  c.qps.push_back({r.H, r.A_eq, r.A_in, r.f, r.b_eq, r.b_in, r.x, r.result.status, r.level, n, constraint, bound});
}

// The QP without solve_qp's placeholder rows.
void strip(const Captured& q, MatrixXd& A_eq, VectorXd& b_eq, MatrixXd& A_in, VectorXd& b_in) {
  std::vector<int> eq, in;
  for (int i = 0; i < q.A_eq.rows(); ++i)
    if (q.A_eq.row(i).cwiseAbs().maxCoeff() > 0) eq.push_back(i);
  for (int i = 0; i < q.A_in.rows(); ++i)
    if (std::abs(q.b_in[i]) < kNoBound && q.A_in.row(i).cwiseAbs().maxCoeff() > 0) in.push_back(i);
  A_eq = q.A_eq(eq, Eigen::all), b_eq = q.b_eq(eq);
  A_in = q.A_in(in, Eigen::all), b_in = q.b_in(in);
}

double objective(const Captured& q, const VectorXd& x) { return 0.5 * x.dot(q.H * x) + q.f.dot(x); }

struct Comparison {
  int compared{0}, same_verdict{0}, with_constraint{0}, with_bound{0}, ipopt_gave_up{0};
  double worst_x{0}, worst_obj{0};
};

Comparison compare_with_ipopt(const Capture& c, const std::string& scenario) {
  Comparison out;
  for (std::size_t k = 0; k < c.qps.size(); ++k) {
    const Captured& q = c.qps[k];
    MatrixXd A_eq, A_in;
    VectorXd b_eq, b_in;
    strip(q, A_eq, b_eq, A_in, b_in);
    const std::string what = scenario + " QP " + std::to_string(k) + " (level " + std::to_string(q.level) + ", n " +
                             std::to_string(q.n) + ", " + std::to_string(A_eq.rows()) + " eq, " + std::to_string(A_in.rows()) +
                             " in" + (q.constraint_active ? ", a constraint row active" : "") + ")";
    const auto ip = ctrl::testing::solve_with_ipopt(q.H, q.f, A_eq, b_eq, A_in, b_in);
    out.with_constraint += q.constraint_active, out.with_bound += q.bound_active;
    if (q.status != ctrl::QpStatus::kOptimal) {
      EXPECT_EQ(q.status, ctrl::QpStatus::kInfeasible) << what << ": " << ctrl::to_string(q.status);
      EXPECT_TRUE(ip.infeasible) << what << ": infeasible here, Ipopt says " << ip.status;
      out.same_verdict += ip.infeasible;
      continue;
    }
    if (!ip.solved) {
      EXPECT_FALSE(ip.infeasible) << what << ": Ipopt calls it infeasible (" << ip.status << ")";
      ++out.ipopt_gave_up;
      continue;
    }
    ++out.same_verdict, ++out.compared;
    const double dx = (q.x - ip.x).norm() / (1 + q.x.norm());
    const double here = objective(q, q.x), there = objective(q, ip.x);
    const double dobj = std::abs(here - there) / (1 + std::abs(here));
    out.worst_x = std::max(out.worst_x, dx), out.worst_obj = std::max(out.worst_obj, dobj);
    EXPECT_LT(dx, 1e-6) << what << ": objective " << here << " here, " << there << " Ipopt";
    EXPECT_LT(dobj, 1e-6) << what;
  }
  return out;
}

// A scenario and whether its constraints are distances (else joint limits, which are the QP's bounds).
class ScenarioQps : public ::testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(ScenarioQps, TheSolverAgreesWithIpoptOnTheQpsTheTaskPoses) {
  const std::string scenario = GetParam().first;
  const bool distances = GetParam().second;
  Capture capture;
  ctrl::set_qp_observer(&observe, &capture);
  duet::lockstep::SimOptions o;
  o.until_task_done = true;
  o.duration_s = 120;
  std::ostream quiet(nullptr);  // the components' logs: not needed here
  const auto result = duet::lockstep::run_simulation(
      duet::launch::load_deployment(duet::testing::source_path("deployments/" + scenario + ".yaml")), o, quiet);
  ctrl::set_qp_observer(nullptr, nullptr);
  EXPECT_EQ(result.exit_code, 0) << scenario << ": the task did not complete";
  const Comparison c = compare_with_ipopt(capture, scenario);
  std::printf("[ measured ] %s: %ld level QPs solved (%ld with a distance row active, %ld with a joint bound); %zu "
              "checked (%d with a distance row active, %d with a joint bound): same verdict as Ipopt %d of %zu, "
              "worst |dx|/(1+|x|) %.2e, worst objective %.2e; Ipopt short of its tolerance on %d\n",
              scenario.c_str(), capture.seen, capture.with_active_constraint, capture.with_active_bound, capture.qps.size(),
              c.with_constraint, c.with_bound, c.same_verdict, capture.qps.size(), c.worst_x, c.worst_obj, c.ipopt_gave_up);
  EXPECT_GT(distances ? c.with_constraint : c.with_bound, 20) << "the sample must include QPs whose constraints bind";
  EXPECT_LE(c.ipopt_gave_up, static_cast<int>(capture.qps.size()) / 20) << "the comparison must cover nearly all";
}

INSTANTIATE_TEST_SUITE_P(Constrained, ScenarioQps,
                         ::testing::Values(std::make_pair("hrc_keep_distance", true), std::make_pair("two_arm_crossing", true),
                                           std::make_pair("mobile_pouring_constrained", true),
                                           std::make_pair("kuka_joint_limits", false)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
