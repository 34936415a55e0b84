// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fixed-capacity matrices of the controllers: no heap in the 1 kHz path.
#include "duet/dq/types.hpp"

namespace duet::ctrl {

/// Most rows of one priority level (three stacked dual-position primitives).
inline constexpr int kMaxTaskRows = 24;

using MatrixXt = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskRows, kMaxBodyDof>;  ///< m × n
using VectorXt = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskRows, 1>;                         ///< m
using MatrixXtT = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBodyDof, kMaxTaskRows>; ///< n × m
using MatrixXn = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxBodyDof, kMaxBodyDof>;   ///< n × n

}  // namespace duet::ctrl
