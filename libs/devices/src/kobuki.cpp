// SPDX-License-Identifier: Apache-2.0
#include "duet/dev/kobuki.hpp"

#include <algorithm>
#include <cmath>

#include "duet/dev/byte_io.hpp"

namespace duet::dev::kobuki {
namespace {
std::int16_t saturate(double v) { return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L)); }
std::uint8_t checksum(const std::uint8_t* from, std::size_t n) {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x ^= from[i];
  return x;
}
}  // namespace

BaseControl base_control(double v, double w, double wheelbase) {
  if (!std::isfinite(v) || !std::isfinite(w)) return {};
  const double b = 1000.0 * wheelbase;  // mm
  if (std::abs(w) < 1e-4) return {saturate(1000.0 * v), 0};
  const double radius = 1000.0 * v / w;
  if (std::abs(v) < 1e-4 || std::abs(radius) <= 1.0) return {saturate(b * w / 2.0), 1};
  if (std::abs(radius) > 32767.0) return {saturate(1000.0 * v), 0};  // wider than int16: as good as straight
  const double speed = radius > 0 ? (radius + b / 2.0) * w : (radius - b / 2.0) * w;
  return {saturate(speed), saturate(radius)};
}

void body_rates(const BaseControl& c, double& v, double& w, double wheelbase) {
  const double b = 1000.0 * wheelbase;
  if (c.radius_mm == 0) {
    v = c.speed_mm_s / 1000.0;
    w = 0;
  } else if (c.radius_mm == 1) {
    v = 0;
    w = 2.0 * c.speed_mm_s / b;
  } else {
    const double r = c.radius_mm;
    w = c.speed_mm_s / (r > 0 ? r + b / 2.0 : r - b / 2.0);
    v = r * w / 1000.0;
  }
}

std::size_t encode(const BaseControl& c, std::uint8_t (&out)[kBaseControlFrame]) {
  ByteWriter wr(out, sizeof out);
  wr.put(kHeader0), wr.put(kHeader1), wr.put(std::uint8_t{6}), wr.put(kIdBaseControl), wr.put(std::uint8_t{4});
  wr.put(c.speed_mm_s), wr.put(c.radius_mm);
  out[9] = checksum(out + 2, 7);
  return kBaseControlFrame;
}

std::size_t encode_feedback(const BasicSensorData& s, std::int16_t heading, std::uint8_t* out, std::size_t cap, bool bad) {
  ByteWriter wr(out, cap);
  wr.put(kHeader0), wr.put(kHeader1), wr.put(std::uint8_t{17 + 9});
  wr.put(kIdBasicSensorData), wr.put(std::uint8_t{15});
  wr.put(s.timestamp_ms), wr.put(s.bumper), wr.put(s.wheel_drop), wr.put(s.cliff), wr.put(s.left_encoder),
      wr.put(s.right_encoder), wr.put(s.left_pwm), wr.put(s.right_pwm), wr.put(s.button), wr.put(s.charger),
      wr.put(s.battery), wr.put(s.overcurrent);
  wr.put(kIdInertial), wr.put(std::uint8_t{7});
  wr.put(heading), wr.put(std::int16_t{0}), wr.put(std::uint8_t{0}), wr.put(std::uint8_t{0}), wr.put(std::uint8_t{0});
  const std::size_t n = wr.position();
  if (!wr.ok() || n + 1 > cap) return 0;
  out[n] = static_cast<std::uint8_t>(checksum(out + 2, n - 2) ^ (bad ? 0x5a : 0));
  return n + 1;
}

bool FrameParser::push(std::uint8_t b) {
  switch (stage_) {
    case Stage::kSync0:
      if (b == kHeader0) stage_ = Stage::kSync1;
      else ++skipped_;
      return false;
    case Stage::kSync1:
      if (b == kHeader1) stage_ = Stage::kLength;
      else {
        skipped_ += 1;
        stage_ = b == kHeader0 ? Stage::kSync1 : Stage::kSync0;
      }
      return false;
    case Stage::kLength:
      length_ = b;
      got_ = 0;
      xor_ = b;
      stage_ = length_ == 0 ? Stage::kChecksum : Stage::kPayload;
      return false;
    case Stage::kPayload:
      buf_[got_++] = b;
      xor_ ^= b;
      if (got_ == length_) stage_ = Stage::kChecksum;
      return false;
    case Stage::kChecksum:
      stage_ = Stage::kSync0;
      if (b != xor_) {
        ++checksum_errors_;  // the next frame's header is found by scanning on
        return false;
      }
      ++frames_;
      return true;
  }
  return false;
}

Parse parse_feedback(const std::uint8_t* payload, std::size_t n, BasicSensorData& out) {
  bool found = false;
  BasicSensorData s;
  std::size_t i = 0;
  while (i < n) {
    if (n - i < 2) return Parse::kBadSubPayload;
    const std::uint8_t id = payload[i], size = payload[i + 1];
    if (n - i - 2 < size) return Parse::kBadSubPayload;
    if (id == kIdBasicSensorData) {
      if (size != 15) return Parse::kBadSubPayload;
      ByteReader r(payload + i + 2, size);
      r(s.timestamp_ms), r(s.bumper), r(s.wheel_drop), r(s.cliff), r(s.left_encoder), r(s.right_encoder), r(s.left_pwm),
          r(s.right_pwm), r(s.button), r(s.charger), r(s.battery), r(s.overcurrent);
      found = r.ok();
    }
    i += 2u + size;
  }
  if (!found) return Parse::kNoSensorData;
  out = s;
  return Parse::kOk;
}

bool parse_command(const std::uint8_t* payload, std::size_t n, BaseControl& out) {
  std::size_t i = 0;
  while (i + 2 <= n) {
    const std::uint8_t id = payload[i], size = payload[i + 1];
    if (n - i - 2 < size) return false;
    if (id == kIdBaseControl && size == 4) {
      ByteReader r(payload + i + 2, 4);
      r(out.speed_mm_s), r(out.radius_mm);
      return r.ok();
    }
    i += 2u + size;
  }
  return false;
}

}  // namespace duet::dev::kobuki
