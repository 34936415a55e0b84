// SPDX-License-Identifier: Apache-2.0
// duet_planner CONFIG.yaml — runs the task; exit 0 when it completes (or on a signal), 1 when it fails, 2 on bad
// configuration.
#include <iostream>
#include <utility>

#include "duet/error.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/realtime.hpp"
#include "planner_component.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: duet_planner CONFIG.yaml\n";
    return 2;
  }
  try {
    auto& stop = duet::rt::install_stop_signals();
    duet::plan::PlannerSetup setup = duet::plan::load_planner(argv[1]);
    duet::rt::apply_realtime_logged(setup.planner.realtime(), argv[1], setup.planner.instance());  // before any DDS thread
    return duet::components::run_planner(std::move(setup), stop);
  } catch (const duet::ConfigError& e) {
    std::cerr << "duet_planner: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet_planner: " << e.what() << '\n';
    return 1;
  }
}
