// SPDX-License-Identifier: Apache-2.0
#pragma once
// The reference the QP solver is checked against: the same QP handed to Ipopt (an interior-point NLP solver,
// Debian's coinor-libipopt-dev) through its TNLP interface, dense.
#include <Eigen/Dense>

#include <string>

namespace duet::ctrl::testing {

struct IpoptAnswer {
  bool solved{false};      ///< Ipopt reported Solve_Succeeded (to the tolerance asked for)
  bool infeasible{false};  ///< Ipopt reported Infeasible_Problem_Detected (or its restoration phase failed)
  std::string status;      ///< Ipopt's ApplicationReturnStatus, as a word
  Eigen::VectorXd x;
  double objective{0};
};

/// min ½xᵀHx + fᵀx s.t. A_eq x = b_eq, A_in x ≤ b_in, with tolerances tight enough to compare at 1e-6.
IpoptAnswer solve_with_ipopt(const Eigen::MatrixXd& H, const Eigen::VectorXd& f, const Eigen::MatrixXd& A_eq,
                             const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in);

}  // namespace duet::ctrl::testing
