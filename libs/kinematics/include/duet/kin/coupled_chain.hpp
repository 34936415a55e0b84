// SPDX-License-Identifier: Apache-2.0
#pragma once
// Serially coupled kinematic chains (section 4.2, corollary 4.1, (4.7)–(4.8)).
//
// A path of subsystems (base → torso → arm …): each subsystem i publishes only its pose x_i w.r.t. its
// mount frame and its Jacobian J_i on its own state; fixed mounts m_i place subsystem i on the tip of
// subsystem i−1. The composed pose is x_k^0 = m_1 x_1 m_2 x_2 ⋯ m_k x_k · tip and, by corollary 4.1,
//   vec ẋ_k^0 = Σ_i H⁺(x_{i−1}^0 m_i) H⁻(x_k^{i}) J_i q̇_i,
// one block L_i per subsystem placed at that subsystem's columns of the whole-body joint vector. The
// composer never sees a robot model, which is what lets subsystems be swapped by configuration.
#include <span>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

/// One subsystem as seen by the composer.
struct SubsystemBlock {
  dq::DualQuaternion mount{dq::DualQuaternion::identity()};  ///< fixed: parent tip → this subsystem's frame
  dq::DualQuaternion x{dq::DualQuaternion::identity()};      ///< published pose x_i (unit)
  const Jacobian8* J{nullptr};  ///< published Jacobian J_i (8 × n_i); nullptr for a rigid, 0-DOF block
  int column{0};                ///< first column of this subsystem in the whole-body joint vector
};

/// Composes the path `blocks` (in order from the world) into the pose of its tip and the whole-body
/// Jacobian J (8 × total_dof; columns of subsystems not on the path are zero). `tip` is a fixed frame
/// after the last block (e.g. a tool). No heap allocation. Throws ArgumentError when a block's columns fall
/// outside [0, total_dof) or total_dof > kMaxBodyDof.
void compose_chain(std::span<const SubsystemBlock> blocks, int total_dof, dq::DualQuaternion& x, Jacobian8& J,
                   const dq::DualQuaternion& tip = dq::DualQuaternion::identity());

}  // namespace duet::kin
