// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as an MCAP file. The reader must never crash, hang or allocate what the file
// cannot hold (issue #11, classes 6-7; issue #17, fuzzed parsers). Built by scripts/fuzz.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "duet/bag/mcap_reader.hpp"

namespace {
// The reader takes a path: each input goes through one file in /dev/shm, removed when the fuzzer exits (it used to
// stay behind, one per run).
const std::string& scratch_path() {
  static const std::string path = [] {
    std::string p = "/dev/shm/duet_fuzz_mcap_" + std::to_string(getpid()) + ".mcap";
    static std::string at_exit_copy = p;
    std::atexit([] { std::remove(at_exit_copy.c_str()); });
    return p;
  }();
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    std::size_t bytes = 0;
    duet::bag::scan_mcap(path, {[](const duet::bag::Schema& s) { (void)s.data.size(); },
                                [](const duet::bag::Channel& c) { (void)c.metadata.size(); },
                                [&](const duet::bag::Message& m) {
                                  for (std::size_t i = 0; i < m.size; ++i) bytes += m.data[i];  // touch every byte
                                  return true;
                                }});
  } catch (const duet::bag::BagError&) {
  }
  return 0;
}
