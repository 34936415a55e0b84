// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot of a deployment as `duet view` shows it: the planner's subsystem tree (instance, parent, mount) with
// each subsystem's kinematics from its component file, as one URDF (generated from the D-H / modified D-H / URDF
// robot files: every joint in Duet's general form pre · motion(q + offset) · post becomes a URDF joint whose origin
// holds the fixed parts) and as the frames of that URDF for given joint values.
//
// Frames (URDF link names, FrameTransforms child/parent ids): "world"; per serial subsystem S "S/mount",
// "S/link_1" … "S/link_n", "S/tool"; per base S "S/x", "S/y" (its planar joints) and "S/tool". A subsystem mounted
// on P hangs from "P/tool" through its mount.
#include <string>
#include <vector>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/kin/serial_chain.hpp"

namespace duet::view {

struct SubsystemModel {
  std::string instance, parent;  ///< parent "" = the world
  dq::DualQuaternion mount{dq::DualQuaternion::identity()};
  bool is_base{false};
  kin::SerialChain chain{kin::SerialChain("none", {})};  ///< serial subsystems
};

struct RobotModel {
  std::string robot_name, left_arm, right_arm;
  std::vector<SubsystemModel> subsystems;  ///< parents before children
};

/// From a deployment file: its planner's subsystems, each one's component file and robot description.
/// Throws ConfigError naming the file and field.
RobotModel load_robot_model(const std::string& deployment_path);

/// One URDF of the whole tree, with simple visuals (a cylinder per link segment, spheres at the joints, a box for a
/// base) so that any URDF viewer draws it.
std::string urdf_of(const RobotModel& m);

struct Transform {
  std::string parent, child;
  dq::DualQuaternion pose;  ///< child frame in the parent frame
};
/// The frames of subsystem `s` for joint values q (serial: the chain's q; base: [x y φ]), appended to `out`, and
/// the mount frame from its parent.
void frames_of(const SubsystemModel& s, const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Transform>& out);

}  // namespace duet::view
