// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as a `duet kinematics` input line. The strict parser returns numbers or throws
// ConfigError; it never crashes, hangs or reads past the line. Built by scripts/fuzz.
#include <cstdint>
#include <string>

#include "duet/cli/query_json.hpp"
#include "duet/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)duet::cli::parse_query_q(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const duet::ConfigError&) {
  }
  return 0;
}
