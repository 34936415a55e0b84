// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fixed-size and fixed-capacity Eigen types used across Duet's math. Nothing here allocates: the
// capacity of every "dynamic" matrix is bounded at compile time (docs/architecture.md).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace duet {

/// Most joints of one serial subsystem (an arm, a torso, a base).
inline constexpr int kMaxChainDof = 16;
/// Most joints of a whole body composed from subsystems (corollary 4.1).
inline constexpr int kMaxBodyDof = 48;

using Vector3d = Eigen::Vector3d;
using Vector4d = Eigen::Vector4d;
using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix4d = Eigen::Matrix4d;
using Matrix8d = Eigen::Matrix<double, 8, 8>;
using RowVector4d = Eigen::RowVector4d;

/// Joint vector of one chain (n <= kMaxChainDof) or one body (n <= kMaxBodyDof).
using VectorXq = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxBodyDof, 1>;
/// 8×n dual-quaternion Jacobian, vec8(ẋ) = J q̇ (eq. 2.24).
using Jacobian8 = Eigen::Matrix<double, 8, Eigen::Dynamic, 0, 8, kMaxBodyDof>;
/// 4×n Jacobian of a quaternion-valued quantity (translation 3.14, rotation).
using Jacobian4 = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxBodyDof>;
/// 1×n Jacobian of a scalar (squared distance 3.59).
using Jacobian1 = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxBodyDof>;

}  // namespace duet
