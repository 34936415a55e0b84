// SPDX-License-Identifier: Apache-2.0
#pragma once
// Serial chains of revolute and prismatic joints (thesis §2.3).
//
// Every joint is stored in one general form, link_i(q_i) = pre_i · motion_i(q_i + offset_i) · post_i, where
// motion is a rotation about (revolute) or a translation along (prismatic) a unit `axis` expressed in the
// frame after `pre`. Standard D-H (2.21)–(2.22), modified D-H (2.23) and URDF joints are all special cases,
// so one FKM and one Jacobian routine serve every source of models.
#include <limits>
#include <string>
#include <vector>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/dq/types.hpp"

namespace duet::kin {

enum class JointType { kRevolute, kPrismatic };

struct JointLimits {
  double lower{-std::numeric_limits<double>::infinity()};     ///< rad or m
  double upper{std::numeric_limits<double>::infinity()};      ///< rad or m
  double velocity{std::numeric_limits<double>::infinity()};   ///< |q̇| bound, rad/s or m/s
};

struct Joint {
  std::string name;
  JointType type{JointType::kRevolute};
  dq::DualQuaternion pre{dq::DualQuaternion::identity()};
  Vector3d axis{0.0, 0.0, 1.0};  ///< unit, in the frame after `pre`
  double offset{0.0};            ///< θ offset (revolute) or d offset (prismatic)
  dq::DualQuaternion post{dq::DualQuaternion::identity()};
  JointLimits limits{};
};

/// One row of a D-H table. For a revolute joint θ is the offset added to q; for a prismatic joint d is.
struct DhRow {
  double theta{0.0}, d{0.0}, a{0.0}, alpha{0.0};
  JointType type{JointType::kRevolute};
};
enum class DhConvention { kStandard, kModified };

class SerialChain {
 public:
  /// Builds a chain from joints plus a reference (base) frame in front and an effector frame behind
  /// (x_E = base · link_1 ⋯ link_n · effector, (2.20)). Throws ModelError on non-unit frames, zero or
  /// non-unit axes, or more than kMaxChainDof joints.
  SerialChain(std::string name, std::vector<Joint> joints,
              const dq::DualQuaternion& base = dq::DualQuaternion::identity(),
              const dq::DualQuaternion& effector = dq::DualQuaternion::identity());

  /// Chain from a D-H table, standard x = r_z(θ) p_z(d) p_x(a) r_x(α) (2.22) or modified
  /// x = r_x(α) p_x(a) r_z(θ) p_z(d) (2.23).
  static SerialChain from_dh(std::string name, const std::vector<DhRow>& rows, DhConvention convention,
                             const dq::DualQuaternion& base = dq::DualQuaternion::identity(),
                             const dq::DualQuaternion& effector = dq::DualQuaternion::identity());

  const std::string& name() const { return name_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& joints() const { return joints_; }
  const dq::DualQuaternion& base() const { return base_; }
  const dq::DualQuaternion& effector() const { return effector_; }
  void set_base(const dq::DualQuaternion& base);
  void set_effector(const dq::DualQuaternion& effector);

  /// The motion of joint `j` at variable v: a rotation about (revolute) or a translation along (prismatic) its axis.
  static dq::DualQuaternion joint_motion(const Joint& j, double v);
  /// The fixed transform in front of joint i, offset included: from the previous link's frame (the reference frame
  /// with base() for i = 0) to joint i's frame at q_i = 0, so that link_i(q) = joint_origin(i) · joint_motion(q_i) ·
  /// (the next origin's fixed part). Model exporters (URDF, MJCF) write it as the joint's origin.
  dq::DualQuaternion joint_origin(std::size_t i) const;

  /// Pose of the effector w.r.t. the reference frame (2.20). q: (dof). Throws ArgumentError on a wrong size.
  dq::DualQuaternion fkm(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Pose of link frame `to_link` (0 = reference frame, dof() = last link; the effector frame is *not*
  /// applied, as in DQ Robotics).
  dq::DualQuaternion fkm(const Eigen::Ref<const Eigen::VectorXd>& q, int to_link) const;

  /// Dual-quaternion Jacobian of fkm(q), 8 × dof: vec8(ẋ_E) = J q̇ (2.24), Algorithm 2.1 generalised:
  /// column i = vec8(z_i x_E), z_i = ½ (w_i + ε p_i × w_i) for a revolute joint (the Plücker line of its
  /// axis, (2.28)–(2.30)) and z_i = ½ ε w_i for a prismatic one.
  Jacobian8 pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Jacobian of fkm(q, to_link), 8 × dof; columns of joints after `to_link` are zero.
  Jacobian8 pose_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, int to_link) const;
  /// Both at once, sharing the forward pass (the hot call of the components). No heap allocation.
  void fkm_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, dq::DualQuaternion& x, Jacobian8& J) const;

  /// Joint limits as vectors (dof each).
  VectorXq lower_limits() const;
  VectorXq upper_limits() const;
  VectorXq velocity_limits() const;
  std::vector<std::string> joint_names() const;

 private:
  void check_q(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  void check_link(int to_link) const;
  // Forward pass up to link `links`; fills Plücker data of each joint axis when `w`/`p` are given.
  dq::DualQuaternion forward(const Eigen::Ref<const Eigen::VectorXd>& q, int links, dq::Quaternion* w,
                             dq::Quaternion* p) const;
  void columns(int links, const dq::Quaternion* w, const dq::Quaternion* p, const dq::DualQuaternion& x,
               Jacobian8& J) const;

  std::string name_;
  std::vector<Joint> joints_;
  std::vector<unsigned char> has_pre_, has_post_, axis_z_;  // skip identity products / specialise z axes
  std::vector<dq::Quaternion> post_t_, post_r_;  // post = (1 + ε ½ t) r, decomposed for a cheaper product
  std::vector<unsigned char> post_rx_;            // r is a rotation about x (all D-H links)
  bool has_effector_{false};
  dq::DualQuaternion base_;
  dq::DualQuaternion effector_;
};

}  // namespace duet::kin
