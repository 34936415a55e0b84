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
std::string mjcf_body_tree(const kin::SerialChain& chain, const MjcfOptions& o);
/// A complete model: the tree on the world body, gravity, a 1 ms step (implicit integrator for the joint damping),
/// and with servo_kp a position actuator per joint (ctrl = the joint set-point; gravity compensation is the driver's,
/// through qfrc_applied, as real arm controllers do).
std::string mjcf_model(const kin::SerialChain& chain, const MjcfOptions& o, const std::string& model_name);

}  // namespace duet::physics
