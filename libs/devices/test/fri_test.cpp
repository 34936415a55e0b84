// SPDX-License-Identifier: Apache-2.0
// FRI 1.0 datagrams: decode/encode against packets built by offset from the documented layout, every malformed
// case refused with its cause, and 10^5 random datagrams never crash the parser or yield a non-finite value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "duet/dev/fri.hpp"
#include "duet/testing/fri_layout.hpp"

namespace {

using namespace duet::dev;
using namespace duet::test::fri_layout;

const float kQ[7] = {0.1f, -0.2f, 0.3f, -0.4f, 0.5f, -0.6f, 0.7f};

TEST(FriLayout, StructSizesAreTheDocumentedOnes) {
  EXPECT_EQ(fri::kMsrSize, 916u);
  EXPECT_EQ(fri::kCmdSize, 376u);
}

TEST(FriLayout, DecodesAMeasurementBuiltByOffset) {
  Bytes b = measurement(4242, 1, 3, 0.002f, kQ, {0.01f, 0, 0, 0, 0, 0, -0.01f});
  b.u16(kReflSeq, 17);
  b.u16(kBoolData, 0x5);
  b.f32(kGravity + 4 * 6, 9.81f);
  fri::MsrData m;
  ASSERT_EQ(fri::decode(b.b.data(), b.b.size(), m), fri::Parse::kOk);
  EXPECT_EQ(m.head.send_seq, 4242);
  EXPECT_EQ(m.head.refl_seq, 17);
  EXPECT_EQ(m.krl.bool_data, 0x5);
  EXPECT_EQ(m.intf.state, 1);
  EXPECT_EQ(m.intf.quality, 3);
  EXPECT_FLOAT_EQ(m.intf.desired_msr_sample_time, 0.002f);
  EXPECT_EQ(m.robot.power, 0x7f);
  for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(m.data.cmd_jnt_pos[i], kQ[i]);
  EXPECT_FLOAT_EQ(m.data.msr_jnt_pos[0], 0.11f);
  EXPECT_FLOAT_EQ(m.data.cmd_jnt_pos_fri_offset[6], -0.01f);
  EXPECT_FLOAT_EQ(m.data.gravity[6], 9.81f);
}

TEST(FriLayout, EncodesACommandAtTheDocumentedOffsets) {
  fri::CmdData c;
  c.head = {7, 4242, 376, 0x1005};
  c.krl.bool_data = fri::kKrlRequestCommandMode;
  c.cmd.cmd_flags = fri::kCmdJntPos;
  for (int i = 0; i < 7; ++i) c.cmd.jnt_pos[i] = kQ[i];
  c.cmd.cart_damping[5] = 0.7f;
  std::uint8_t out[fri::kCmdSize];
  fri::encode(c, out);
  Bytes b(kCmdBytes);
  std::copy(out, out + sizeof out, b.b.begin());
  EXPECT_EQ(b.get_u16(kSendSeq), 7);
  EXPECT_EQ(b.get_u16(kReflSeq), 4242);
  EXPECT_EQ(b.get_u16(kPacketSize), 376);
  EXPECT_EQ(b.get_u16(kDatagramId), 0x1005);
  EXPECT_EQ(b.get_u16(kCmdBoolData), 1);
  EXPECT_EQ(b.get_u32(kCmdFlags), 0x0001u);
  for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(b.get_f32(kJntPos + 4 * i), kQ[i]);
  EXPECT_FLOAT_EQ(b.get_f32(kCartDamping + 20), 0.7f);
  fri::CmdData back;
  ASSERT_EQ(fri::decode(out, sizeof out, back), fri::Parse::kOk);
  EXPECT_EQ(back.head.refl_seq, 4242);
}

TEST(FriLayout, RefusesEachMalformedMeasurementWithItsCause) {
  fri::MsrData m;
  const Bytes good = measurement(1, 1, 2, 0.001f, kQ);
  ASSERT_EQ(fri::decode(good.b.data(), good.b.size(), m), fri::Parse::kOk);
  EXPECT_EQ(fri::decode(good.b.data(), 915, m), fri::Parse::kWrongSize);
  std::vector<std::uint8_t> longer = good.b;
  longer.push_back(0);
  EXPECT_EQ(fri::decode(longer.data(), longer.size(), m), fri::Parse::kWrongSize);
  EXPECT_EQ(fri::decode(good.b.data(), 0, m), fri::Parse::kWrongSize);
  Bytes id = good;
  id.u16(kDatagramId, 0x1005);
  EXPECT_EQ(fri::decode(id.b.data(), id.b.size(), m), fri::Parse::kWrongId);
  Bytes size = good;
  size.u16(kPacketSize, 900);
  EXPECT_EQ(fri::decode(size.b.data(), size.b.size(), m), fri::Parse::kSizeFieldMismatch);
  Bytes state = good;
  state.u16(kState, 3);
  EXPECT_EQ(fri::decode(state.b.data(), state.b.size(), m), fri::Parse::kBadEnum);
  Bytes quality = good;
  quality.u16(kQuality, 9);
  EXPECT_EQ(fri::decode(quality.b.data(), quality.b.size(), m), fri::Parse::kBadEnum);
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Bytes nan = good;
    nan.f32(kMsrJntPos + 12, bad);
    EXPECT_EQ(fri::decode(nan.b.data(), nan.b.size(), m), fri::Parse::kNotFinite);
    Bytes g = good;
    g.f32(kGravity, bad);
    EXPECT_EQ(fri::decode(g.b.data(), g.b.size(), m), fri::Parse::kNotFinite);
  }
  // The refused decodes left the last good value in place.
  EXPECT_FLOAT_EQ(m.data.msr_jnt_pos[3], kQ[3]);
}

TEST(FriLayout, SequenceOrderWrapsAt16Bits) {
  EXPECT_TRUE(fri::newer(1, 0));
  EXPECT_TRUE(fri::newer(0, 65535));
  EXPECT_FALSE(fri::newer(5, 5));
  EXPECT_FALSE(fri::newer(4, 5));
  EXPECT_FALSE(fri::newer(65535, 0));
}

TEST(FriLayout, HundredThousandRandomDatagramsNeverCrashOrPassNonFinite) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 1200), pos(0, 915);
  const Bytes good = measurement(1, 2, 3, 0.001f, kQ);
  int accepted = 0;
  for (int i = 0; i < 100000; ++i) {
    std::vector<std::uint8_t> d;
    if (i % 2) {
      d.resize(static_cast<std::size_t>(size(rng)));
      for (auto& x : d) x = static_cast<std::uint8_t>(byte(rng));
    } else {  // a valid measurement with a few bytes flipped: reaches the field checks
      d = good.b;
      for (int k = 0; k < 1 + i % 5; ++k) d[static_cast<std::size_t>(pos(rng))] = static_cast<std::uint8_t>(byte(rng));
    }
    fri::MsrData m;
    fri::CmdData c;
    if (fri::decode(d.data(), d.size(), m) == fri::Parse::kOk) {
      ++accepted;
      for (const float v : m.data.msr_jnt_pos) ASSERT_TRUE(std::isfinite(v));
      ASSERT_LE(m.intf.state, 2);
      ASSERT_LE(m.intf.quality, 3);
    }
    fri::decode(d.data(), d.size(), c);
  }
  EXPECT_GT(accepted, 100);  // flips in unchecked bytes (user data, counters) still decode
}

}  // namespace
