// SPDX-License-Identifier: Apache-2.0
#pragma once
// Control primitives of table 2 (section 3.5): dual position, orientation, Cartesian position and distance.
// Each applies to any pose with its Jacobian — one arm's x_i, the relative x_r or the absolute x_a —
// which is what makes the primitives independent of the variable they control.
#include "duet/ctrl/types.hpp"
#include "duet/dq/dual_quaternion.hpp"

namespace duet::ctrl {

enum class PrimitiveKind {
  kDualPosition,  ///< u = vec8(x),        J_u = J_x          (8 rows)
  kOrientation,   ///< u = vec4(P(x)),     J_u = J_r          (4 rows, remark 3.3)
  kPosition,      ///< u = vec4(p),        J_u = J_p (3.14)   (4 rows)
  kDistance,      ///< u = ‖p‖²,           J_u = J_d (3.59)   (1 row; squared distance to the frame's origin)
};

/// Rows of a primitive's task vector.
constexpr int primitive_rows(PrimitiveKind k) {
  switch (k) {
    case PrimitiveKind::kDualPosition: return 8;
    case PrimitiveKind::kOrientation:
    case PrimitiveKind::kPosition: return 4;
    case PrimitiveKind::kDistance: return 1;
  }
  return 0;
}

/// Task vector u(x) of the primitive.
VectorXt primitive_value(PrimitiveKind kind, const dq::DualQuaternion& x);
/// Task Jacobian J_u from the pose Jacobian J (8 × n) of x.
MatrixXt primitive_jacobian(PrimitiveKind kind, const dq::DualQuaternion& x, const Jacobian8& J);

/// One task: Jacobian, error and gain, ready for the solvers. The control input of the task is
/// gain · error + feedforward, i.e. K e + vec ẋ_d of (3.53); feedforward is zero for set-point control (3.55).
struct Task {
  MatrixXt J;
  VectorXt error;
  VectorXt feedforward;  ///< empty = none
  double gain{1.0};
  /// gain · error (+ feedforward).
  VectorXt input() const;
};

/// Task for primitive `kind` of pose x (Jacobian J) towards the desired pose x_d: e = u(x_d) − u(x).
/// For kDistance the desired value is the squared distance of x_d's translation.
Task make_task(PrimitiveKind kind, const dq::DualQuaternion& x, const Jacobian8& J, const dq::DualQuaternion& x_d,
               double gain);

/// Stacks several tasks into one level (augmented Jacobian, (3.56)); each keeps its own gain.
Task stack_tasks(std::initializer_list<const Task*> tasks);

}  // namespace duet::ctrl
