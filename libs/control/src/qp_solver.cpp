// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/qp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace duet::ctrl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A constraint counts as violated below −kFeasTol·(1 + |b| + ‖n‖‖x‖): relative, so that scaling a row changes nothing.
constexpr double kFeasTol = 1e-10;
// A new constraint is dependent on the active ones when ‖d₂‖ ≤ kDepTol·‖d‖ (no direction left that moves it).
constexpr double kDepTol = 1e-11;

bool all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m) { return m.allFinite(); }

// The rotation (c, s) with [c s; −s c]·[a; b] = [h; 0]. √(a² + b²) directly: std::hypot's care for over- and
// underflow costs tens of ns per call, and a solve makes hundreds of these; magnitudes outside [1e-150, 1e150]
// (never in a kinematic QP, whose rows are Jacobians and gains) still take hypot.
void givens(double a, double b, double& c, double& s, double& h) {
  const double m = std::max(std::abs(a), std::abs(b));
  h = (m < 1e150 && m > 1e-150) ? std::sqrt(a * a + b * b) : std::hypot(a, b);
  if (h == 0) {
    c = 1, s = 0;
    return;
  }
  c = a / h, s = b / h;
}

// Columns i and j of M ← (c·M_i + s·M_j, −s·M_i + c·M_j).
void rotate_columns(Eigen::MatrixXd& M, int i, int j, double c, double s) {
  for (Eigen::Index k = 0; k < M.rows(); ++k) {
    const double a = M(k, i), b = M(k, j);
    M(k, i) = c * a + s * b;
    M(k, j) = -s * a + c * b;
  }
}

}  // namespace

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kNotConvex: return "not convex";
    case QpStatus::kMaxIterations: return "iteration limit";
    case QpStatus::kBadInput: return "bad input";
  }
  return "?";
}

void QpSolver::resize(int n, int m_eq, int m_in) {
  if (n == n_ && m_eq == me_ && m_in == mi_ && J_.rows() == n) return;  // sized already: nothing to allocate
  was_active_.assign(static_cast<std::size_t>(m_in), 0);
  n_ = n, me_ = m_eq, mi_ = m_in;
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n);
  llt_.compute(Eigen::MatrixXd::Identity(n, n));  // sizes its storage; every later compute() reuses it
  J_.resize(n, n);
  R_.resize(n, n);
  d_.resize(n), z_.resize(n), r_.resize(n), u_.resize(n), np_.resize(n);
  slack_.resize(m_in), row_norm_.resize(m_in), lambda_in_.resize(m_in), nu_eq_.resize(m_eq);
  active_.assign(static_cast<std::size_t>(n), -1);
  in_active_.assign(static_cast<std::size_t>(m_in), 0);
}

void QpSolver::forget_active_set() { std::fill(was_active_.begin(), was_active_.end(), 0); }

void QpSolver::load_row(const MatrixRef& A_eq, const VectorRef& b_eq, const MatrixRef& A_in, const VectorRef& b_in, int c) {
  if (is_equality(c)) {
    np_ = A_eq.row(c).transpose();
    bp_ = b_eq(c);
  } else {
    np_ = -A_in.row(c - me_).transpose();
    bp_ = -b_in(c - me_);
  }
}

void QpSolver::step_directions() {
  d_.noalias() = J_.transpose() * np_;
  z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
  r_.head(q_) = d_.head(q_);
  R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
}

