// SPDX-License-Identifier: Apache-2.0
// Seeds for the fuzzers: a small MCAP file per compression and a serialized sample of each type.
#include <fstream>
#include <string>

#include "duet/bag/mcap_writer.hpp"
#include "duet/mw/cdr.hpp"

int main(int, char** argv) {
  const std::string dir = argv[1];
  const duet::bag::Compression kinds[] = {duet::bag::Compression::kZstd, duet::bag::Compression::kLz4, duet::bag::Compression::kNone};
  int k = 0;
  for (const auto c : kinds) {
    duet::bag::WriterOptions o;
    o.compression = c;
    o.chunk_size = 512;
    duet::bag::McapWriter w(dir + "/mcap/seed" + std::to_string(k++) + ".mcap", o);
    w.add_schema({1, "duet::msg::KinematicState", "omgidl", "module duet { };"});
    w.add_channel({1, 1, "duet/a/state", "cdr", {{"duet.type", "duet::msg::KinematicState"}}});
    duet::mw::KinematicState s;
    s.subsystem = "arm";
    s.qdot = {0.1, 0.2};
    s.q = {0.0, 1.0};
    s.velocity_limits = {1, 1};
    s.jacobian.assign(16, 0.5);
    std::vector<std::uint8_t> b;
    duet::mw::cdr_encode(s, b);
    for (std::uint32_t i = 0; i < 20; ++i) w.write({1, i, 1000 + i, 1000 + i, b.data(), b.size()});
    std::ofstream(dir + "/cdr/kinematic_state.bin", std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                                                             static_cast<std::streamsize>(b.size()));
  }
  std::ofstream(dir + "/json/q.txt") << "{\"q\":[0.1,-2e-3,3,4.5e+2,0,1,2]}";
  return 0;
}
