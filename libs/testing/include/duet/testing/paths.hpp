// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstdlib>
#include <string>

namespace duet::testing {

/// The source tree (DUET_SOURCE_DIR under ctest, else the configure-time path), for config/ and tests/assets/.
inline std::string source_path(const std::string& relative) {
  const char* s = std::getenv("DUET_SOURCE_DIR");
  return std::string(s ? s : DUET_SOURCE_DIR_FALLBACK) + "/" + relative;
}
/// The build tree (DUET_BINARY_DIR under ctest, else the configure-time path), for the built executables.
inline std::string binary_path(const std::string& relative) {
  const char* s = std::getenv("DUET_BINARY_DIR");
  return std::string(s ? s : DUET_BINARY_DIR_FALLBACK) + "/" + relative;
}

}  // namespace duet::testing
