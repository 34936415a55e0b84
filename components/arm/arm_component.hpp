// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `arm` component: owns one serial subsystem (an arm or a torso). Each cycle it executes the latest valid
// JointVelocityCommand through its driver and publishes KinematicState — x_i (tip w.r.t. mount), the 8×n J_i,
// q, q̇, names and limits — the subsystem contract of DESIGN.md §2. It knows nothing about other subsystems.
#include <atomic>
#include <memory>
#include <string>

#include "drivers/arm_driver.hpp"
#include "duet/config/components.pb.h"
#include "duet/kin/serial_chain.hpp"
#include "duet/mw/participant.hpp"

namespace duet::components {

struct ArmTopics {
  std::string state, command, health;
};
/// duet/<robot_name>/<instance>/{state,command,health}.
ArmTopics arm_topics(const config::ArmComponentConfig& c);

/// Loads and validates an arm component file. Throws ConfigError naming the file and field.
config::ArmComponentConfig load_arm_config(const std::string& path);

class ArmComponent {
 public:
  /// configure: load the robot, check initial_q, create the driver and the DDS endpoints.
  ArmComponent(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir);
  /// activate → run at the configured rate until `stop` → deactivate (zero velocity, final state published).
  void run(const std::atomic<bool>& stop);

 private:
  config::ArmComponentConfig cfg_;
  std::string origin_;
  kin::SerialChain chain_;
  std::unique_ptr<ArmDriver> driver_;
  std::unique_ptr<mw::Participant> participant_;
  ArmTopics topics_;
  VectorXq q0_;
};

}  // namespace duet::components
