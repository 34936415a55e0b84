// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cooperative dual task-space (chapter 3): relative and absolute dual positions (def. 3.1, (3.1)–(3.2))
// and their Jacobians. Arm 1 is the left arm, arm 2 the right; both poses in one common frame.
//
// The Jacobian functions take J1 and J2 over one common joint vector (8 × n each), so the same code serves
// two independent arms (J1 = [J_1 0], J2 = [0 J_2], (3.15)) and a whole body whose arms share a trunk
// (definition 4.1, table 3), where the trunk columns of both are non-zero.
#include "duet/dq/log_exp.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

/// x_r = x2* x1 (3.1): pose of arm 1's effector in arm 2's effector frame.
inline dq::DualQuaternion relative_pose(const dq::DualQuaternion& x1, const dq::DualQuaternion& x2) {
  return dq::conj(x2) * x1;
}
/// x_a = x2 x_r^{1/2} (3.2). The default root is the thesis's (see dq::SqrtBranch); a flip of x_r's
/// hemisphere turns the absolute frame by π about the relative rotation axis.
inline dq::DualQuaternion absolute_pose(const dq::DualQuaternion& x1, const dq::DualQuaternion& x2,
                                        dq::SqrtBranch branch = dq::SqrtBranch::kThesis) {
  return x2 * dq::sqrt(relative_pose(x1, x2), branch);
}

/// J_r = H⁺(x2*) J1 + H⁻(x1) C8 J2 (3.15), 8 × n: vec8(ẋ_r) = J_r q̇.
Jacobian8 relative_pose_jacobian(const dq::DualQuaternion& x1, const Jacobian8& J1, const dq::DualQuaternion& x2,
                                 const Jacobian8& J2);

/// Exact J_a (8 × n) of absolute_pose(x1, x2, branch): J_a = H⁻(x_{r/2}) J2 + H⁺(x2) J_{r/2}, with the
/// derivative of the half rotation s = r_r^{1/2} from ṙ_r = ṡ s + s ṡ, i.e. (H⁻(s) + H⁺(s)) vec ṡ = vec ṙ_r,
/// solved in closed form, and J_{D(r/2)} = ¼ (H⁻(s) J_{p_r} + H⁺(p_r) J_s). The 4×4 system is singular only
/// when Re(s) = 0, i.e. a relative rotation of exactly 2π in the thesis branch; then ArgumentError is thrown
/// (the kShort branch keeps Re(s) ≥ cos(π/4) and never throws).
Jacobian8 absolute_pose_jacobian(const dq::DualQuaternion& x1, const Jacobian8& J1, const dq::DualQuaternion& x2,
                                 const Jacobian8& J2, dq::SqrtBranch branch = dq::SqrtBranch::kThesis);

/// The thesis's J_a with J_{P(r/2)} = ½ H⁻(r_{r/2}*) J_{P(r)} (3.20)–(3.22). **Approximate**: exact only when
/// the relative angular velocity is parallel to the relative rotation axis (docs/math-notes.md). Kept, labelled, so
/// numbers can be compared with the thesis and DQ Robotics; use absolute_pose_jacobian() for control.
Jacobian8 absolute_pose_jacobian_thesis(const dq::DualQuaternion& x1, const Jacobian8& J1,
                                        const dq::DualQuaternion& x2, const Jacobian8& J2);

/// Everything of the cooperative dual task-space at once.
struct CdtsState {
  dq::DualQuaternion x_r, x_a;
  Jacobian8 J_r, J_a;  ///< 8 × n, exact J_a
};

/// x_r, x_a, J_r and the exact J_a in one pass, sharing x_r^{1/2} and the columns of J_r (the hot call of the
/// planner). J1 and J2 are over one common joint vector (8 × n each). No heap allocation.
void cooperative_task_space(const dq::DualQuaternion& x1, const Jacobian8& J1, const dq::DualQuaternion& x2,
                            const Jacobian8& J2, CdtsState& out, dq::SqrtBranch branch = dq::SqrtBranch::kThesis);

/// Same for two independent arms, J1 (8 × n1) on q1 and J2 (8 × n2) on q2: the results are over [q1; q2]
/// (3.15), without building the embedded 8 × (n1 + n2) matrices first.
void two_arm_task_space(const dq::DualQuaternion& x1, const Jacobian8& J1, const dq::DualQuaternion& x2,
                        const Jacobian8& J2, CdtsState& out, dq::SqrtBranch branch = dq::SqrtBranch::kThesis);

/// Embeds two independent arms' Jacobians (8 × n1, 8 × n2) in the common joint vector [q1; q2]:
/// returns [J1 0] and [0 J2] (8 × (n1 + n2)).
void embed_two_arms(const Jacobian8& J1, const Jacobian8& J2, Jacobian8& J1_ext, Jacobian8& J2_ext);

}  // namespace duet::kin
