// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/task_solver.hpp"

#include <algorithm>
#include <cmath>

#include "problem_check.hpp"

namespace duet::ctrl {

namespace {

using Mask = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBodyDof, 1>;

// One pass of the priority law with columns masked (0 = locked joint).
VectorXq solve_masked(std::span<const Task> levels, const SolverOptions& o, const Mask& mask, int n) {
  VectorXq dq = VectorXq::Zero(n);
  if (o.scheme == PriorityScheme::kThesis) {
    MatrixXt stacked(0, n);  // J_A of the levels solved so far
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const MatrixXt J = levels[k].J * mask.asDiagonal();
      VectorXq v = inverse_solve(J, levels[k].input(), o.inverse);
      if (k > 0) v -= inverse_solve(stacked, stacked * v, o.inverse);  // (I − J_A# J_A) v
      dq += v;
      if (k + 1 < levels.size()) {
        const int r = static_cast<int>(stacked.rows());
        if (r + J.rows() > kMaxTaskRows) break;  // cannot project further: keep higher levels exact
        stacked.conservativeResize(r + J.rows(), n);
        stacked.bottomRows(J.rows()) = J;
      }
    }
    return dq;
  }
  MatrixXn P = MatrixXn::Identity(n, n);
  for (const Task& t : levels) {
    const MatrixXt J = t.J * mask.asDiagonal();
    const MatrixXt JP = J * P;
    const MatrixXtT JPinv = inverse_matrix(JP, o.inverse);
    dq += JPinv * (t.input() - J * dq);
    P -= JPinv * JP;
  }
  return dq;
}

}  // namespace

SolveResult solve(std::span<const Task> levels, const SolverOptions& o, const StepLimits& lim) {
  SolveResult res;
  int n = 0;
  if (!detail::valid_problem(levels, lim, n)) {
    res.dq = VectorXq::Zero(std::max(n, 0));
    res.status = SolveStatus::kInvalid;
    return res;
  }
  Mask mask = Mask::Ones(n);
  const bool pos = lim.lower.size() == n;
  for (int iter = 0; iter <= n; ++iter) {
    res.dq = solve_masked(levels, o, mask, n);
    for (int i = 0; i < n; ++i)
      if (mask[i] == 0.0) res.dq[i] = 0.0;
    if (!pos) break;
    bool locked_any = false;
    for (int i = 0; i < n; ++i) {
      if (mask[i] == 0.0) continue;
      const double next = lim.q[i] + res.dq[i];
      if ((next > lim.upper[i] && res.dq[i] > 0.0) || (next < lim.lower[i] && res.dq[i] < 0.0)) {
        mask[i] = 0.0;
        ++res.locked_joints;
        locked_any = true;
      }
    }
    if (!locked_any) break;
  }
  if (lim.max_step.size() == n) {
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(res.dq[i]);
      if (a > lim.max_step[i]) res.scale = std::min(res.scale, lim.max_step[i] / a);
    }
    res.dq *= res.scale;
  }
  if (!res.dq.allFinite()) {
    res.dq.setZero();
    res.status = SolveStatus::kInvalid;
    return res;
  }
  if (res.locked_joints > 0 || res.scale < 1.0) res.status = SolveStatus::kLimited;
  return res;
}

bool detail::valid_problem(std::span<const Task> levels, const StepLimits& lim, int& n) {
  if (levels.empty() || levels.size() > detail::kMaxLevels) return false;
  n = static_cast<int>(levels[0].J.cols());
  if (n == 0) return false;
  for (const Task& t : levels) {
    if (t.J.cols() != n || t.error.size() != t.J.rows()) return false;
    if (t.feedforward.size() != 0 && t.feedforward.size() != t.error.size()) return false;
    if (!t.J.allFinite() || !t.error.allFinite() || !std::isfinite(t.gain)) return false;
    if (t.feedforward.size() != 0 && !t.feedforward.allFinite()) return false;
  }
  const bool pos = lim.lower.size() != 0 || lim.upper.size() != 0;
  if (pos && (lim.q.size() != n || lim.lower.size() != n || lim.upper.size() != n || !lim.q.allFinite())) return false;
  if (lim.max_step.size() != 0 && lim.max_step.size() != n) return false;
  return true;
}

}  // namespace duet::ctrl
