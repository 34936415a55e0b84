// SPDX-License-Identifier: Apache-2.0
#pragma once
// Generalised inverses used by the kinematic control laws: the Moore–Penrose pseudo-inverse (via SVD, for
// the thesis's laws 3.53–3.57) and damped least squares J† = Jᵀ (J Jᵀ + λ² I)⁻¹ (4.13), optionally with
// singular-value-adaptive damping. Dual-quaternion Jacobians have 8 rows but rank ≤ 6 (the unit-norm
// constraints), so J Jᵀ is always singular: undamped DLS is not an option for them.
#include "duet/ctrl/types.hpp"

namespace duet::ctrl {

enum class InverseKind { kPseudoInverse, kDampedLeastSquares };

struct InverseMethod {
  InverseKind kind{InverseKind::kPseudoInverse};
  /// DLS: constant damping λ (λ² is added to J Jᵀ). Must be > 0 for dual-quaternion tasks.
  double damping{1e-3};
  /// Adaptive DLS (Nakamura/Chiaverini): λ² = damping² + (1 − (σ/ε)²) max_damping² when σ < ε, where σ is the
  /// `rank`-th largest singular value of J (rank 6 for a dual-position task). 0 disables.
  double adaptive_threshold{0.0};
  double max_damping{0.1};
  int rank{6};
  /// Pseudo-inverse: singular values below this absolute tolerance are treated as zero.
  double tolerance{1e-9};
};

/// x = J# b for J (m × n), b (m): the minimum-norm least-squares solution (pseudo-inverse) or the DLS
/// solution. No heap allocation for m ≤ kMaxTaskRows, n ≤ kMaxBodyDof.
Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBodyDof, 1> inverse_solve(const MatrixXt& J, const VectorXt& b,
                                                                          const InverseMethod& method);

/// The explicit generalised inverse J# (n × m).
MatrixXtT inverse_matrix(const MatrixXt& J, const InverseMethod& method);

/// The damping λ² that `method` applies to J (0 for the pseudo-inverse).
double damping_squared(const MatrixXt& J, const InverseMethod& method);

}  // namespace duet::ctrl
