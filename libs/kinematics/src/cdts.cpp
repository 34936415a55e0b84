// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/cdts.hpp"

#include "duet/dq/hamilton.hpp"
#include "duet/error.hpp"
#include "duet/kin/task_jacobians.hpp"

namespace duet::kin {

using dq::DualQuaternion;
using dq::Quaternion;

Jacobian8 relative_pose_jacobian(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                 const Jacobian8& J2) {
  DUET_THROW_UNLESS(ArgumentError, J1.cols() == J2.cols(), "relative_pose_jacobian: J1 has ", J1.cols(),
                    " columns, J2 has ", J2.cols(), "; expected the same joint vector");
  return dq::hplus8(dq::conj(x2)) * J1 + dq::hminus8(x1) * dq::c8() * J2;
}

namespace {

// Derivative of s = r^{1/2} given ṙ (columns of Jr, 4 × n): solve (H⁻(s) + H⁺(s)) ṡ = ṙ.
// H⁻(s) + H⁺(s) = 2 [a −bᵀ; b a I] with s = a + b; for unit s its inverse applied to c = (c0, cv) is
// ṡ0 = (a c0 + b·cv)/2, ṡv = (cv/2 − b ṡ0)/a.
Jacobian4 half_rotation_jacobian(const Quaternion& s, const Jacobian4& Jr) {
  const double a = s.w;
  DUET_THROW_UNLESS(ArgumentError, std::abs(a) > 1e-12,
                    "absolute_pose_jacobian: relative rotation of 2π (Re r_r^{1/2} = ", a,
                    "): the thesis square-root branch has no derivative here; use SqrtBranch::kShort");
  const Eigen::Vector3d b(s.x, s.y, s.z);
  Jacobian4 Js(4, Jr.cols());
  for (int i = 0; i < Jr.cols(); ++i) {
    const double c0 = Jr(0, i);
    const Eigen::Vector3d cv = Jr.col(i).tail<3>();
    const double s0 = 0.5 * (a * c0 + b.dot(cv));
    Js(0, i) = s0;
    Js.col(i).tail<3>() = (0.5 * cv - b * s0) / a;
  }
  return Js;
}

Jacobian8 absolute_from_half(const DualQuaternion& x2, const Jacobian8& J2, const DualQuaternion& xr,
                             const Jacobian8& Jr, const DualQuaternion& s, const Jacobian4& Js) {
  // D(s) = ¼ p_r P(s)  =>  J_{D(s)} = ¼ (H⁻(P(s)) J_{p_r} + H⁺(p_r) J_{P(s)}).
  const Jacobian4 Jpr = translation_jacobian(Jr, xr);
  const Quaternion pr = dq::translation(xr);
  Jacobian8 Jhalf(8, Jr.cols());
  Jhalf.topRows<4>() = Js;
  Jhalf.bottomRows<4>() = 0.25 * (dq::hminus4(s.p) * Jpr + dq::hplus4(pr) * Js);
  return dq::hminus8(s) * J2 + dq::hplus8(x2) * Jhalf;
}

}  // namespace

Jacobian8 absolute_pose_jacobian(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                 const Jacobian8& J2, dq::SqrtBranch branch) {
  DualQuaternion xr = relative_pose(x1, x2);
  Jacobian8 Jr = relative_pose_jacobian(x1, J1, x2, J2);
  if (branch == dq::SqrtBranch::kShort && xr.p.w < 0.0) {
    xr = -xr;  // the root is taken of −x_r, whose Jacobian is −J_r
    Jr = -Jr;
  }
  const DualQuaternion s = dq::pow(xr, 0.5);
  const Jacobian4 Js = half_rotation_jacobian(s.p, Jr.topRows<4>());
  return absolute_from_half(x2, J2, xr, Jr, s, Js);
}

Jacobian8 absolute_pose_jacobian_thesis(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                        const Jacobian8& J2) {
  const DualQuaternion xr = relative_pose(x1, x2);
  const Jacobian8 Jr = relative_pose_jacobian(x1, J1, x2, J2);
  const DualQuaternion s = dq::pow(xr, 0.5);
  const Jacobian4 Js = 0.5 * dq::hminus4(dq::conj(s.p)) * Jr.topRows<4>();  // (3.20), approximate
  return absolute_from_half(x2, J2, xr, Jr, s, Js);
}

void embed_two_arms(const Jacobian8& J1, const Jacobian8& J2, Jacobian8& J1_ext, Jacobian8& J2_ext) {
  const int n1 = static_cast<int>(J1.cols()), n2 = static_cast<int>(J2.cols());
  DUET_THROW_UNLESS(ArgumentError, n1 + n2 <= kMaxBodyDof, "embed_two_arms: ", n1 + n2, " joints exceed ",
                    kMaxBodyDof);
  J1_ext.setZero(8, n1 + n2);
  J2_ext.setZero(8, n1 + n2);
  J1_ext.leftCols(n1) = J1;
  J2_ext.rightCols(n2) = J2;
}

}  // namespace duet::kin
