// SPDX-License-Identifier: Apache-2.0
#pragma once
// OptiTrack NatNet, the parts a rigid-body client needs, from the published NatNet SDK description of the packet
// format (no SDK code is used). Every message is  uint16 message id | uint16 byte count | payload  (little-endian).
//   NAT_CONNECT (0)      client → server command port (1510): sSender (name[256], app version[4], NatNet version[4])
//   NAT_SERVERINFO (1)   the answer: sSender_Server (name[256], version[4], NatNet version[4], uint64 clock
//                        frequency, uint16 data port, uint8 multicast, uint8 group[4])
//   NAT_FRAMEOFDATA (7)  server → data port (1511, multicast 239.255.42.99 or unicast): frame number, marker sets,
//                        legacy markers, rigid bodies, skeletons, [assets, 4.1+], labeled markers, force plates,
//                        devices, suffix. From 4.1 every section's count is followed by its size in bytes.
//   rigid body (NatNet ≥ 3): int32 id, float x y z, float qx qy qz qw, float mean error, int16 params (bit 0:
//                        tracking valid) — 38 bytes.
// parse_frame reads up to the rigid bodies and checks every count and size against the datagram before use.
#include <cstddef>
#include <cstdint>
#include <string>

namespace duet::dev::natnet {

inline constexpr std::uint16_t kConnect = 0, kServerInfo = 1, kFrameOfData = 7, kKeepAlive = 10;
inline constexpr std::uint16_t kDefaultCommandPort = 1510, kDefaultDataPort = 1511;
inline constexpr const char* kDefaultMulticastGroup = "239.255.42.99";
inline constexpr std::size_t kMaxRigidBodies = 64, kMaxPacket = 65507;

struct Version {
  std::uint8_t major{4}, minor{1};
  bool has_section_sizes() const { return major > 4 || (major == 4 && minor >= 1); }
  bool supported() const { return major == 3 || major == 4; }
};

struct RigidBody {
  std::int32_t id{0};
  float x{0}, y{0}, z{0}, qx{0}, qy{0}, qz{0}, qw{1};
  float mean_error{0};
  bool tracking_valid{false};
};

struct Frame {
  std::int32_t frame_number{0};
  std::size_t rigid_body_count{0};
  RigidBody rigid_bodies[kMaxRigidBodies];
  const RigidBody* find(std::int32_t id) const {
    for (std::size_t i = 0; i < rigid_body_count; ++i)
      if (rigid_bodies[i].id == id) return &rigid_bodies[i];
    return nullptr;
  }
};

enum class Parse : std::uint8_t {
  kOk, kTruncated, kNotAFrame, kByteCountMismatch, kBadCount, kSectionSizeMismatch, kNotFinite, kUnsupportedVersion
};
inline constexpr int kParseResults = 8;
const char* to_string(Parse p);

/// The message id of a datagram (0xffff when shorter than a header).
std::uint16_t message_id(const std::uint8_t* bytes, std::size_t n);
/// A NAT_FRAMEOFDATA datagram's rigid bodies, for NatNet `v` (3.x or 4.x).
Parse parse_frame(const std::uint8_t* bytes, std::size_t n, Version v, Frame& out);
/// The NatNet version and data port of a NAT_SERVERINFO datagram; false when it is not one or is short.
bool parse_server_info(const std::uint8_t* bytes, std::size_t n, Version& natnet, std::uint16_t& data_port);

// The server's side (the emulator), and the client's requests.
/// A complete NAT_FRAMEOFDATA for `v`: no markers, skeletons, assets, labeled markers, force plates or devices,
/// the rigid bodies of `f`, the suffix (timecode, timestamp `t` s, the 3.x+ high-resolution stamps). Returns the
/// datagram's size (0 when `cap` is too small).
std::size_t build_frame(const Frame& f, Version v, double t, std::uint8_t* out, std::size_t cap);
std::size_t build_server_info(Version v, std::uint16_t data_port, bool multicast, std::uint8_t* out, std::size_t cap);
std::size_t build_connect(Version requested, std::uint8_t* out, std::size_t cap);
std::size_t build_keep_alive(std::uint8_t* out, std::size_t cap);

}  // namespace duet::dev::natnet
