// SPDX-License-Identifier: Apache-2.0
#pragma once
// A dense, strictly convex quadratic program, solved exactly:
//
//   minimise ½ xᵀ H x + fᵀ x   subject to   A_eq x = b_eq,   A_in x ≤ b_in        (H symmetric positive definite)
//
// by the dual active-set method of Goldfarb and Idnani (Math. Programming 27:1–33, 1983): start at the unconstrained
// minimum −H⁻¹f, add violated constraints one at a time while the dual stays feasible, dropping the active one that
// would turn its multiplier negative. Every iterate is optimal for the constraints it holds, so the method ends
// either at the optimum or with a proof that the violated constraint cannot be satisfied together with the active
// ones (infeasible). The factorisations are kept as H = L Lᵀ, J = L⁻ᵀ Q, and R upper triangular with
// Jᵀ N_active = [R; 0], updated by Givens rotations as constraints come and go.
//
// Sized once for a task (`resize`); `solve` then allocates nothing. Warm start: the inequalities active at the
// previous optimum are added first when violated — at 1 kHz consecutive QPs differ little, so most of the active
// set carries over.
#include <Eigen/Dense>

#include <vector>

namespace duet::ctrl {

enum class QpStatus {
  kOptimal,
  kInfeasible,     ///< the constraints admit no x; `QpResult::blocking` names the row that could not be added
  kNotConvex,      ///< H is not (numerically) positive definite
  kMaxIterations,  ///< the iteration limit was reached (degenerate cycling); x is the last iterate
  kBadInput,       ///< sizes differ from `resize`, or a number is not finite
};
const char* to_string(QpStatus s);

struct QpResult {
  QpStatus status{QpStatus::kBadInput};
  int iterations{0};    ///< constraints added or dropped
  int active{0};        ///< constraints active at the end (equalities included)
  double objective{0};  ///< ½ xᵀHx + fᵀx at x
  /// Infeasible: the row that could not be satisfied — an inequality j as j, an equality i as −1 − i; else 0.
  int blocking{0};
};

class QpSolver {
 public:
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

  /// Sizes every work array for `n` variables, `m_eq` equalities and `m_in` inequalities (allocates; forgets the
  /// warm-start set when the sizes change).
  void resize(int n, int m_eq, int m_in);
  int variables() const { return n_; }

  /// Solves the QP; `x` (n) receives the solution (or the last iterate when not optimal). Allocation-free.
  QpResult solve(const MatrixRef& H, const VectorRef& f, const MatrixRef& A_eq, const VectorRef& b_eq, const MatrixRef& A_in,
                 const VectorRef& b_in, Eigen::VectorXd& x);

  /// The Lagrange multipliers of the last solve: λ_in ≥ 0 per inequality (0 when inactive), ν_eq per equality, so
  /// that H x + f + A_eqᵀ ν_eq + A_inᵀ λ_in = 0 at an optimum.
  const Eigen::VectorXd& inequality_multipliers() const { return lambda_in_; }
  const Eigen::VectorXd& equality_multipliers() const { return nu_eq_; }
  /// Whether inequality j was active when the last solve ended (with kInfeasible: the rows that, with `blocking`,
  /// cannot hold together).
  bool is_active(int j) const { return in_active_[static_cast<std::size_t>(j)] != 0; }
  /// Whether inequality j was active at the last optimum (the warm-start set).
  bool was_active(int j) const { return was_active_[static_cast<std::size_t>(j)] != 0; }
  /// Start the next solve cold.
  void forget_active_set();

 private:
  // Constraint c in the method's form n_cᵀx ≥ b_c: equalities 0..m_eq-1 as given, inequalities m_eq + j negated.
  void load_row(const MatrixRef& A_eq, const VectorRef& b_eq, const MatrixRef& A_in, const VectorRef& b_in, int c);
  void step_directions();  // d = Jᵀ n⁺, z = J₂ d₂, r = R⁻¹ d₁
  void add_active(int c);  // after a full step: R grows by d's rotated column
  void drop_active(int k);  // position k of the active list
  bool is_equality(int c) const { return c < me_; }

  int n_{0}, me_{0}, mi_{0}, q_{0};
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd d_, z_, r_, u_, np_, slack_, row_norm_, lambda_in_, nu_eq_;
  double bp_{0};
  std::vector<int> active_;          // constraint index per active position
  std::vector<char> in_active_;      // per inequality: active now
  std::vector<char> was_active_;     // per inequality: active at the last optimum
};

}  // namespace duet::ctrl
