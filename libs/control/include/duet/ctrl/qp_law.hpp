// SPDX-License-Identifier: Apache-2.0
#pragma once
// `law: qp` — the prioritized law of task_solver.hpp with hard inequality constraints, one QP per level:
//
//   level k:  w_k = argmin ½‖J_k w − v_k‖² + ½λ²‖w‖²   s.t.  lb ≤ Δq_{k−1} + N_k w ≤ ub,  and the rows held at a bound
//             by a higher level stay there (e_iᵀ N_k w = 0): a strict hierarchy;        Δq_k = Δq_{k−1} + N_k w_k
//
// with v_k = gain·e + feed-forward, λ the DLS damping, N_1 = I and N_k = I − J_A# J_A over the levels above (the
// thesis's scheme, (3.57)) — so that with no bound active each level's QP has the damped least-squares solution
// w = J_k# v_k and the law gives exactly the prioritized law's step. This is DQ Robotics' classic QP controller
// (H = JᵀJ + λI, f = −Jᵀv) per level. The bounds are the joint limits in vector-field form — Δq_i ≥ (q_min − q)/h
// and Δq_i ≤ (q_max − q)/h, the joint approaching its limit at most exponentially with time constant h (Marinho &
// Adorno's joint-limit VFI with η = 1/h) — intersected with the velocity limits |Δq_i| ≤ max_step_i; a joint beyond a
// limit is brought back as fast as its velocity limit allows.
#include <array>
#include <span>

#include "duet/ctrl/qp_solver.hpp"
#include "duet/ctrl/task_solver.hpp"
#include "duet/ctrl/vfi.hpp"

namespace duet::ctrl {

/// Most general constraint rows (distance VFIs) one solve takes.
inline constexpr int kMaxConstraintRows = 32;

/// What one `solve_qp` needs between calls, sized once for n joints and m constraint rows (no allocation afterwards
/// while n and m stay).
struct QpLawWorkspace {
  /// One solver per level: each starts from its own level's active set of the previous call (consecutive control
  /// cycles differ little).
  std::array<QpSolver, 8> qp;
  Eigen::MatrixXd H, A_in, A_eq, N, stacked;  ///< sized for the first level: n + soft variables
  Eigen::VectorXd f, b_in, b_eq, z, w, dq, lb, ub, allowed;
  std::vector<char> held;  ///< per joint: at a bound with a positive multiplier in a higher level
  std::vector<int> soft;   ///< the soft rows' indices
  int n{-1}, m{-1}, ms{-1};
  void size_for(int joints, int constraint_rows, int soft_rows);
};

/// One level's QP as `solve_qp` posed it (rows 0..n−1 and n..2n−1 of A_in the joint bounds, 2n.. the constraint
/// rows; in the first level, with soft rows, the variables [w; s] and the rows s ≥ 0 last; zero rows of A_eq are
/// placeholders the solver skips) and the solver's answer. Views into the workspace,
/// valid only during the observer's call.
struct QpLevelRecord {
  int level;
  Eigen::Ref<const Eigen::MatrixXd> H, A_eq, A_in;
  Eigen::Ref<const Eigen::VectorXd> f, b_eq, b_in, x;
  const QpResult& result;
};
using QpObserver = void (*)(const QpLevelRecord& record, void* user);

/// Process-wide: `observer(record, user)` after every level `solve_qp` solves; nullptr (the default) for none. For
/// checking the solver from outside on the QPs real tasks produce (the scenario QPs against Ipopt); unset it costs
/// one atomic load per level.
void set_qp_observer(QpObserver observer, void* user) noexcept;

/// The law above. `limits` as for solve(): q, lower, upper (already divided by the horizon h, as the planner gives
/// them) and max_step; empty vectors = unbounded. `constraints`: hard rows a·q̇ ≤ b at every level (at most
/// kMaxConstraintRows; e.g. vector_field_inequality rows; soft ones relaxed as LinearConstraint says, the most relaxed
/// in `relaxed_constraint`). Status kLimited when a bound is active (locked_joints counts the joints at one); kInvalid
/// with a zero step for bad input, or when no step satisfies every bound and hard row — then `infeasible_constraint`
/// names the row that could not be met (−1: a joint bound, or bad input).
SolveResult solve_qp(std::span<const Task> levels, const SolverOptions& options, const StepLimits& limits, QpLawWorkspace& ws,
                     std::span<const LinearConstraint> constraints = {});

}  // namespace duet::ctrl
