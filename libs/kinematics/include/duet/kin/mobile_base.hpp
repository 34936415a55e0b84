// SPDX-License-Identifier: Apache-2.0
#pragma once
// Planar mobile bases (section 4.2.1): pose x = r_z(φ) + ε ½ (x i + y j) r_z(φ) (4.10).
#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

/// Holonomic base on the configuration [x y φ].
class HolonomicBase {
 public:
  static constexpr int kDof = 3;
  /// Pose of the base frame in the world (4.10). q = [x, y, φ]. Throws ArgumentError on a wrong size.
  dq::DualQuaternion fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// 8 × 3 Jacobian on [ẋ ẏ φ̇] (4.11).
  Jacobian8 pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;
};

/// Differential-drive base: same pose, but the inputs are the wheel rates [ω_r, ω_l] (4.12):
/// [ẋ ẏ φ̇]ᵀ = [(r/2)cosφ (r/2)cosφ; (r/2)sinφ (r/2)sinφ; r/(2b) −r/(2b)] [ω_r ω_l]ᵀ,
/// r the wheel radius and b half the wheel track. Nonholonomic: no sideways motion.
class DifferentialDriveBase {
 public:
  static constexpr int kDof = 2;
  /// Throws ModelError unless wheel_radius > 0 and half_track > 0.
  DifferentialDriveBase(double wheel_radius, double half_track);
  double wheel_radius() const { return r_; }
  double half_track() const { return b_; }
  /// Pose from the configuration [x y φ] (3 entries).
  dq::DualQuaternion fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const { return holonomic_.fkm(q); }
  /// 3 × 2 map from wheel rates to [ẋ ẏ φ̇] at heading φ.
  Eigen::Matrix<double, 3, 2> wheel_map(double phi) const;
  /// 8 × 2 Jacobian on the wheel rates [ω_r, ω_l] at configuration q = [x y φ] (4.12 with 4.11).
  Jacobian8 pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  double r_, b_;
  HolonomicBase holonomic_;
};

}  // namespace duet::kin
