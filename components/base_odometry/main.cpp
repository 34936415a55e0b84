// SPDX-License-Identifier: Apache-2.0
// duet_base_odometry CONFIG.yaml — a planar mobile base as a process (exit 2 on bad configuration).
#include <iostream>

#include "base_component.hpp"
#include "duet/error.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/realtime.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: duet_base_odometry CONFIG.yaml\n";
    return 2;
  }
  try {
    auto& stop = duet::rt::install_stop_signals();
    const duet::config::BaseComponentConfig c = duet::components::load_base_config(argv[1]);
    duet::rt::apply_realtime_logged(c.realtime(), argv[1], c.instance());  // before any DDS thread exists
    duet::components::BaseComponent base(c, argv[1]);
    base.run(stop);
    return 0;
  } catch (const duet::ConfigError& e) {
    std::cerr << "duet_base_odometry: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet_base_odometry: " << e.what() << '\n';
    return 1;
  }
}
