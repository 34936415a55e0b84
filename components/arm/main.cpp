// SPDX-License-Identifier: Apache-2.0
// duet_arm CONFIG.yaml — one serial subsystem (arm or torso) as a process. Exit 0 on a signal, 2 on bad
// configuration (one line naming file, field, value and expectation), 1 on a runtime failure.
#include <filesystem>
#include <iostream>

#include "arm_component.hpp"
#include "duet/error.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/realtime.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: duet_arm CONFIG.yaml   (DUET_DDS and DUET_DOMAIN give defaults for dds.backend/domain)\n";
    return 2;
  }
  const std::string path = argv[1];
  try {
    auto& stop = duet::rt::install_stop_signals();
    const duet::config::ArmComponentConfig c = duet::components::load_arm_config(path);
    duet::rt::apply_realtime_logged(c.realtime(), path, c.instance());  // before any DDS thread exists
    duet::components::ArmComponent arm(c, path, std::filesystem::path(path).parent_path().string());
    arm.run(stop);
    return 0;
  } catch (const duet::ConfigError& e) {
    std::cerr << "duet_arm: " << e.what() << '\n';
    return 2;
  } catch (const duet::ModelError& e) {
    std::cerr << "duet_arm: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet_arm: " << e.what() << '\n';
    return 1;
  }
}
