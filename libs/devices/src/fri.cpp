// SPDX-License-Identifier: Apache-2.0
#include "duet/dev/fri.hpp"

#include <cmath>
#include <type_traits>

#include "duet/dev/byte_io.hpp"

namespace duet::dev::fri {
namespace {

// One layout description per struct drives both decode (ByteReader) and encode (ByteWriter); the order and
// widths are those of friComm.h, with no padding (every member is 2 or 4 bytes and 4-byte packed as documented).
template <typename Io, typename H>
void layout_header(Io& io, H& h) {
  io(h.send_seq), io(h.refl_seq), io(h.packet_size), io(h.datagram_id);
}
template <typename Io, typename K>
void layout_krl(Io& io, K& k) {
  io(k.int_data), io(k.real_data), io(k.bool_data), io(k.fill);
}
template <typename Io, typename M>
void layout_msr(Io& io, M& m) {
  layout_header(io, m.head);
  layout_krl(io, m.krl);
  auto& i = m.intf;
  io(i.timestamp), io(i.state), io(i.quality), io(i.desired_msr_sample_time), io(i.desired_cmd_sample_time),
      io(i.safety_limits);
  io(i.stat.answer_rate), io(i.stat.latency), io(i.stat.jitter), io(i.stat.miss_rate), io(i.stat.miss_counter);
  auto& r = m.robot;
  io(r.power), io(r.control), io(r.error), io(r.warning), io(r.temperature);
  auto& d = m.data;
  io(d.msr_jnt_pos), io(d.msr_cart_pos), io(d.cmd_jnt_pos), io(d.cmd_jnt_pos_fri_offset), io(d.cmd_cart_pos),
      io(d.cmd_cart_pos_fri_offset), io(d.msr_jnt_trq), io(d.est_ext_jnt_trq), io(d.est_ext_tcp_ft), io(d.jacobian),
      io(d.mass_matrix), io(d.gravity);
}
template <typename Io, typename C>
void layout_cmd(Io& io, C& c) {
  layout_header(io, c.head);
  layout_krl(io, c.krl);
  auto& r = c.cmd;
  io(r.cmd_flags), io(r.jnt_pos), io(r.cart_pos), io(r.add_jnt_trq), io(r.add_tcp_ft), io(r.jnt_stiffness),
      io(r.jnt_damping), io(r.cart_stiffness), io(r.cart_damping);
}

// Every float of a message, for the finiteness check (NaN never reaches a comparison or a joint).
struct FiniteCheck {
  bool ok{true};
  template <typename T>
  void operator()(const T& v) {
    if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
  }
  template <typename T, std::size_t N>
  void operator()(const T (&a)[N]) {
    for (const auto& v : a) (*this)(v);
  }
};

template <typename M, typename Layout>
Parse decode_impl(const std::uint8_t* bytes, std::size_t n, std::size_t size, std::uint16_t id, M& out, Layout layout) {
  if (n != size) return Parse::kWrongSize;
  M m;
  ByteReader r(bytes, n);
  layout(r, m);
  if (!r.ok() || r.position() != size) return Parse::kWrongSize;
  if (m.head.datagram_id != id) return Parse::kWrongId;
  if (m.head.packet_size != size) return Parse::kSizeFieldMismatch;
  FiniteCheck f;
  layout(f, m);
  if (!f.ok) return Parse::kNotFinite;
  out = m;
  return Parse::kOk;
}

}  // namespace

const char* to_string(Parse p) {
  switch (p) {
    case Parse::kOk: return "ok";
    case Parse::kWrongSize: return "wrong size";
    case Parse::kWrongId: return "wrong datagramId";
    case Parse::kSizeFieldMismatch: return "packetSize field disagrees with the datagram";
    case Parse::kBadEnum: return "state/quality out of range";
    case Parse::kNotFinite: return "a float is NaN or infinite";
  }
  return "?";
}

Parse decode(const std::uint8_t* bytes, std::size_t n, MsrData& out) {
  MsrData m;
  const Parse p = decode_impl(bytes, n, kMsrSize, kMsrId, m, [](auto& io, auto& x) { layout_msr(io, x); });
  if (p != Parse::kOk) return p;
  if (m.intf.state > static_cast<std::uint16_t>(State::kCmd) || m.intf.quality > static_cast<std::uint16_t>(Quality::kPerfect))
    return Parse::kBadEnum;
  out = m;
  return Parse::kOk;
}

Parse decode(const std::uint8_t* bytes, std::size_t n, CmdData& out) {
  return decode_impl(bytes, n, kCmdSize, kCmdId, out, [](auto& io, auto& x) { layout_cmd(io, x); });
}

void encode(const MsrData& m, std::uint8_t (&out)[kMsrSize]) {
  ByteWriter w(out, kMsrSize);
  layout_msr(w, m);
}

void encode(const CmdData& c, std::uint8_t (&out)[kCmdSize]) {
  ByteWriter w(out, kCmdSize);
  layout_cmd(w, c);
}

}  // namespace duet::dev::fri
