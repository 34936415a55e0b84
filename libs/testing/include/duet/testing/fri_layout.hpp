// SPDX-License-Identifier: Apache-2.0
#pragma once
// FRI 1.0 datagrams built by byte offset from the documented layout (friComm.h: 4-byte packing, little-endian) —
// independently of duet/dev/fri.hpp, so a wrong struct there cannot make its own test pass.
#include <cstdint>
#include <cstring>
#include <vector>

namespace duet::test::fri_layout {

// Measurement (916 bytes): head 0, krl 8 (intData 8, realData 72, boolData 136, fill 138), intf 140 (timestamp 140,
// state 144, quality 146, desiredMsrSampleTime 148, desiredCmdSampleTime 152, safetyLimits 156, stat 160: answerRate,
// latency, jitter, missRate, missCounter), robot 180 (power 180, control 182, error 184, warning 186, temperature
// 188), data 216 (msrJntPos 216, msrCartPos 244, cmdJntPos 292, cmdJntPosFriOffset 320, cmdCartPos 348,
// cmdCartPosFriOffset 396, msrJntTrq 444, estExtJntTrq 472, estExtTcpFT 500, jacobian 524, massMatrix 692,
// gravity 888).
enum MsrOffset : std::size_t {
  kSendSeq = 0, kReflSeq = 2, kPacketSize = 4, kDatagramId = 6, kBoolData = 136, kTimestamp = 140, kState = 144,
  kQuality = 146, kMsrSampleTime = 148, kCmdSampleTime = 152, kAnswerRate = 160, kPower = 180, kControl = 182,
  kMsrJntPos = 216, kCmdJntPos = 292, kCmdJntPosFriOffset = 320, kGravity = 888, kMsrBytes = 916,
};
// Command (376 bytes): head 0, krl 8 (boolData 136), cmdFlags 140, jntPos 144, cartPos 172, addJntTrq 220,
// addTcpFT 248, jntStiffness 272, jntDamping 300, cartStiffness 328, cartDamping 352.
enum CmdOffset : std::size_t { kCmdBoolData = 136, kCmdFlags = 140, kJntPos = 144, kCartPos = 172, kCartDamping = 352, kCmdBytes = 376 };

struct Bytes {
  std::vector<std::uint8_t> b;
  explicit Bytes(std::size_t n) : b(n, 0) {}
  void u16(std::size_t off, std::uint16_t v) { b[off] = static_cast<std::uint8_t>(v & 0xff), b[off + 1] = static_cast<std::uint8_t>(v >> 8); }
  void u32(std::size_t off, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[off + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f32(std::size_t off, float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    u32(off, u);
  }
  std::uint16_t get_u16(std::size_t off) const { return static_cast<std::uint16_t>(b[off] | (b[off + 1] << 8)); }
  std::uint32_t get_u32(std::size_t off) const {
    return static_cast<std::uint32_t>(b[off] | (b[off + 1] << 8) | (b[off + 2] << 16)) | (static_cast<std::uint32_t>(b[off + 3]) << 24);
  }
  float get_f32(std::size_t off) const {
    const std::uint32_t u = get_u32(off);
    float v;
    std::memcpy(&v, &u, 4);
    return v;
  }
};

/// A measurement: state (0 OFF, 1 MON, 2 CMD), quality (0..3), drives on, sample time T, msrJntPos = cmdJntPos = q.
inline Bytes measurement(std::uint16_t seq, std::uint16_t state, std::uint16_t quality, float T, const float (&q)[7],
                         const float (&offset)[7] = {0, 0, 0, 0, 0, 0, 0}) {
  Bytes m(kMsrBytes);
  m.u16(kSendSeq, seq);
  m.u16(kPacketSize, 916);
  m.u16(kDatagramId, 0x2006);
  m.f32(kTimestamp, 0.001f * seq);
  m.u16(kState, state);
  m.u16(kQuality, quality);
  m.f32(kMsrSampleTime, T);
  m.f32(kCmdSampleTime, T);
  m.f32(kAnswerRate, 1.0f);
  m.u16(kPower, 0x7f);
  m.u16(kControl, 1);
  for (int i = 0; i < 7; ++i) {
    m.f32(kMsrJntPos + 4 * i, q[i] + offset[i]);
    m.f32(kCmdJntPos + 4 * i, q[i]);
    m.f32(kCmdJntPosFriOffset + 4 * i, offset[i]);
  }
  return m;
}

}  // namespace duet::test::fri_layout
