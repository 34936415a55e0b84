// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `arm` component process: owns one serial subsystem (an arm or a torso) through its ArmCore. Each cycle it
// gives the core the commands received, steps it and publishes the KinematicState — x_i (tip w.r.t. mount), the
// 8×n J_i, q, q̇, names and limits — the subsystem contract of docs/architecture.md. It knows nothing about other
// subsystems.
#include <atomic>
#include <memory>
#include <string>

#include "arm_core.hpp"
#include "duet/mw/participant.hpp"

namespace duet::components {

struct ArmTopics {
  std::string state, command, health;
};
/// duet/<robot_name>/<instance>/{state,command,health}.
ArmTopics arm_topics(const config::ArmComponentConfig& c);

class ArmComponent {
 public:
  /// configure: the core, then the DDS endpoints.
  ArmComponent(const config::ArmComponentConfig& c, const std::string& origin, const std::string& dir);
  /// activate → run at the configured rate until `stop` → deactivate (zero velocity, final state published).
  void run(const std::atomic<bool>& stop);

 private:
  ArmCore core_;
  std::unique_ptr<mw::Participant> participant_;
  ArmTopics topics_;
};

}  // namespace duet::components
