// SPDX-License-Identifier: Apache-2.0
// The closed, compile-time set of arm drivers (docs/architecture.md): name → factory. Add a hardware driver here.
#include <functional>
#include <map>

#include "arm_driver.hpp"
#include "duet/error.hpp"
#include "duet/rt/dds_settings.hpp"
#include "fri/fri_arm_driver.hpp"
#include "mujoco/mujoco_arm_driver.hpp"
#include "sim/sim_arm_driver.hpp"

namespace duet::components {
namespace {
using Factory = std::function<std::unique_ptr<ArmDriver>(const config::ArmComponentConfig&)>;
const std::map<std::string, Factory>& registry() {
  static const std::map<std::string, Factory> r = {
      {"sim", [](const config::ArmComponentConfig& c) { return std::make_unique<SimArmDriver>(c.sim()); }},
      {"fri", [](const config::ArmComponentConfig& c) { return std::make_unique<FriArmDriver>(c.fri(), c.rate_hz()); }},
      {"mujoco",
       [](const config::ArmComponentConfig& c) {
         const int domain = rt::participant_options(c.dds(), c.instance()).domain;
         return std::make_unique<MujocoArmDriver>(c.mujoco(), c.instance(), domain, c.rate_hz());
       }},
  };
  return r;
}
}  // namespace

std::vector<std::string> arm_driver_names() {
  std::vector<std::string> n;
  for (const auto& [k, f] : registry()) n.push_back(k);
  return n;
}

std::unique_ptr<ArmDriver> make_arm_driver(const config::ArmComponentConfig& c, const std::string& origin) {
  const std::string name = c.driver().empty() ? "sim" : c.driver();
  const auto it = registry().find(name);
  if (it == registry().end()) {
    std::string known;
    for (const auto& n : arm_driver_names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(origin + ": driver: unknown driver '" + name + "' (known: " + known + ")");
  }
  try {
    return it->second(c);
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
}

}  // namespace duet::components
