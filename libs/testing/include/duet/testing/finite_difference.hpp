// SPDX-License-Identifier: Apache-2.0
#pragma once
// Central finite differences, column by column. Step h = 1e-6: the truncation error is O(h²) ≈ 1e-12 times
// the third derivative and the rounding error O(ε/h) ≈ 1e-10, so agreement to ~1e-8 is expected for the
// smooth, O(1)-scaled maps tested here; tests use 1e-7 to leave a margin.
#include <Eigen/Core>

namespace duet::testing {

inline constexpr double kFdStep = 1e-6;
inline constexpr double kFdTolerance = 1e-7;

/// Jacobian of f: Rⁿ → R^m at q by central differences. `f` returns an Eigen column vector.
template <int M, typename F, typename Vec>
Eigen::Matrix<double, M, Eigen::Dynamic> numerical_jacobian(F&& f, const Vec& q, double h = kFdStep) {
  const int n = static_cast<int>(q.size());
  Eigen::Matrix<double, M, Eigen::Dynamic> J(M, n);
  for (int i = 0; i < n; ++i) {
    Vec qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    J.col(i) = (f(qp) - f(qm)) / (2.0 * h);
  }
  return J;
}

}  // namespace duet::testing
