// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/qp_law.hpp"

#include <algorithm>
#include <atomic>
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
    if (c.a.size() != n || !c.a.allFinite() || !std::isfinite(c.b) || !(c.soft_weight >= 0) || !std::isfinite(c.soft_weight)) return false;
  return true;
}

struct Observer {
  QpObserver call;
  void* user;
};
std::atomic<const Observer*> g_observer{nullptr};

}  // namespace

void set_qp_observer(QpObserver observer, void* user) noexcept {
  // Set once by a test before the solves it watches; the previous one is kept alive (never freed) so that a solve
  // already holding it cannot read freed memory.
  g_observer.store(observer ? new Observer{observer, user} : nullptr, std::memory_order_release);
}

void QpLawWorkspace::size_for(int joints, int constraint_rows, int soft_rows) {
  if (joints == n && constraint_rows == m && soft_rows == ms) return;
  n = joints, m = constraint_rows, ms = soft_rows;
  const int nz = n + ms, rows = 2 * n + m + ms;
  H.resize(nz, nz), N.resize(n, n), A_in.resize(rows, nz), A_eq.resize(n, nz), stacked.resize(kMaxTaskRows, n);
  f.resize(nz), b_in.resize(rows), b_eq.resize(n), z.resize(nz), w.resize(n), dq.resize(n), lb.resize(n), ub.resize(n);
  allowed.resize(m);
  held.assign(static_cast<std::size_t>(n), 0);
  soft.reserve(static_cast<std::size_t>(kMaxConstraintRows));
  qp[0].resize(nz, n, rows);
  for (std::size_t k = 1; k < qp.size(); ++k) qp[k].resize(n, n, 2 * n + m);
}

namespace {

// Level k's QP into ws: variables w (n) — and, in the first level, the soft rows' slacks s (ms) — with
//   min ½‖J w − v‖² + ½λ²‖w‖² (+ Σ ½ρ_j s_j²)  s.t.  lb ≤ dq + N w ≤ ub,  a_j (dq + N w) ≤ b_j + allowed_j (+ s_j),
//   s ≥ 0,  e_iᵀ N w = 0 for the joints held above.
void pose_level(const Task& t, const VectorXt& v, double lambda, bool first, std::span<const LinearConstraint> constraints,
                QpLawWorkspace& ws) {
  const int n = ws.n, m = ws.m, ms = first ? ws.ms : 0, nz = n + ms;
  auto H = ws.H.topLeftCorner(nz, nz);
  auto A_in = ws.A_in.topLeftCorner(2 * n + m + ms, nz);
  H.setZero(), A_in.setZero();
  H.topLeftCorner(n, n).noalias() = t.J.transpose() * t.J;
  H.topLeftCorner(n, n).diagonal().array() += lambda * lambda;
  ws.f.head(nz).setZero();
  ws.f.head(n).noalias() = -(t.J.transpose() * v);
  A_in.topLeftCorner(n, n) = ws.N;
  A_in.block(n, 0, n, n) = -ws.N;
  ws.b_in.head(n) = ws.ub - ws.dq;
  ws.b_in.segment(n, n) = ws.dq - ws.lb;
  for (int j = 0; j < m; ++j) {
    const LinearConstraint& c = constraints[static_cast<std::size_t>(j)];
    A_in.block(2 * n + j, 0, 1, n).noalias() = c.a * ws.N;
    double a_dq = 0;
    for (int i = 0; i < n; ++i) a_dq += c.a[i] * ws.dq[i];
    ws.b_in(2 * n + j) = c.b + ws.allowed[j] - a_dq;
  }
  for (int k = 0; k < ms; ++k) {  // a_j (dq + N w) − s_k ≤ b_j, −s_k ≤ 0, cost ½ρ s_k²
    const int j = ws.soft[static_cast<std::size_t>(k)];
    A_in(2 * n + j, n + k) = -1;
    A_in(2 * n + m + k, n + k) = -1;
    ws.b_in(2 * n + m + k) = 0;
    H(n + k, n + k) = constraints[static_cast<std::size_t>(j)].soft_weight;
  }
  auto A_eq = ws.A_eq.topLeftCorner(n, nz);
  A_eq.setZero();
  for (int i = 0; i < n; ++i)  // a zero row with b = 0 (not held): redundant, skipped by the solver
    if (ws.held[static_cast<std::size_t>(i)]) A_eq.block(i, 0, 1, n) = ws.N.row(i);
  ws.b_eq.setZero();
}

}  // namespace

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
  int ms = 0;
  for (const LinearConstraint& c : constraints) ms += c.soft_weight > 0;
  ws.size_for(n, m, ms);
  ws.soft.clear();
  for (int j = 0; j < m; ++j)
    if (constraints[static_cast<std::size_t>(j)].soft_weight > 0) ws.soft.push_back(j);
  ws.allowed.setZero();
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
    const bool first = k == 0;
    pose_level(t, v, lambda, first, constraints, ws);
    const int nz = n + (first ? ms : 0), rows = 2 * n + m + (first ? ms : 0);
    Eigen::VectorXd& x = first ? ws.z : ws.w;
    QpSolver& solver = ws.qp[k];
    const auto H = ws.H.topLeftCorner(nz, nz);
    const auto A_eq = ws.A_eq.topLeftCorner(n, nz);
    const auto A_in = ws.A_in.topLeftCorner(rows, nz);
    const auto f = ws.f.head(nz);
    const auto b_in = ws.b_in.head(rows);
    const QpResult r = solver.solve(H, f, A_eq, ws.b_eq, A_in, b_in, x);
    if (const Observer* obs = g_observer.load(std::memory_order_acquire))
      obs->call({static_cast<int>(k), H, A_eq, A_in, f, ws.b_eq, b_in, x, r}, obs->user);
    if (r.status != QpStatus::kOptimal) {
      res.dq = VectorXq::Zero(n);
      res.status = SolveStatus::kInvalid;
      // Name a constraint row of the set that cannot hold together: the one that could not be added, or else one
      // of the active ones the joint bound collided with.
      if (r.status == QpStatus::kInfeasible && r.blocking >= 2 * n && r.blocking < 2 * n + m) res.infeasible_constraint = r.blocking - 2 * n;
      for (int j = 0; j < m && res.infeasible_constraint < 0 && r.status == QpStatus::kInfeasible; ++j)
        if (solver.is_active(2 * n + j)) res.infeasible_constraint = j;
      return res;
    }
    ws.dq.noalias() += ws.N * x.head(n);
    // What the first level relaxed, the levels below keep as the row's bound (they cannot relax it further).
    for (int s = 0; first && s < ms; ++s) {
      const int j = ws.soft[static_cast<std::size_t>(s)];
      ws.allowed[j] = std::max(0.0, x[n + s]);
      if (ws.allowed[j] > res.relaxed_by) res.relaxed_by = ws.allowed[j], res.relaxed_constraint = j;
    }
    const Eigen::VectorXd& mult = solver.inequality_multipliers();
    for (int i = 0; i < n; ++i)
      if (mult[i] > 0 || mult[n + i] > 0) ws.held[static_cast<std::size_t>(i)] = 1;
    if (k + 1 < levels.size() && stacked_rows + t.J.rows() <= kMaxTaskRows) {
      ws.stacked.middleRows(stacked_rows, t.J.rows()) = t.J;
      stacked_rows += static_cast<int>(t.J.rows());
    }
  }
  // A relaxation below the solver's tolerance is none.
  if (res.relaxed_by <= 1e-12) res.relaxed_by = 0, res.relaxed_constraint = -1;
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
