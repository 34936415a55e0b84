// SPDX-License-Identifier: Apache-2.0
#pragma once
// Kinematic control laws (sections 3.4–3.5, 4.2): set-point / feed-forward (3.53)–(3.55), augmented (3.56)
// and prioritized with N levels (3.57), with joint position and velocity limits.
//
// One priority level = one Task (stack several primitives with stack_tasks() for the augmented law).
// The result is the joint step Δq = q_k − q_{k−1} of the discrete law (3.55), or, read as a rate, q̇ (the
// gain absorbs the sampling period, as the thesis notes after (3.55)).
#include <span>

#include "duet/ctrl/primitives.hpp"
#include "duet/ctrl/pseudo_inverse.hpp"

namespace duet::ctrl {

enum class PriorityScheme {
  /// Literal (3.57), generalised: Δq = J1# u1 + Σ_{k≥2} (I − J_{A,k−1}# J_{A,k−1}) J_k# u_k, with J_{A,k−1} the
  /// stack of levels 1..k−1. Lower levels never disturb higher ones (for the pseudo-inverse), but a lower level
  /// is not corrected for what the higher levels already do.
  kThesis,
  /// Siciliano–Slotine recursion: Δq_k = Δq_{k−1} + (J_k P_{k−1})# (u_k − J_k Δq_{k−1}),
  /// P_k = P_{k−1} − (J_k P_{k−1})# J_k P_{k−1}. Same priority guarantee, better tracking of lower levels.
  kSicilianoSlotine,
};

/// Limits on the joint step. Empty vectors = unlimited. All in the units of Δq per call.
struct StepLimits {
  VectorXq q;         ///< current configuration (needed with position limits)
  VectorXq lower;     ///< position limits
  VectorXq upper;
  VectorXq max_step;  ///< |Δq_i| ≤ max_step_i (velocity limit × period)
};

enum class SolveStatus {
  kOk,
  kLimited,  ///< joints were locked at position limits and/or the step was scaled to respect velocity limits
  kInvalid,  ///< wrong sizes or non-finite input: the returned step is zero (safe stop)
};

struct SolveResult {
  VectorXq dq;          ///< the step (zero when kInvalid)
  SolveStatus status{SolveStatus::kOk};
  int locked_joints{0};  ///< joints held at a position limit
  double scale{1.0};     ///< uniform scale applied for velocity limits (direction kept)
  int infeasible_constraint{-1};  ///< solve_qp: the constraint row no step could satisfy (kInvalid), else −1
  int relaxed_constraint{-1};     ///< solve_qp: the soft row relaxed the most (its slack > 0), else −1
  double relaxed_by{0};           ///< ... by this much (the row's b units)
};

struct SolverOptions {
  InverseMethod inverse{};
  PriorityScheme scheme{PriorityScheme::kThesis};
};

/// Solves the levels in priority order (levels[0] highest). With one level this is (3.53)/(3.55) or the
/// augmented (3.56) law. Joint limits: a joint whose step would cross a position limit is locked (its column
/// removed from every level, so the priority order is kept among the remaining joints) and the system is
/// solved again; then the whole step is scaled by one factor so that every |Δq_i| ≤ max_step_i. Never throws
/// and never allocates: bad sizes or NaN give kInvalid and a zero step.
SolveResult solve(std::span<const Task> levels, const SolverOptions& options, const StepLimits& limits = {});

}  // namespace duet::ctrl
