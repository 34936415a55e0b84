// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as what a device sends — a FRI 1.0 datagram (both directions), a Kobuki serial
// stream (frames and sub-payloads), a NatNet 3.1/4.1 frame and server info (issue #13: malformed device input never
// crashes; issue #17: fuzzed parsers). Built by scripts/fuzz.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "duet/dev/fri.hpp"
#include "duet/dev/kobuki.hpp"
#include "duet/dev/natnet.hpp"

namespace dev = duet::dev;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dev::fri::MsrData m;
  if (dev::fri::decode(data, size, m) == dev::fri::Parse::kOk)
    for (const float v : m.data.msr_jnt_pos)
      if (!std::isfinite(v)) std::abort();  // a decoded measurement is finite, always
  dev::fri::CmdData c;
  dev::fri::decode(data, size, c);
  dev::kobuki::FrameParser parser;
  parser.feed(data, size, [](const std::uint8_t* payload, std::size_t n) {
    dev::kobuki::BasicSensorData s;
    dev::kobuki::parse_feedback(payload, n, s);
    dev::kobuki::BaseControl b;
    dev::kobuki::parse_command(payload, n, b);
  });
  dev::natnet::Frame f;
  for (const dev::natnet::Version v : {dev::natnet::Version{3, 1}, dev::natnet::Version{4, 1}})
    if (dev::natnet::parse_frame(data, size, v, f) == dev::natnet::Parse::kOk && f.rigid_body_count > dev::natnet::kMaxRigidBodies)
      std::abort();
  dev::natnet::Version v;
  std::uint16_t port;
  dev::natnet::parse_server_info(data, size, v, port);
  return 0;
}
