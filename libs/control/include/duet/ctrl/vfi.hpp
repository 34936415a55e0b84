// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vector-field inequalities (Marinho, Adorno, Harada and Mitsuishi, IEEE T-RO 35(5), 2019): a distance D(q) kept on
// one side of D_safe by a linear constraint on the joint rates, so that D may approach D_safe at most exponentially
// (rate η) and never cross it:
//   keep out (D ≥ D_safe):  −J_D q̇ ≤ η (D − D_safe)        keep in (D ≤ D_safe):  J_D q̇ ≤ η (D_safe − D)
// Beyond D_safe the same row asks for the way back. Rows for solve_qp's `constraints`.
#include "duet/ctrl/types.hpp"
#include "duet/kin/distance_jacobians.hpp"

namespace duet::ctrl {

/// a · q̇ ≤ b. Hard unless `soft_weight` > 0: then solve_qp may relax it, a · q̇ ≤ b + s with s ≥ 0, at the cost
/// ½ soft_weight s² in the first level's objective (the slack minimised where the hard rows and bounds leave no
/// room), and the levels below keep that relaxation as their bound.
struct LinearConstraint {
  Jacobian1 a;
  double b{0};
  double soft_weight{0};
};

enum class VfiSide { kKeepOut, kKeepIn };

inline LinearConstraint vector_field_inequality(const kin::DistanceValue& d, double d_safe, double eta, VfiSide side) {
  if (side == VfiSide::kKeepOut) return {-d.J, eta * (d.value - d_safe)};
  return {d.J, eta * (d_safe - d.value)};
}

}  // namespace duet::ctrl
