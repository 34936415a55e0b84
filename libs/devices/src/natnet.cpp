// SPDX-License-Identifier: Apache-2.0
#include "duet/dev/natnet.hpp"

#include <cmath>
#include <cstring>

#include "duet/dev/byte_io.hpp"

namespace duet::dev::natnet {
namespace {

constexpr std::size_t kNameLength = 256;
constexpr std::size_t kRigidBodyBytes = 38;  // NatNet >= 3

// A section: count, and (4.1+) its size in bytes. Both checked: a count that cannot fit the bytes left is refused
// before any loop runs on it.
bool section_header(ByteReader& r, Version v, std::int32_t& count, std::int32_t& bytes) {
  count = r.get<std::int32_t>();
  bytes = v.has_section_sizes() ? r.get<std::int32_t>() : -1;
  return r.ok() && count >= 0 && static_cast<std::size_t>(count) <= r.remaining() &&
         (bytes < 0 || static_cast<std::size_t>(bytes) <= r.remaining());
}

void put_sender(ByteWriter& w, const char* name, Version app, Version natnet) {
  char n[kNameLength] = {};
  std::strncpy(n, name, kNameLength - 1);
  w.bytes(n, kNameLength);
  w.put(app.major), w.put(app.minor), w.put(std::uint8_t{0}), w.put(std::uint8_t{0});
  w.put(natnet.major), w.put(natnet.minor), w.put(std::uint8_t{0}), w.put(std::uint8_t{0});
}

std::size_t finish(ByteWriter& w, std::uint8_t* out) {
  if (!w.ok()) return 0;
  const std::size_t n = w.position();
  const auto bytes = static_cast<std::uint16_t>(n - 4);
  std::memcpy(out + 2, &bytes, 2);
  return n;
}

}  // namespace

const char* to_string(Parse p) {
  switch (p) {
    case Parse::kOk: return "ok";
    case Parse::kTruncated: return "truncated";
    case Parse::kNotAFrame: return "not a NAT_FRAMEOFDATA";
    case Parse::kByteCountMismatch: return "byte count disagrees with the datagram";
    case Parse::kBadCount: return "a count does not fit the datagram";
    case Parse::kSectionSizeMismatch: return "a section's byte size disagrees with its content";
    case Parse::kNotFinite: return "a float is NaN or infinite";
    case Parse::kUnsupportedVersion: return "unsupported NatNet version";
  }
  return "?";
}

std::uint16_t message_id(const std::uint8_t* bytes, std::size_t n) {
  if (n < 4) return 0xffff;
  return static_cast<std::uint16_t>(bytes[0] | bytes[1] << 8);
}

Parse parse_frame(const std::uint8_t* bytes, std::size_t n, Version v, Frame& out) {
  if (!v.supported()) return Parse::kUnsupportedVersion;
  ByteReader r(bytes, n);
  const auto id = r.get<std::uint16_t>();
  const auto count = r.get<std::uint16_t>();
  if (!r.ok()) return Parse::kTruncated;
  if (id != kFrameOfData) return Parse::kNotAFrame;
  if (count != n - 4) return Parse::kByteCountMismatch;
  Frame f;
  f.frame_number = r.get<std::int32_t>();
  std::int32_t sets, size;
  // Marker sets: name (NUL-terminated), marker count, float[3] per marker.
  if (!section_header(r, v, sets, size)) return r.ok() ? Parse::kBadCount : Parse::kTruncated;
  const std::size_t sets_start = r.position();
  for (std::int32_t i = 0; i < sets; ++i) {
    r.skip_cstring(kNameLength);
    const auto markers = r.get<std::int32_t>();
    if (!r.ok()) return Parse::kTruncated;
    if (markers < 0 || static_cast<std::size_t>(markers) > r.remaining() / 12) return Parse::kBadCount;
    r.skip(12 * static_cast<std::size_t>(markers));
  }
  if (size >= 0 && r.position() - sets_start != static_cast<std::size_t>(size)) return Parse::kSectionSizeMismatch;
  // Legacy "other" markers: float[3] each.
  std::int32_t others;
  if (!section_header(r, v, others, size)) return r.ok() ? Parse::kBadCount : Parse::kTruncated;
  if (static_cast<std::size_t>(others) > r.remaining() / 12) return Parse::kBadCount;
  if (size >= 0 && static_cast<std::size_t>(size) != 12 * static_cast<std::size_t>(others)) return Parse::kSectionSizeMismatch;
  r.skip(12 * static_cast<std::size_t>(others));
  // Rigid bodies.
  std::int32_t bodies;
  if (!section_header(r, v, bodies, size)) return r.ok() ? Parse::kBadCount : Parse::kTruncated;
  if (static_cast<std::size_t>(bodies) > r.remaining() / kRigidBodyBytes || static_cast<std::size_t>(bodies) > kMaxRigidBodies)
    return Parse::kBadCount;
  if (size >= 0 && static_cast<std::size_t>(size) != kRigidBodyBytes * static_cast<std::size_t>(bodies))
    return Parse::kSectionSizeMismatch;
  for (std::int32_t i = 0; i < bodies; ++i) {
    RigidBody& b = f.rigid_bodies[i];
    r(b.id), r(b.x), r(b.y), r(b.z), r(b.qx), r(b.qy), r(b.qz), r(b.qw), r(b.mean_error);
    const auto params = r.get<std::int16_t>();
    b.tracking_valid = (params & 0x01) != 0;
    if (!r.ok()) return Parse::kTruncated;
    for (const float x : {b.x, b.y, b.z, b.qx, b.qy, b.qz, b.qw, b.mean_error})
      if (!std::isfinite(x)) return Parse::kNotFinite;
  }
  f.rigid_body_count = static_cast<std::size_t>(bodies);
  out = f;
  return Parse::kOk;
}

bool parse_server_info(const std::uint8_t* bytes, std::size_t n, Version& natnet, std::uint16_t& data_port) {
  ByteReader r(bytes, n);
  const auto id = r.get<std::uint16_t>();
  const auto count = r.get<std::uint16_t>();
  if (!r.ok() || id != kServerInfo || count != n - 4) return false;
  r.skip(kNameLength + 4);
  const Version v{r.get<std::uint8_t>(), r.get<std::uint8_t>()};
  r.skip(2 + 8);
  const auto port = r.get<std::uint16_t>();
  if (!r.ok()) return false;
  natnet = v;
  data_port = port;
  return true;
}

std::size_t build_frame(const Frame& f, Version v, double t, std::uint8_t* out, std::size_t cap) {
  ByteWriter w(out, cap);
  w.put(kFrameOfData), w.put(std::uint16_t{0});
  w.put(f.frame_number);
  const auto empty_section = [&] {
    w.put(std::int32_t{0});
    if (v.has_section_sizes()) w.put(std::int32_t{0});
  };
  empty_section();  // marker sets
  empty_section();  // legacy markers
  w.put(static_cast<std::int32_t>(f.rigid_body_count));
  if (v.has_section_sizes()) w.put(static_cast<std::int32_t>(kRigidBodyBytes * f.rigid_body_count));
  for (std::size_t i = 0; i < f.rigid_body_count; ++i) {
    const RigidBody& b = f.rigid_bodies[i];
    w.put(b.id), w.put(b.x), w.put(b.y), w.put(b.z), w.put(b.qx), w.put(b.qy), w.put(b.qz), w.put(b.qw), w.put(b.mean_error);
    w.put(static_cast<std::int16_t>(b.tracking_valid ? 1 : 0));
  }
  empty_section();                                  // skeletons
  if (v.major > 4 || (v.major == 4 && v.minor >= 1)) empty_section();  // assets
  empty_section();                                  // labeled markers
  empty_section();                                  // force plates
  empty_section();                                  // devices
  w.put(std::uint32_t{0}), w.put(std::uint32_t{0});  // timecode, subframe
  w.put(t);                                          // timestamp, s
  const auto us = static_cast<std::uint64_t>(t * 1e6);
  w.put(us), w.put(us), w.put(us);                   // mid-exposure, data received, transmit (high-resolution clock)
  if (v.has_section_sizes()) w.put(static_cast<std::uint32_t>(t)), w.put(std::uint32_t{0});  // precision timestamp
  w.put(std::int16_t{0});                            // params
  w.put(std::int32_t{0});                            // end of data
  return finish(w, out);
}

std::size_t build_server_info(Version v, std::uint16_t data_port, bool multicast, std::uint8_t* out, std::size_t cap) {
  ByteWriter w(out, cap);
  w.put(kServerInfo), w.put(std::uint16_t{0});
  put_sender(w, "Motive (duet_natnet_emulator)", {3, 1}, v);
  w.put(std::uint64_t{1000000});
  w.put(data_port);
  w.put(static_cast<std::uint8_t>(multicast));
  const std::uint8_t group[4] = {239, 255, 42, 99};
  w.bytes(group, 4);
  return finish(w, out);
}

std::size_t build_connect(Version requested, std::uint8_t* out, std::size_t cap) {
  ByteWriter w(out, cap);
  w.put(kConnect), w.put(std::uint16_t{0});
  put_sender(w, "Duet", {0, 1}, requested);
  return finish(w, out);
}

std::size_t build_keep_alive(std::uint8_t* out, std::size_t cap) {
  ByteWriter w(out, cap);
  w.put(kKeepAlive), w.put(std::uint16_t{0});
  return finish(w, out);
}

}  // namespace duet::dev::natnet
