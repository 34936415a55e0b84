// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/object_manipulation.hpp"

#include "duet/dq/decompositional.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/dq/twist_wrench.hpp"
#include "duet/kin/cdts.hpp"

namespace duet::kin {

using dq::DualQuaternion;

namespace {
Matrix16d block_diag(const Matrix8d& a, const Matrix8d& b) {
  Matrix16d m = Matrix16d::Zero();
  m.topLeftCorner<8, 8>() = a;
  m.bottomRightCorner<8, 8>() = b;
  return m;
}
}  // namespace

Matrix16d cooperative_pose_map(const DualQuaternion& x_s1, const DualQuaternion& x_s2, dq::SqrtBranch branch) {
  Matrix16d u = Matrix16d::Zero();
  u.topRightCorner<8, 8>() = dq::hminus8(dq::sqrt(relative_pose(x_s1, x_s2), branch));
  u.bottomLeftCorner<8, 8>() = dq::hplus8(dq::conj(x_s2));
  return u;
}

Matrix16d cooperative_twist_map() {
  Matrix16d u;
  const Matrix8d i = Matrix8d::Identity();
  u << 0.5 * i, 0.5 * i, i, -i;
  return u;
}

Matrix16d cooperative_wrench_map() {
  Matrix16d u;
  const Matrix8d i = Matrix8d::Identity();
  u << i, i, 0.5 * i, -0.5 * i;
  return u;
}

Matrix16d cooperative_velocity_map(const DualQuaternion& x_a, const DualQuaternion& x_r, const DualQuaternion& x_s1,
                                   const DualQuaternion& x_s2) {
  return block_diag(dq::generalized_jacobian_inverse(x_a), dq::generalized_jacobian_inverse(x_r)) *
         cooperative_twist_map() * block_diag(dq::generalized_jacobian(x_s1), dq::generalized_jacobian(x_s2));
}

Matrix16d cooperative_generalized_force_map(const DualQuaternion& x_a, const DualQuaternion& x_r,
                                            const DualQuaternion& x_s1, const DualQuaternion& x_s2) {
  return block_diag(dq::generalized_jacobian(x_a).transpose(), dq::generalized_jacobian(x_r).transpose()) *
         cooperative_wrench_map() *
         block_diag(dq::generalized_jacobian_inverse(x_s1).transpose(),
                    dq::generalized_jacobian_inverse(x_s2).transpose());
}

DualQuaternion virtual_stick_local(const DualQuaternion& x_E, const DualQuaternion& x_a) {
  return dq::tplus(dq::conj(x_E) * x_a);
}

dq::Quaternion virtual_stick(const DualQuaternion& x_E, const DualQuaternion& x_a) {
  return 2.0 * (dq::conj(dq::tplus(x_E)) * dq::tplus(x_a)).d;
}

Matrix16d stick_pose_map(const DualQuaternion& x_E1, const DualQuaternion& x_E2, const DualQuaternion& x_a) {
  return block_diag(dq::hminus8(virtual_stick_local(x_E1, x_a)), dq::hminus8(virtual_stick_local(x_E2, x_a)));
}

namespace {
Matrix8d stick_twist_block(const DualQuaternion& x_E, const DualQuaternion& x_a) {
  Matrix8d v = Matrix8d::Identity();
  v.topRightCorner<4, 4>() = dq::hcross4(-virtual_stick(x_E, x_a));
  return v;
}
}  // namespace

Matrix16d stick_twist_map(const DualQuaternion& x_E1, const DualQuaternion& x_E2, const DualQuaternion& x_a) {
  return block_diag(stick_twist_block(x_E1, x_a), stick_twist_block(x_E2, x_a));
}

Matrix16d stick_wrench_map(const DualQuaternion& x_E1, const DualQuaternion& x_E2, const DualQuaternion& x_a) {
  // [I S; 0 I]⁻ᵀ = [I 0; −Sᵀ I] = [I 0; S I] for the skew S = H×(−p).
  const auto block = [&](const DualQuaternion& x_E) {
    Matrix8d v = Matrix8d::Identity();
    v.bottomLeftCorner<4, 4>() = dq::hcross4(-virtual_stick(x_E, x_a));
    return v;
  };
  return block_diag(block(x_E1), block(x_E2));
}

}  // namespace duet::kin
