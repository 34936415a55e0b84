// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/mobile_base.hpp"

#include <cmath>

#include "duet/error.hpp"

namespace duet::kin {

using dq::DualQuaternion;
using dq::Quaternion;

DualQuaternion HolonomicBase::fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  DUET_THROW_UNLESS(ArgumentError, q.size() == 3, "base: q has ", q.size(), " entries, expected 3 [x, y, phi]");
  const Quaternion r{std::cos(0.5 * q[2]), 0, 0, std::sin(0.5 * q[2])};
  return dq::from_rotation_translation(r, {0, q[0], q[1], 0});
}

Jacobian8 HolonomicBase::pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const DualQuaternion x = fkm(q);
  const Quaternion& r = x.p;
  Jacobian8 J(8, 3);
  // ∂/∂x = ε ½ i r, ∂/∂y = ε ½ j r, ∂/∂φ = t⁺(x) ½ k r = ½ k r + ε ¼ p k r.
  const DualQuaternion dx{{}, 0.5 * (Quaternion{0, 1, 0, 0} * r)};
  const DualQuaternion dy{{}, 0.5 * (Quaternion{0, 0, 1, 0} * r)};
  const Quaternion kr = Quaternion{0, 0, 0, 1} * r;
  const DualQuaternion dphi{0.5 * kr, 0.25 * (Quaternion{0, q[0], q[1], 0} * kr)};
  J.col(0) = dx.vec8();
  J.col(1) = dy.vec8();
  J.col(2) = dphi.vec8();
  return J;
}

DifferentialDriveBase::DifferentialDriveBase(double wheel_radius, double half_track)
    : r_(wheel_radius), b_(half_track) {
  DUET_THROW_UNLESS(ModelError, std::isfinite(r_) && r_ > 0.0, "differential base: wheel_radius is ", r_,
                    ", expected > 0 (m)");
  DUET_THROW_UNLESS(ModelError, std::isfinite(b_) && b_ > 0.0, "differential base: half_track is ", b_,
                    ", expected > 0 (m)");
}

Eigen::Matrix<double, 3, 2> DifferentialDriveBase::wheel_map(double phi) const {
  Eigen::Matrix<double, 3, 2> n;
  const double c = 0.5 * r_ * std::cos(phi), s = 0.5 * r_ * std::sin(phi), w = r_ / (2.0 * b_);
  n << c, c, s, s, w, -w;
  return n;
}

Jacobian8 DifferentialDriveBase::pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const Jacobian8 Jh = holonomic_.pose_jacobian(q);
  return Jh * wheel_map(q[2]);
}

}  // namespace duet::kin
