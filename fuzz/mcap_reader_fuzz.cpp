// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as an MCAP file. The reader must never crash, hang or allocate what the file
// cannot hold (issue #11, classes 6-7; issue #17, fuzzed parsers). Built by scripts/fuzz.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "duet/bag/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/duet_fuzz_mcap_" + std::to_string(getpid()) + ".mcap";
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
