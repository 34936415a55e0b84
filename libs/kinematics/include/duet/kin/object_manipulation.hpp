// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cooperative dual task-space of a firmly grasped object (section 3.3): theorem 3.1 (U_x, U_ξ, U_f at the
// tips of the virtual sticks), corollary 3.2 (U_ẋ, U_Γ in generalized coordinates) and theorem 3.2 (V_x, V_ξ,
// V_f from the end-effectors to the stick tips). Stacked vectors are 16 × 1: [vec8 of arm 1; vec8 of arm 2]
// and [absolute; relative].
#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/log_exp.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

using Matrix16d = Eigen::Matrix<double, 16, 16>;
using Vector16d = Eigen::Matrix<double, 16, 1>;

/// U_x of theorem 3.1: [vec x_a; vec x_r] = U_x [vec x_s1; vec x_s2], with x_r = x_s2* x_s1 and
/// x_a = x_s2 x_r^{1/2}: U_x = [0 H⁻(x_r^{1/2}); H⁺(x_s2*) 0].
Matrix16d cooperative_pose_map(const dq::DualQuaternion& x_s1, const dq::DualQuaternion& x_s2,
                               dq::SqrtBranch branch = dq::SqrtBranch::kThesis);
/// U_ξ: [ξ_a; ξ_r] = U_ξ [ξ_s1; ξ_s2], ξ_a = (ξ_s1 + ξ_s2)/2, ξ_r = ξ_s1 − ξ_s2 (lemma 3.4).
Matrix16d cooperative_twist_map();
/// U_f: [f_a; f_r] = U_f [f_s1; f_s2], f_a = f_s1 + f_s2, f_r = (f_s1 − f_s2)/2 (lemma 3.3, α = −β = ½).
Matrix16d cooperative_wrench_map();

/// U_ẋ of corollary 3.2: [ẋ_a; ẋ_r'] = U_ẋ [ẋ_s1; ẋ_s2], i.e. diag(G_a⁻¹, G_r'⁻¹) U_ξ diag(G_s1, G_s2).
/// `x_rel_twist_frame` is the pose whose generalized Jacobian maps ẋ_r' to the relative twist ξ_r; the
/// thesis's print of this subscript is garbled, so the caller names it. Satisfies U_ẋᵀ = U_Γ⁻¹.
Matrix16d cooperative_velocity_map(const dq::DualQuaternion& x_a, const dq::DualQuaternion& x_rel_twist_frame,
                                   const dq::DualQuaternion& x_s1, const dq::DualQuaternion& x_s2);
/// U_Γ of corollary 3.2: diag(G_aᵀ, G_r'ᵀ) U_f diag(G_s1⁻ᵀ, G_s2⁻ᵀ).
Matrix16d cooperative_generalized_force_map(const dq::DualQuaternion& x_a, const dq::DualQuaternion& x_rel_twist_frame,
                                            const dq::DualQuaternion& x_s1, const dq::DualQuaternion& x_s2);

/// Virtual stick of arm i (3.50)–(3.51): p_{Ei,a}^{Ei} = t⁺(x_Ei* x_a), a pure translation in Ei's frame.
dq::DualQuaternion virtual_stick_local(const dq::DualQuaternion& x_E, const dq::DualQuaternion& x_a);
/// The stick vector p_{Ei,a} = 2 D(t⁺(x_Ei)* t⁺(x_a)) expressed in the reference frame (3.50)–(3.51).
dq::Quaternion virtual_stick(const dq::DualQuaternion& x_E, const dq::DualQuaternion& x_a);

/// V_x of theorem 3.2: x_s = V_x x_E, V_x = diag(H⁻(p_{E1,a}^{E1}), H⁻(p_{E2,a}^{E2})) (3.49).
Matrix16d stick_pose_map(const dq::DualQuaternion& x_E1, const dq::DualQuaternion& x_E2, const dq::DualQuaternion& x_a);
/// V_ξ of theorem 3.2: ξ_s = V_ξ ξ_E, V_ξi = [I H×(−p_{Ei,a}); 0 I] (3.49)–(3.50).
Matrix16d stick_twist_map(const dq::DualQuaternion& x_E1, const dq::DualQuaternion& x_E2, const dq::DualQuaternion& x_a);
/// V_f: f_s = V_f f_E, the wrench at the stick tips from the wrenches at the end-effectors.
/// Thesis erratum: (3.49) prints V_f = V_ξᵀ, but virtual work (ξ_sᵀ f_s = ξ_Eᵀ f_E for all ξ) forces
/// V_f = V_ξ⁻ᵀ; with V_ξᵀ the moment M_s = M_E + p × F has the wrong sign. See
/// ObjectManipulation.StickWrenchMapIsTheInverseTransposeOfTheTwistMap_ErratumEq3_49.
Matrix16d stick_wrench_map(const dq::DualQuaternion& x_E1, const dq::DualQuaternion& x_E2, const dq::DualQuaternion& x_a);

}  // namespace duet::kin
