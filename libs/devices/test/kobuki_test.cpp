// SPDX-License-Identifier: Apache-2.0
// The Kobuki serial protocol against frames written out byte by byte from the published specification: Base
// Control speeds/radii as int16 LSB first with the XOR checksum, Basic Sensor Data fields at their offsets, resync
// after garbage and bad checksums, encoder wrap over 65535, and 10^5 random byte streams never crash the parser.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "duet/dev/kobuki.hpp"

namespace {

using namespace duet::dev::kobuki;

std::vector<std::uint8_t> control_bytes(double v, double w) {
  std::uint8_t out[kBaseControlFrame];
  EXPECT_EQ(encode(base_control(v, w), out), 10u);
  return {out, out + 10};
}

TEST(KobukiProtocol, BaseControlFramesAreTheDocumentedBytes) {
  // 0.2 m/s straight: speed 200 = 0x00C8, radius 0; checksum = 06^01^04^C8^00^00^00 = 0xCB.
  EXPECT_EQ(control_bytes(0.2, 0.0), (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0xC8, 0x00, 0x00, 0x00, 0xCB}));
  // Backwards -0.3 m/s: -300 = 0xFED4, LSB first; checksum 06^01^04^D4^FE = 0x29.
  EXPECT_EQ(control_bytes(-0.3, 0.0), (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0xD4, 0xFE, 0x00, 0x00, 0x29}));
  // Turn in place at 1 rad/s: radius 1, speed = wheelbase/2 · w = 115 mm/s = 0x73; checksum 06^01^04^73^01 = 0x71.
  EXPECT_EQ(control_bytes(0.0, 1.0), (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0x73, 0x00, 0x01, 0x00, 0x71}));
  // Arc v 0.2, w 0.5: radius 400 mm = 0x0190, speed (400 + 115)·0.5 = 257.5 → 258 = 0x0102.
  const auto arc = control_bytes(0.2, 0.5);
  EXPECT_EQ(arc[5] | arc[6] << 8, 258);
  EXPECT_EQ(arc[7] | arc[8] << 8, 400);
  EXPECT_EQ(arc[9], 0x06 ^ 0x01 ^ 0x04 ^ 0x02 ^ 0x01 ^ 0x90 ^ 0x01);
  // NaN never becomes motion.
  EXPECT_EQ(control_bytes(std::numeric_limits<double>::quiet_NaN(), 0.1)[5], 0);
  // Saturation: 100 m/s is int16's maximum, not a wrapped negative speed.
  const auto fast = control_bytes(100.0, 0.0);
  EXPECT_EQ(static_cast<std::int16_t>(fast[5] | fast[6] << 8), 32767);
}

TEST(KobukiProtocol, BodyRatesInvertTheBaseControlRule) {
  for (const auto& [v, w] : std::vector<std::pair<double, double>>{{0.2, 0}, {0, 1.2}, {0.3, 0.5}, {0.3, -0.5}, {-0.2, 0.4}}) {
    double v2, w2;
    body_rates(base_control(v, w), v2, w2);
    EXPECT_NEAR(v2, v, 2e-3) << v << " " << w;
    EXPECT_NEAR(w2, w, 1e-2) << v << " " << w;
  }
}

// A feedback frame written out from the specification: Basic Sensor Data (id 1, 15 bytes) then an Inertial
// Sensor Data sub-payload (id 4, 7 bytes) that the driver skips.
std::vector<std::uint8_t> feedback_frame(std::uint16_t ts, std::uint8_t bumper, std::uint16_t left, std::uint16_t right,
                                         bool good_checksum = true) {
  std::vector<std::uint8_t> f = {0xAA, 0x55, 26,
                                 0x01, 0x0F, static_cast<std::uint8_t>(ts & 0xff), static_cast<std::uint8_t>(ts >> 8), bumper,
                                 0x02 /*wheel drop*/, 0x04 /*cliff*/, static_cast<std::uint8_t>(left & 0xff),
                                 static_cast<std::uint8_t>(left >> 8), static_cast<std::uint8_t>(right & 0xff),
                                 static_cast<std::uint8_t>(right >> 8), 0xF6 /*pwm -10*/, 0x0A, 0x00, 0x00, 162 /*16.2 V*/, 0x00,
                                 0x04, 0x07, 0x10, 0x27, 0, 0, 0, 0, 0};
  std::uint8_t x = 0;
  for (std::size_t i = 2; i < f.size(); ++i) x ^= f[i];
  f.push_back(good_checksum ? x : static_cast<std::uint8_t>(~x));
  return f;
}

