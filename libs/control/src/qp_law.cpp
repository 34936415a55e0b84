// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/qp_law.hpp"

#include <algorithm>
#include <cmath>

#include "problem_check.hpp"

namespace duet::ctrl {
namespace {

// A bound no step reaches: rows stay finite (the QP refuses infinities) and never bind.
constexpr double kUnbounded = 1e20;
// The damping the law uses with `inverse: pinv`: the QP needs H positive definite; the minimum-norm solution is the
// limit λ → 0, within ~λ²/σ² of this.
constexpr double kPinvDamping = 1e-6;

// Per joint, the step's bounds: the joint-limit field intersected with the velocity limit.
void bounds(const StepLimits& lim, int n, Eigen::VectorXd& lb, Eigen::VectorXd& ub) {
  for (int i = 0; i < n; ++i) {
    double lo = -kUnbounded, hi = kUnbounded;
    if (lim.max_step.size() == n) lo = -lim.max_step[i], hi = lim.max_step[i];
    if (lim.lower.size() == n) {
      if (std::isfinite(lim.lower[i])) lo = std::max(lo, lim.lower[i] - lim.q[i]);
      if (std::isfinite(lim.upper[i])) hi = std::min(hi, lim.upper[i] - lim.q[i]);
    }
    // Beyond a limit the field asks for more than the velocity limit allows: as fast as allowed, back.
    if (lo > hi) {
      if (lim.max_step.size() == n && lo > lim.max_step[i]) lo = hi = lim.max_step[i];
      else if (lim.max_step.size() == n && hi < -lim.max_step[i]) lo = hi = -lim.max_step[i];
      else lo = hi = 0.5 * (lo + hi);
    }
    lb[i] = lo, ub[i] = hi;
  }
}

// The shared check, finite velocity limits, and at most kMaxConstraintRows finite rows of n columns.
bool valid_input(std::span<const Task> levels, const StepLimits& lim, std::span<const LinearConstraint> constraints, int& n) {
  if (!detail::valid_problem(levels, lim, n) || constraints.size() > static_cast<std::size_t>(kMaxConstraintRows)) return false;
  if (lim.max_step.size() == n && !lim.max_step.allFinite()) return false;
  for (const LinearConstraint& c : constraints)
    if (c.a.size() != n || !c.a.allFinite() || !std::isfinite(c.b)) return false;
  return true;
}

}  // namespace

void QpLawWorkspace::size_for(int joints, int constraint_rows) {
  if (joints == n && constraint_rows == m) return;
  n = joints, m = constraint_rows;
  H.resize(n, n), N.resize(n, n), A_in.resize(2 * n + m, n), A_eq.resize(n, n), stacked.resize(kMaxTaskRows, n);
  f.resize(n), b_in.resize(2 * n + m), b_eq.resize(n), w.resize(n), dq.resize(n), lb.resize(n), ub.resize(n);
  held.assign(static_cast<std::size_t>(n), 0);
  for (QpSolver& s : qp) s.resize(n, n, 2 * n + m);
}

SolveResult solve_qp(std::span<const Task> levels, const SolverOptions& o, const StepLimits& lim, QpLawWorkspace& ws,
                     std::span<const LinearConstraint> constraints) {
  SolveResult res;
  int n = 0;
  if (!valid_input(levels, lim, constraints, n)) {
    res.dq = VectorXq::Zero(std::max(n, 0));
    res.status = SolveStatus::kInvalid;
    return res;
  }
  const int m = static_cast<int>(constraints.size());
  ws.size_for(n, m);
  const double lambda = o.inverse.kind == InverseKind::kDampedLeastSquares ? o.inverse.damping : kPinvDamping;
  bounds(lim, n, ws.lb, ws.ub);
  ws.dq.setZero();
  std::fill(ws.held.begin(), ws.held.end(), 0);
  int stacked_rows = 0;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const Task& t = levels[k];
    const VectorXt v = t.input();
    // N_k = I − J_A# J_A over the levels above (the thesis's projector), I for the first.
    ws.N.setIdentity();
    if (stacked_rows > 0) {
      const MatrixXt JA = ws.stacked.topRows(stacked_rows);
      ws.N.noalias() -= inverse_matrix(JA, o.inverse) * JA;
    }
    ws.H.noalias() = t.J.transpose() * t.J;
    ws.H.diagonal().array() += lambda * lambda;
    ws.f.noalias() = -(t.J.transpose() * v);
    // lb ≤ dq + N w ≤ ub as N w ≤ ub − dq and −N w ≤ dq − lb; joints held by a level above: e_iᵀ N w = 0.
    ws.A_in.topRows(n) = ws.N;
    ws.A_in.middleRows(n, n) = -ws.N;
    ws.b_in.head(n) = ws.ub - ws.dq;
    ws.b_in.segment(n, n) = ws.dq - ws.lb;
    for (int j = 0; j < m; ++j) {  // a (dq + N w) ≤ b
      const LinearConstraint& c = constraints[static_cast<std::size_t>(j)];
      ws.A_in.row(2 * n + j).noalias() = c.a * ws.N;
      double a_dq = 0;
      for (int i = 0; i < n; ++i) a_dq += c.a[i] * ws.dq[i];
      ws.b_in(2 * n + j) = c.b - a_dq;
    }
    for (int i = 0; i < n; ++i) {
      if (ws.held[static_cast<std::size_t>(i)]) ws.A_eq.row(i) = ws.N.row(i);
      else ws.A_eq.row(i).setZero();  // a zero row with b = 0: redundant, skipped by the solver
    }
    ws.b_eq.setZero();
    QpSolver& solver = ws.qp[k];
    const QpResult r = solver.solve(ws.H, ws.f, ws.A_eq, ws.b_eq, ws.A_in, ws.b_in, ws.w);
    if (r.status != QpStatus::kOptimal) {
      res.dq = VectorXq::Zero(n);
      res.status = SolveStatus::kInvalid;
      // Name a constraint row of the set that cannot hold together: the one that could not be added, or else one
      // of the active ones the joint bound collided with.
      if (r.status == QpStatus::kInfeasible && r.blocking >= 2 * n) res.infeasible_constraint = r.blocking - 2 * n;
      for (int j = 0; j < m && res.infeasible_constraint < 0 && r.status == QpStatus::kInfeasible; ++j)
        if (solver.is_active(2 * n + j)) res.infeasible_constraint = j;
      return res;
    }
    ws.dq.noalias() += ws.N * ws.w;
    const Eigen::VectorXd& mult = solver.inequality_multipliers();
    for (int i = 0; i < n; ++i)
      if (mult[i] > 0 || mult[n + i] > 0) ws.held[static_cast<std::size_t>(i)] = 1;
    if (k + 1 < levels.size() && stacked_rows + t.J.rows() <= kMaxTaskRows) {
      ws.stacked.middleRows(stacked_rows, t.J.rows()) = t.J;
      stacked_rows += static_cast<int>(t.J.rows());
    }
  }
  res.dq = ws.dq.cwiseMax(ws.lb).cwiseMin(ws.ub);  // rounding only: the QP kept them
  for (int i = 0; i < n; ++i) {
    const double tol = 1e-12 * (1 + std::abs(res.dq[i]));
    if (res.dq[i] <= ws.lb[i] + tol || res.dq[i] >= ws.ub[i] - tol) ++res.locked_joints;
  }
  if (!res.dq.allFinite()) {
    res.dq.setZero();
    res.status = SolveStatus::kInvalid;
    return res;
  }
  if (res.locked_joints > 0) res.status = SolveStatus::kLimited;
  return res;
}

}  // namespace duet::ctrl
