// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as the text of every YAML schema Duet reads — robot, body, component (arm, base,
// human), planner, task, deployment, emulator and physics world files. Parsing must end in a value or a duet::Error (a ConfigError
// naming file, line and field); any other exception, a crash, a leak or UB is a bug (issue #17, fuzzed parsers).
// Built by scripts/fuzz.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/components.pb.h"
#include "duet/config/deployment.pb.h"
#include "duet/config/emulators.pb.h"
#include "duet/config/planner.pb.h"
#include "duet/config/robot.pb.h"
#include "duet/config/world.pb.h"
#include "duet/error.hpp"

namespace {
template <typename M>
void parse(const std::string& text) {
  M m;
  try {
    duet::cfg::parse_yaml(text, m, "fuzz.yaml");
  } catch (const duet::Error&) {
    // a clear refusal: fine
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  parse<duet::config::RobotDescription>(text);
  parse<duet::config::BodyDescription>(text);
  parse<duet::config::ArmComponentConfig>(text);
  parse<duet::config::BaseComponentConfig>(text);
  parse<duet::config::HumanComponentConfig>(text);
  parse<duet::config::PlannerConfig>(text);
  parse<duet::config::Task>(text);
  parse<duet::config::Deployment>(text);
  parse<duet::config::FriEmulatorConfig>(text);
  parse<duet::config::KobukiEmulatorConfig>(text);
  parse<duet::config::NatNetEmulatorConfig>(text);
  parse<duet::config::WorldConfig>(text);
  return 0;
}