TEST(KobukiProtocol, ParsesBasicSensorDataAtTheDocumentedOffsets) {
  FrameParser p;
  BasicSensorData s;
  int frames = 0;
  const auto f = feedback_frame(0xBEEF, kBumperCentral, 65535, 12);
  p.feed(f.data(), f.size(), [&](const std::uint8_t* payload, std::size_t n) {
    ASSERT_EQ(parse_feedback(payload, n, s), Parse::kOk);
    ++frames;
  });
  ASSERT_EQ(frames, 1);
  EXPECT_EQ(s.timestamp_ms, 0xBEEF);
  EXPECT_EQ(s.bumper, kBumperCentral);
  EXPECT_EQ(s.wheel_drop, kDropLeft);
  EXPECT_EQ(s.cliff, kCliffLeft);
  EXPECT_EQ(s.left_encoder, 65535);
  EXPECT_EQ(s.right_encoder, 12);
  EXPECT_EQ(s.left_pwm, -10);
  EXPECT_EQ(s.battery, 162);
  // And our own encoder writes the same bytes.
  BasicSensorData mine = s;
  std::uint8_t out[64];
  const std::size_t n = encode_feedback(mine, 10000, out, sizeof out);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), f);
}

TEST(KobukiProtocol, ResynchronisesAfterGarbageBadChecksumsAndSplitReads) {
  FrameParser p;
  std::vector<std::uint8_t> stream = {0x00, 0xAA, 0x13, 0x55, 0xAA};  // garbage, a false start
  const auto bad = feedback_frame(1, 0, 0, 0, false);
  const auto good = feedback_frame(2, 0, 100, 200);
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good.begin(), good.end());
  std::vector<std::uint16_t> seen;
  for (std::size_t i = 0; i < stream.size(); i += 3)  // three bytes at a time, as a serial read may deliver
    p.feed(stream.data() + i, std::min<std::size_t>(3, stream.size() - i), [&](const std::uint8_t* payload, std::size_t n) {
      BasicSensorData s;
      if (parse_feedback(payload, n, s) == Parse::kOk) seen.push_back(s.timestamp_ms);
    });
  EXPECT_EQ(seen, std::vector<std::uint16_t>{2});
  EXPECT_EQ(p.checksum_errors(), 1u);
  EXPECT_GE(p.skipped_bytes(), 3u);
}

TEST(KobukiProtocol, RefusesSubPayloadsThatDoNotFit) {
  BasicSensorData s;
  const std::uint8_t overrun[] = {0x01, 0x0F, 1, 2, 3};  // says 15 bytes, has 3
  EXPECT_EQ(parse_feedback(overrun, sizeof overrun, s), Parse::kBadSubPayload);
  const std::uint8_t short_basic[] = {0x01, 0x02, 1, 2};  // Basic Sensor Data must be 15 bytes
  EXPECT_EQ(parse_feedback(short_basic, sizeof short_basic, s), Parse::kBadSubPayload);
  const std::uint8_t other_only[] = {0x04, 0x01, 0x00};
  EXPECT_EQ(parse_feedback(other_only, sizeof other_only, s), Parse::kNoSensorData);
  const std::uint8_t dangling[] = {0x04};
  EXPECT_EQ(parse_feedback(dangling, sizeof dangling, s), Parse::kBadSubPayload);
}

TEST(KobukiProtocol, EncoderDeltaWrapsOver65535) {
  EXPECT_EQ(encoder_delta(5, 65530), 11);
  EXPECT_EQ(encoder_delta(65530, 5), -11);
  EXPECT_EQ(encoder_delta(1000, 900), 100);
}

TEST(KobukiProtocol, HundredThousandRandomStreamsNeverCrashTheParser) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255), len(1, 64);
  FrameParser p;
  const auto good = feedback_frame(7, 0, 1, 2);
  std::uint64_t parsed = 0;
  for (int i = 0; i < 100000; ++i) {
    std::vector<std::uint8_t> chunk(static_cast<std::size_t>(len(rng)));
    for (auto& b : chunk) b = static_cast<std::uint8_t>(byte(rng));
    if (i % 10 == 0) chunk.insert(chunk.end(), good.begin(), good.end());
    p.feed(chunk.data(), chunk.size(), [&](const std::uint8_t* payload, std::size_t n) {
      BasicSensorData s;
      parse_feedback(payload, n, s);
      ++parsed;
    });
  }
  EXPECT_GT(parsed, 1000u);  // most inserted good frames are found despite the noise around them
}

}  // namespace
