// SPDX-License-Identifier: Apache-2.0
#pragma once
// The process shell every device emulator shares: one CONFIG.yaml argument; exit 2 on bad configuration (one line
// naming file, field, value and expectation), 1 on a runtime failure, 0 after SIGINT/SIGTERM.
#include <iostream>
#include <string>

#include "duet/error.hpp"

namespace duet::emulators {

template <typename Run>
int emulator_main(int argc, char** argv, const char* name, const char* what, Run&& run) {
  if (argc != 2) {
    std::cerr << "usage: " << name << " CONFIG.yaml   (" << what << "; DUET_DDS/DUET_DOMAIN for its health topic)\n";
    return 2;
  }
  try {
    return run(std::string(argv[1]));
  } catch (const ConfigError& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return 2;
  } catch (const ModelError& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::emulators
