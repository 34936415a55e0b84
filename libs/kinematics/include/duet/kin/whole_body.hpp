// SPDX-License-Identifier: Apache-2.0
#pragma once
// A whole body in the extended cooperative dual task-space (definition 4.1, corollary 4.1, table 3):
// [mobile base] → [torso] → left arm (x_1) and right arm (x_2).
//
// The body is evaluated exactly as the planner will evaluate published subsystem states: each subsystem
// yields (x_i, J_i), and compose_chain() builds the two arm paths over one whole-body velocity vector
//   ν = [base inputs; q̇_torso; q̇_left; q̇_right]
// (base inputs are [ẋ ẏ φ̇] or wheel rates [ω_r ω_l]). The cooperative variables follow from cdts.hpp on
// these whole-body Jacobians, so the trunk columns of J_r vanish (the trunk cannot change x_r).
#include <optional>
#include <string>
#include <variant>

#include "duet/kin/cdts.hpp"
#include "duet/kin/mobile_base.hpp"
#include "duet/kin/serial_chain.hpp"

namespace duet::kin {

using BaseModel = std::variant<HolonomicBase, DifferentialDriveBase>;

/// Configuration of a body: base [x y φ] (ignored without a base) and each chain's joints.
struct BodyConfiguration {
  Vector3d base{Vector3d::Zero()};
  VectorXq torso;
  VectorXq left;
  VectorXq right;
};

/// Everything a whole-body step needs, computed without heap allocation.
struct BodyKinematics {
  dq::DualQuaternion x1, x2, x_r, x_a;
  Jacobian8 J1, J2, J_r, J_a;  ///< 8 × dof() each, over ν
};

class WholeBody {
 public:
  WholeBody(std::string name, std::optional<BaseModel> base, const dq::DualQuaternion& base_mount,
            std::optional<SerialChain> torso, const dq::DualQuaternion& torso_mount, SerialChain left,
            const dq::DualQuaternion& left_mount, SerialChain right, const dq::DualQuaternion& right_mount);

  const std::string& name() const { return name_; }
  /// Columns of the whole-body Jacobians: base inputs + torso + left + right.
  int dof() const { return base_dof_ + torso_dof_ + left_.dof() + right_.dof(); }
  int base_dof() const { return base_dof_; }
  int torso_dof() const { return torso_dof_; }
  const SerialChain& left() const { return left_; }
  const SerialChain& right() const { return right_; }
  const std::optional<SerialChain>& torso() const { return torso_; }
  const std::optional<BaseModel>& base() const { return base_; }

  /// Evaluates x_1, x_2, x_r, x_a and their whole-body Jacobians (exact absolute Jacobian). No heap.
  /// Throws ArgumentError when a chain's configuration has the wrong size.
  void evaluate(const BodyConfiguration& c, BodyKinematics& out,
                dq::SqrtBranch branch = dq::SqrtBranch::kThesis) const;

 private:
  std::string name_;
  std::optional<BaseModel> base_;
  dq::DualQuaternion base_mount_;
  std::optional<SerialChain> torso_;
  dq::DualQuaternion torso_mount_;
  SerialChain left_, right_;
  dq::DualQuaternion left_mount_, right_mount_;
  int base_dof_{0}, torso_dof_{0};
};

/// Loads a body file (proto BodyDescription). Throws ConfigError / ModelError naming file and field.
WholeBody load_body(const std::string& path);

}  // namespace duet::kin
