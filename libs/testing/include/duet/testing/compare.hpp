// SPDX-License-Identifier: Apache-2.0
#pragma once
// One matrix-compare helper (Drake's CompareMatrices) and an error-text matcher.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>
#include <string>

#include "duet/dq/dual_quaternion.hpp"

namespace duet::testing {

/// Passes when a and b have the same shape and max |a − b| ≤ tol; else prints both and the difference.
template <typename A, typename B>
::testing::AssertionResult compare_matrices(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                            double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "shape mismatch: " << a.rows() << "×" << a.cols() << " vs "
                                         << b.rows() << "×" << b.cols();
  }
  const double err = (a.derived().template cast<double>() - b.derived().template cast<double>())
                         .cwiseAbs()
                         .maxCoeff();
  if (err <= tol && std::isfinite(err)) return ::testing::AssertionSuccess();
  const Eigen::IOFormat f(8, 0, ", ", "\n", "[", "]");
  return ::testing::AssertionFailure() << "max |a−b| = " << err << " > tol " << tol << "\na =\n"
                                       << a.format(f) << "\nb =\n"
                                       << b.format(f) << "\na−b =\n"
                                       << (a - b).format(f);
}

inline ::testing::AssertionResult compare_dq(const dq::DualQuaternion& a, const dq::DualQuaternion& b,
                                             double tol) {
  return compare_matrices(a.vec8(), b.vec8(), tol);
}

}  // namespace duet::testing

/// Expects `stmt` to throw `ExType` whose what() contains every one of the given substrings.
#define DUET_EXPECT_THROWS_MESSAGE(stmt, ExType, ...)                                               \
  do {                                                                                             \
    try {                                                                                          \
      stmt;                                                                                        \
      ADD_FAILURE() << "expected " #ExType " from: " #stmt;                                        \
    } catch (const ExType& e__) {                                                                  \
      for (const std::string& s__ : std::initializer_list<std::string>{__VA_ARGS__}) {                                               \
        EXPECT_NE(std::string(e__.what()).find(s__), std::string::npos)                            \
            << "message \"" << e__.what() << "\" lacks \"" << s__ << "\"";                         \
      }                                                                                            \
    }                                                                                              \
  } while (false)
