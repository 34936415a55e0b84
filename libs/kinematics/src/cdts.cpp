// SPDX-License-Identifier: Apache-2.0
// The Jacobians are computed column by column with dual-quaternion products — H⁺(a) H⁻(b) vec c is a·c·b —
// which avoids 8×8 matrix products on dynamically sized Jacobians (4× faster at 14 DOF, see bench/).
#include "duet/kin/cdts.hpp"

#include "duet/error.hpp"

namespace duet::kin {

using dq::DualQuaternion;
using dq::Quaternion;

namespace {

inline DualQuaternion col_dq(const Jacobian8& J, int i) {
  const double* c = J.data() + 8 * i;  // column-major, 8 rows
  return {{c[0], c[1], c[2], c[3]}, {c[4], c[5], c[6], c[7]}};
}
inline void set_col(Jacobian8& J, int i, const DualQuaternion& x) {
  double* c = J.data() + 8 * i;
  c[0] = x.p.w, c[1] = x.p.x, c[2] = x.p.y, c[3] = x.p.z;
  c[4] = x.d.w, c[5] = x.d.x, c[6] = x.d.y, c[7] = x.d.z;
}
inline bool is_zero(const DualQuaternion& x) { return x == DualQuaternion{}; }

void check_cols(const Jacobian8& J1, const Jacobian8& J2, const char* who) {
  DUET_THROW_UNLESS(ArgumentError, J1.cols() == J2.cols(), who, ": J1 has ", J1.cols(), " columns, J2 has ",
                    J2.cols(), "; expected the same joint vector");
}

// Column i of J_r: vec(x2* ẋ1 + ẋ2* x1) for the unit-rate motion of joint i (3.15).
inline DualQuaternion relative_col(const DualQuaternion& x1, const DualQuaternion& x2c, const DualQuaternion& c1,
                                   const DualQuaternion& c2) {
  DualQuaternion r{};
  if (!is_zero(c1)) r = x2c * c1;
  if (!is_zero(c2)) r = r + dq::conj(c2) * x1;
  return r;
}

// ṡ from ṙ_r: (H⁻(s) + H⁺(s)) ṡ = ṙ_r, closed form for unit s = a + b (see header).
inline Quaternion half_rotation_rate(const Quaternion& s, const Quaternion& rdot) {
  const double s0 = 0.5 * (s.w * rdot.w + s.x * rdot.x + s.y * rdot.y + s.z * rdot.z);
  const double inv_a = 1.0 / s.w;
  return {s0, (0.5 * rdot.x - s.x * s0) * inv_a, (0.5 * rdot.y - s.y * s0) * inv_a, (0.5 * rdot.z - s.z * s0) * inv_a};
}

enum class HalfRate { kExact, kThesis };

// What every column of J_a needs: x_r (possibly flipped to −x_r for the short branch), its root s, p_r.
struct HalfRoot {
  DualQuaternion xr, s;
  Quaternion pr, rr_conj, sc;
  double sign;
};

HalfRoot half_root(const DualQuaternion& x1, const DualQuaternion& x2, bool short_branch, HalfRate mode) {
  HalfRoot h;
  h.xr = relative_pose(x1, x2);
  h.sign = short_branch && h.xr.p.w < 0.0 ? -1.0 : 1.0;
  if (h.sign < 0.0) h.xr = -h.xr;
  h.s = dq::pow(h.xr, 0.5);
  if (mode == HalfRate::kExact) {
    DUET_THROW_UNLESS(ArgumentError, std::abs(h.s.p.w) > 1e-12,
                      "absolute_pose_jacobian: relative rotation of 2π (Re r_r^{1/2} = ", h.s.p.w,
                      "): the thesis square-root branch has no derivative here; use SqrtBranch::kShort");
  }
  h.pr = dq::translation(h.xr);
  h.rr_conj = dq::conj(h.xr.p);
  h.sc = dq::conj(h.s.p);
  return h;
}

// Column of J_a from the column cr of J_r (unflipped) and the column c2 of J2.
inline DualQuaternion absolute_col(const HalfRoot& h, const DualQuaternion& x2, const DualQuaternion& cr_raw,
                                   const DualQuaternion& c2, HalfRate mode) {
  const DualQuaternion cr = h.sign > 0.0 ? cr_raw : -cr_raw;  // ẋ of the root's argument
  Quaternion pdot = 2.0 * (cr.d * h.rr_conj + h.xr.d * dq::conj(cr.p));  // ṗ_r = 2 (Ḋ P* + D Ṗ*) (3.14)
  pdot.w = 0.0;
  const Quaternion sdot = mode == HalfRate::kExact ? half_rotation_rate(h.s.p, cr.p) : 0.5 * (cr.p * h.sc);  // (3.20)
  const DualQuaternion half{sdot, 0.25 * (pdot * h.s.p + h.pr * sdot)};  // D(s) = ¼ p_r P(s)
  DualQuaternion col = x2 * half;
  if (!is_zero(c2)) col = col + c2 * h.s;
  return col;
}

Jacobian8 absolute_jacobian(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                            const Jacobian8& J2, bool short_branch, HalfRate mode) {
  const HalfRoot h = half_root(x1, x2, short_branch, mode);
  const DualQuaternion x2c = dq::conj(x2);
  const int n = static_cast<int>(J1.cols());
  Jacobian8 Ja(8, n);
  for (int i = 0; i < n; ++i) {
    const DualQuaternion c1 = col_dq(J1, i), c2 = col_dq(J2, i);
    set_col(Ja, i, absolute_col(h, x2, relative_col(x1, x2c, c1, c2), c2, mode));
  }
  return Ja;
}

}  // namespace

Jacobian8 relative_pose_jacobian(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                 const Jacobian8& J2) {
  check_cols(J1, J2, "relative_pose_jacobian");
  const DualQuaternion x2c = dq::conj(x2);
  const int n = static_cast<int>(J1.cols());
  Jacobian8 Jr(8, n);
  for (int i = 0; i < n; ++i) set_col(Jr, i, relative_col(x1, x2c, col_dq(J1, i), col_dq(J2, i)));
  return Jr;
}

Jacobian8 absolute_pose_jacobian(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                 const Jacobian8& J2, dq::SqrtBranch branch) {
  check_cols(J1, J2, "absolute_pose_jacobian");
  return absolute_jacobian(x1, J1, x2, J2, branch == dq::SqrtBranch::kShort, HalfRate::kExact);
}

Jacobian8 absolute_pose_jacobian_thesis(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                                        const Jacobian8& J2) {
  check_cols(J1, J2, "absolute_pose_jacobian_thesis");
  return absolute_jacobian(x1, J1, x2, J2, false, HalfRate::kThesis);
}

void cooperative_task_space(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2,
                            const Jacobian8& J2, CdtsState& out, dq::SqrtBranch branch) {
  check_cols(J1, J2, "cooperative_task_space");
  const HalfRoot h = half_root(x1, x2, branch == dq::SqrtBranch::kShort, HalfRate::kExact);
  const DualQuaternion x2c = dq::conj(x2);
  out.x_r = relative_pose(x1, x2);
  out.x_a = x2 * h.s;  // s is the root of the (possibly flipped) x_r, as absolute_pose() takes it
  const int n = static_cast<int>(J1.cols());
  out.J_r.resize(8, n);
  out.J_a.resize(8, n);
  for (int i = 0; i < n; ++i) {
    const DualQuaternion c1 = col_dq(J1, i), c2 = col_dq(J2, i);
    const DualQuaternion cr = relative_col(x1, x2c, c1, c2);
    set_col(out.J_r, i, cr);
    set_col(out.J_a, i, absolute_col(h, x2, cr, c2, HalfRate::kExact));
  }
}

void two_arm_task_space(const DualQuaternion& x1, const Jacobian8& J1, const DualQuaternion& x2, const Jacobian8& J2,
                        CdtsState& out, dq::SqrtBranch branch) {
  const int n1 = static_cast<int>(J1.cols()), n2 = static_cast<int>(J2.cols());
  DUET_THROW_UNLESS(ArgumentError, n1 + n2 <= kMaxBodyDof, "two_arm_task_space: ", n1 + n2, " joints exceed ",
                    kMaxBodyDof);
  const HalfRoot h = half_root(x1, x2, branch == dq::SqrtBranch::kShort, HalfRate::kExact);
  const DualQuaternion x2c = dq::conj(x2);
  out.x_r = relative_pose(x1, x2);
  out.x_a = x2 * h.s;
  out.J_r.resize(8, n1 + n2);
  out.J_a.resize(8, n1 + n2);
  const DualQuaternion zero{};
  for (int i = 0; i < n1; ++i) {  // arm 1 moves: ẋ_r = x2* ẋ1
    const DualQuaternion cr = x2c * col_dq(J1, i);
    set_col(out.J_r, i, cr);
    set_col(out.J_a, i, absolute_col(h, x2, cr, zero, HalfRate::kExact));
  }
  for (int i = 0; i < n2; ++i) {  // arm 2 moves: ẋ_r = ẋ2* x1
    const DualQuaternion c2 = col_dq(J2, i);
    const DualQuaternion cr = dq::conj(c2) * x1;
    set_col(out.J_r, n1 + i, cr);
    set_col(out.J_a, n1 + i, absolute_col(h, x2, cr, c2, HalfRate::kExact));
  }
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
