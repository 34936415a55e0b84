// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `base_odometry` component process: a BaseCore on DDS — commands in, KinematicState and BaseOdometry out.
#include <atomic>
#include <memory>
#include <string>

#include "base_core.hpp"
#include "duet/mw/participant.hpp"

namespace duet::components {

class BaseComponent {
 public:
  BaseComponent(const config::BaseComponentConfig& c, const std::string& origin);
  void run(const std::atomic<bool>& stop);

 private:
  BaseCore core_;
  std::unique_ptr<mw::Participant> participant_;
};

}  // namespace duet::components