void QpSolver::add_active(int c) {
  // Rotate d's entries q+1..n-1 into d_q (and J's columns with them), so that J's first q+1 columns span the active
  // normals and d's first q+1 entries are R's new column.
  for (int j = n_ - 1; j > q_; --j) {
    double cs, sn, h;
    givens(d_(j - 1), d_(j), cs, sn, h);
    if (sn == 0) continue;
    d_(j - 1) = h, d_(j) = 0;
    rotate_columns(J_, j - 1, j, cs, sn);
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_[static_cast<std::size_t>(q_)] = c;
  if (!is_equality(c)) in_active_[static_cast<std::size_t>(c - me_)] = 1;
  ++q_;
}

void QpSolver::drop_active(int k) {
  const int c = active_[static_cast<std::size_t>(k)];
  if (!is_equality(c)) in_active_[static_cast<std::size_t>(c - me_)] = 0;
  // Remove column k of R (and entry k of u and the active list); R is then upper Hessenberg from column k on:
  // rotations of rows j, j+1 (and of J's columns j, j+1) make it triangular again.
  for (int j = k; j < q_ - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    active_[static_cast<std::size_t>(j)] = active_[static_cast<std::size_t>(j + 1)];
  }
  --q_;
  for (int j = k; j < q_; ++j) {
    double cs, sn, h;
    givens(R_(j, j), R_(j + 1, j), cs, sn, h);
    if (sn == 0) continue;
    for (int col = j; col < q_; ++col) {
      const double a = R_(j, col), b = R_(j + 1, col);
      R_(j, col) = cs * a + sn * b;
      R_(j + 1, col) = -sn * a + cs * b;
    }
    R_(j + 1, j) = 0;
    rotate_columns(J_, j, j + 1, cs, sn);
  }
}

QpResult QpSolver::solve(const MatrixRef& H, const VectorRef& f, const MatrixRef& A_eq, const VectorRef& b_eq, const MatrixRef& A_in,
                         const VectorRef& b_in, Eigen::VectorXd& x) {
  QpResult res;
  const bool sizes = H.rows() == n_ && H.cols() == n_ && f.size() == n_ && A_eq.rows() == me_ && b_eq.size() == me_ &&
                     A_in.rows() == mi_ && b_in.size() == mi_ && (me_ == 0 || A_eq.cols() == n_) &&
                     (mi_ == 0 || A_in.cols() == n_) && x.size() == n_;
  if (!sizes || !all_finite(H) || !all_finite(f) || !all_finite(A_eq) || !all_finite(b_eq) || !all_finite(A_in) ||
      !all_finite(b_in))
    return res;  // kBadInput: NaN never passes into the factorisation
  llt_.compute(H);
  if (llt_.info() != Eigen::Success) {
    res.status = QpStatus::kNotConvex;
    return res;
  }
  // J = L⁻ᵀ (H⁻¹ = J Jᵀ), x = −H⁻¹ f: the unconstrained minimum.
  J_.setIdentity();
  llt_.matrixL().solveInPlace(J_);
  J_.transposeInPlace();
  x = -f;
  llt_.solveInPlace(x);
  q_ = 0;
  std::fill(in_active_.begin(), in_active_.end(), 0);
  for (int j = 0; j < mi_; ++j) row_norm_(j) = A_in.row(j).norm();
  lambda_in_.setZero();
  nu_eq_.setZero();
  const int max_iterations = 10 * (n_ + me_ + mi_) + 10;
  const auto finish = [&](QpStatus s, int blocking) {
    res.status = s;
    res.blocking = blocking;
    res.active = q_;
    d_.noalias() = H * x;  // scratch: no temporary
    res.objective = 0.5 * x.dot(d_) + f.dot(x);
    for (int k = 0; k < q_; ++k) {
      const int c = active_[static_cast<std::size_t>(k)];
      if (is_equality(c)) nu_eq_(c) = -u_(k);  // n = a for an equality: H x + f = N u → ν = −u
      else lambda_in_(c - me_) = u_(k);        // n = −a: H x + f = −aᵀu → λ = u
    }
    if (s == QpStatus::kOptimal)
      for (int j = 0; j < mi_; ++j) was_active_[static_cast<std::size_t>(j)] = in_active_[static_cast<std::size_t>(j)];
    return res;
  };
  // Equalities first: each is added with a full step (no inequality is active yet, so none can block).
  for (int i = 0; i < me_; ++i) {
    load_row(A_eq, b_eq, A_in, b_in, i);
    // A zero row (the qp law's placeholder for a joint no level above holds) says 0 = b: nothing to factor.
    if (np_.isZero(0.0)) {
      if (std::abs(bp_) <= 1e3 * kFeasTol * (1 + std::abs(bp_))) continue;  // as a dependent row, below
      return finish(QpStatus::kInfeasible, -1 - i);
    }
    step_directions();
    const double s = np_.dot(x) - bp_;
    const double tol = kFeasTol * (1 + std::abs(bp_) + np_.norm() * x.norm());
    if (d_.tail(n_ - q_).norm() <= kDepTol * d_.norm()) {
      if (std::abs(s) <= 1e3 * tol) continue;  // a combination of the ones already held: redundant
      return finish(QpStatus::kInfeasible, -1 - i);
    }
    const double t = -s / z_.dot(np_);
    x += t * z_;
    u_.head(q_) -= t * r_.head(q_);
    u_(q_) = t;
    add_active(i);
    ++res.iterations;
  }
  // Inequalities: the previous optimum's active ones first, then the most violated, until none is violated.
  for (;;) {
    int p = -1;
    if (mi_ > 0) {
      slack_.noalias() = A_in * x;
      slack_ = b_in - slack_;  // ≥ 0 when satisfied
      const double xnorm = x.norm();
      double worst = 0, worst_known = 0;
      int known = -1;
      for (int j = 0; j < mi_; ++j) {
        if (in_active_[static_cast<std::size_t>(j)]) continue;
        const double tol = kFeasTol * (1 + std::abs(b_in(j)) + row_norm_(j) * xnorm);
        if (slack_(j) >= -tol) continue;
        if (slack_(j) < worst) worst = slack_(j), p = j;
        if (was_active_[static_cast<std::size_t>(j)] && slack_(j) < worst_known) worst_known = slack_(j), known = j;
      }
      if (known >= 0) p = known;
    }
    if (p < 0) return finish(QpStatus::kOptimal, 0);
    const int c = me_ + p;
    load_row(A_eq, b_eq, A_in, b_in, c);
    double s = np_.dot(x) - bp_;  // < 0
    double up = 0;                // the new constraint's multiplier
    for (;;) {
      if (++res.iterations > max_iterations) return finish(QpStatus::kMaxIterations, 0);
      step_directions();
      // Dual step bound: the first active inequality whose multiplier would reach zero.
      double t1 = kInf;
      int k = -1;
      const double rtol = 1e-13 * (1 + r_.head(q_).cwiseAbs().maxCoeff());
      for (int j = 0; j < q_; ++j) {
        if (is_equality(active_[static_cast<std::size_t>(j)]) || r_(j) <= rtol) continue;
        const double t = u_(j) / r_(j);
        if (t < t1) t1 = t, k = j;
      }
      const bool dependent = d_.tail(n_ - q_).norm() <= kDepTol * d_.norm();
      if (dependent) {
        if (k < 0) return finish(QpStatus::kInfeasible, p);  // no primal direction and no active one to give up
        u_.head(q_) -= t1 * r_.head(q_);
        up += t1;
        drop_active(k);
        continue;
      }
      const double t2 = -s / z_.dot(np_);
      const double t = std::min(t1, t2);
      x += t * z_;
      s += t * z_.dot(np_);
      u_.head(q_) -= t * r_.head(q_);
      up += t;
      if (t2 <= t1) {
        u_(q_) = up;
        add_active(c);
        break;
      }
      drop_active(k);
    }
  }
}

}  // namespace duet::ctrl
