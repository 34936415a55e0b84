// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/pseudo_inverse.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>

namespace duet::ctrl {

namespace {
using MatrixMm = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxTaskRows>;
using VectorXq = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBodyDof, 1>;

MatrixMm damped_gram(const MatrixXt& J, double lambda2) {
  MatrixMm a = J * J.transpose();
  a.diagonal().array() += lambda2;
  return a;
}
}  // namespace

double damping_squared(const MatrixXt& J, const InverseMethod& m) {
  if (m.kind == InverseKind::kPseudoInverse) return 0.0;
  double l2 = m.damping * m.damping;
  if (m.adaptive_threshold > 0.0) {
    // Singular values of J from the eigenvalues of J Jᵀ (m × m, small).
    const MatrixMm g = J * J.transpose();
    Eigen::SelfAdjointEigenSolver<MatrixMm> es(g, Eigen::EigenvaluesOnly);
    const auto& ev = es.eigenvalues();  // ascending
    const int r = std::clamp(m.rank, 1, static_cast<int>(ev.size()));
    const double sigma = std::sqrt(std::max(0.0, ev[ev.size() - r]));
    if (sigma < m.adaptive_threshold) {
      const double ratio = sigma / m.adaptive_threshold;
      l2 += (1.0 - ratio * ratio) * m.max_damping * m.max_damping;
    }
  }
  return l2;
}

namespace {
// V Σ⁺ Uᵀ b with singular values below the absolute tolerance dropped. An absolute cut (not Eigen's relative
// one) matters in the priority recursion, where a fully used null space leaves J P ≈ 1e-16 and a relative
// threshold would invert rounding noise.
template <typename Rhs>
auto svd_solve(const MatrixXt& J, const Rhs& b, double tolerance) {
  Eigen::JacobiSVD<MatrixXt> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  auto s = svd.singularValues();
  for (int i = 0; i < s.size(); ++i) s[i] = s[i] > tolerance ? 1.0 / s[i] : 0.0;
  return (svd.matrixV() * (s.asDiagonal() * (svd.matrixU().transpose() * b))).eval();
}
}  // namespace

VectorXq inverse_solve(const MatrixXt& J, const VectorXt& b, const InverseMethod& m) {
  if (m.kind == InverseKind::kPseudoInverse) return svd_solve(J, b, m.tolerance);
  const Eigen::LLT<MatrixMm> llt(damped_gram(J, damping_squared(J, m)));
  return J.transpose() * llt.solve(b);
}

MatrixXtT inverse_matrix(const MatrixXt& J, const InverseMethod& m) {
  const MatrixMm I = MatrixMm::Identity(J.rows(), J.rows());
  if (m.kind == InverseKind::kPseudoInverse) return svd_solve(J, I, m.tolerance);
  const Eigen::LLT<MatrixMm> llt(damped_gram(J, damping_squared(J, m)));
  return J.transpose() * llt.solve(I);
}

}  // namespace duet::ctrl
