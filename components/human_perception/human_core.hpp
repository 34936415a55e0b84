// SPDX-License-Identifier: Apache-2.0
#pragma once
// The human-perception core: the tracker or model driver → HumanState, and the FES command path with its single
// owner (issue #11, class 4: the writer of the first accepted FesCommand owns the stream until it has been silent
// for 1 s). No transport, no clock: the process and duet sim drive it.
#include <cstdint>
#include <memory>
#include <string>

#include "duet/config/components.pb.h"
#include "duet/mw/messages.hpp"
#include "duet/rt/driver_status.hpp"
#include "human_driver.hpp"

namespace duet::components {

/// Loads and validates a human_perception component file. Throws ConfigError naming the file and field.
config::HumanComponentConfig load_human_config(const std::string& path);

class HumanCore {
 public:
  HumanCore(const config::HumanComponentConfig& c, const std::string& origin, const std::string& dir);
  /// A received FES command at `now`; returns a line worth logging when it was rejected ("" otherwise).
  std::string offer_fes(const mw::FesCommand& c, std::int64_t now, std::uint64_t writer);
  /// One cycle at `t` s since activation, stamped `stamp_ns`: true when a state was produced (a replayed log
  /// publishes only at its own times).
  bool step(double t, std::int64_t stamp_ns);
  const mw::HumanState& state() const { return state_; }
  const config::HumanComponentConfig& config() const { return cfg_; }
  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected() const { return rejected_; }
  const std::string& last_error() const { return last_error_; }
  /// The tracker's health across cycles, and whether the last step changed its level.
  const rt::DriverHealth& driver_health() const { return health_; }
  bool health_changed() const { return health_changed_; }
  std::uint64_t device_rejected() const { return driver_->device_rejected(); }

 private:
  config::HumanComponentConfig cfg_;
  std::unique_ptr<HumanDriver> driver_;
  mw::HumanState state_;
  mw::FesCommand cmd_;
  std::uint64_t owner_{0};
  bool owned_{false};
  std::int64_t owner_last_{0}, cmd_until_{0}, now_{0};
  std::uint64_t accepted_{0}, rejected_{0};
  std::string last_error_;
  rt::DriverHealth health_;
  bool health_changed_{false};
};

}  // namespace duet::components
