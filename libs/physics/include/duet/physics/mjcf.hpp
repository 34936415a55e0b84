// SPDX-License-Identifier: Apache-2.0
#pragma once
// MJCF (MuJoCo's model format) generated from Duet's robot descriptions (issue #14, part 1). Every joint in Duet's
// general form pre · motion(q + offset) · post becomes a body whose pos/quat hold the fixed parts (the same
// decomposition as the URDF of `duet view`) with a hinge or slide joint at its origin, the joint limits as `range`,
// a capsule from the body's origin to the next joint as geometry, and a site `<prefix>tool` at the effector.
//
// Masses and inertias (MuJoCo needs them; the robot files have none): each link is a capsule of uniform density whose
// mass is given per joint (`link_masses`, e.g. the LWR 4's published masses) or shared equally from `total_mass`;
// MuJoCo derives the inertia from the capsule. That is the documented assumption for robots without CAD data.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "duet/kin/serial_chain.hpp"

namespace duet::physics {

struct MjcfOptions {
  std::string prefix;                 ///< names of bodies/joints/sites, e.g. "arm_left/"
  double total_mass{10.0};            ///< kg, shared equally by the links when link_masses is empty
  std::vector<double> link_masses;    ///< kg per joint's link (size = dof), overrides total_mass
  double capsule_radius{0.04};        ///< m
  double joint_damping{0.5};          ///< N·m·s/rad (or N·s/m)
  double armature{0.01};              ///< rotor inertia added to each joint (numerical stiffness of the servo)
  double servo_kp{0};                 ///< > 0: a position actuator per joint (the joint servo of a real arm), N·m/rad
};

/// The chain as an MJCF <body> tree (to be placed inside a <worldbody> or another body). Throws ModelError when a
/// mass is not finite and positive or the sizes disagree.
/// `inner` is placed inside the last link's body (bodies mounted on the chain's tip: a torso's arms).
std::string mjcf_body_tree(const kin::SerialChain& chain, const MjcfOptions& o, const std::string& inner = "");
/// `pos="…" quat="…"` of a pose, at full precision.
std::string mjcf_pos_quat(const dq::DualQuaternion& x);
/// A complete model: the tree on the world body, gravity, a 1 ms step (implicit integrator for the joint damping),
/// and with servo_kp a position actuator per joint (ctrl = the joint set-point; gravity compensation is the driver's,
/// through qfrc_applied, as real arm controllers do).
std::string mjcf_model(const kin::SerialChain& chain, const MjcfOptions& o, const std::string& model_name);

/// An arm of a scene: its chain on a mount (pose in the world), its starting configuration, its MJCF options (the
/// prefix names its bodies and joints, e.g. "arm_left/").
struct SceneArm {
  kin::SerialChain chain;
  dq::DualQuaternion mount{dq::DualQuaternion::identity()};
  Eigen::VectorXd q0;
  MjcfOptions options;
};
/// A rigid object held by arms' hands (a broom, a bottle): a free body at `pose`, a capsule from `from` to `to` in its
/// frame, welded to the last link of every arm at the grasp that q0 gives.
struct HeldObject {
  std::string name{"object"};
  dq::DualQuaternion pose{dq::DualQuaternion::identity()};
  Vector3d from{Vector3d::Zero()}, to{Vector3d::UnitX()};
  double radius{0.015}, mass{0.5};
};
/// The scene of examples 3.4-3.5 and its kin: arms on their mounts, the held object as a free body, one weld per arm
/// (`<arm prefix>grasp`, the object's pose in the hand's last link at q0), the object excluded from contact with the
/// arms holding it (a grasp is a weld, not a collision; with other objects it collides), and position servos when the arms' options ask for them.
/// Call set_configuration() on the loaded model's data before the first step.
std::string mjcf_held_object_scene(const std::vector<SceneArm>& arms, const HeldObject& object, const std::string& model_name);

}  // namespace duet::physics
