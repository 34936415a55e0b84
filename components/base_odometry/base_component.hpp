// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `base_odometry` component: owns a planar mobile base (section 4.2.1). Publishes KinematicState (the base
// pose x_base in the world, its Jacobian — (4.11) on [ẋ ẏ φ̇] or (4.12) on the wheel rates — q = [x y φ],
// q̇ = the inputs) and BaseOdometry, and executes JointVelocityCommands on its inputs through its driver.
#include <atomic>
#include <memory>
#include <string>
#include <variant>

#include "duet/config/components.pb.h"
#include "duet/kin/mobile_base.hpp"
#include "duet/mw/participant.hpp"

namespace duet::components {

/// Driver of a base: inputs in, configuration [x y φ] and input rates out. `sim` is built in; hardware drivers
/// implement the same interface.
class BaseDriver {
 public:
  virtual ~BaseDriver() = default;
  virtual void read(std::int64_t now_ns, Vector3d& pose, VectorXq& inputs) noexcept = 0;
  virtual void write(std::int64_t now_ns, const VectorXq& inputs) noexcept = 0;
};

config::BaseComponentConfig load_base_config(const std::string& path);

class BaseComponent {
 public:
  BaseComponent(const config::BaseComponentConfig& c, const std::string& origin);
  void run(const std::atomic<bool>& stop);
  int inputs() const { return kind_holonomic_ ? 3 : 2; }

 private:
  config::BaseComponentConfig cfg_;
  bool kind_holonomic_;
  std::variant<kin::HolonomicBase, kin::DifferentialDriveBase> model_;
  VectorXq limits_;
  std::unique_ptr<BaseDriver> driver_;
  std::unique_ptr<mw::Participant> participant_;
};

}  // namespace duet::components
