// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Kobuki (TurtleBot 2) serial protocol, from its published protocol specification: 115200 8N1; every frame is
//   0xAA 0x55 | length | sub-payloads | checksum      length = bytes of sub-payloads, checksum = XOR of length and
//                                                     every sub-payload byte
// and every sub-payload is  id | size | size bytes  (little-endian fields). Duet uses
//   host → base  Base Control (id 1, size 4): speed int16 mm/s, radius int16 mm (0 = straight, 1 = turn in place)
//   base → host  Basic Sensor Data (id 1, size 15) at 50 Hz, and skips the other feedback sub-payloads by size.
#include <cstddef>
#include <cstdint>

namespace duet::dev::kobuki {

/// Published constants of the Kobuki base.
inline constexpr double kWheelRadius = 0.035;   // m
inline constexpr double kWheelbase = 0.23;      // m, between the wheels
inline constexpr double kTicksPerRev = 2578.33; // encoder ticks per wheel revolution
inline constexpr std::uint8_t kHeader0 = 0xAA, kHeader1 = 0x55;
inline constexpr std::uint8_t kIdBaseControl = 1, kIdBasicSensorData = 1, kIdInertial = 4;
inline constexpr std::size_t kBaseControlFrame = 10;  // AA 55 06 | 01 04 speed radius | checksum

/// Bits of BasicSensorData.
enum : std::uint8_t { kBumperRight = 1, kBumperCentral = 2, kBumperLeft = 4 };
enum : std::uint8_t { kDropRight = 1, kDropLeft = 2 };
enum : std::uint8_t { kCliffRight = 1, kCliffCentral = 2, kCliffLeft = 4 };

struct BaseControl {
  std::int16_t speed_mm_s{0}, radius_mm{0};
};
struct BasicSensorData {
  std::uint16_t timestamp_ms{0};  // wraps at 65536
  std::uint8_t bumper{0}, wheel_drop{0}, cliff{0};
  std::uint16_t left_encoder{0}, right_encoder{0};  // ticks, wrap at 65536
  std::int8_t left_pwm{0}, right_pwm{0};
  std::uint8_t button{0}, charger{0}, battery{0}, overcurrent{0};  // battery in 0.1 V
};

/// The Base Control command for body rates (v m/s, w rad/s) — the rule of the Kobuki's own driver: radius 0 for a
/// straight run, radius 1 and the wheel speed for a turn in place, otherwise radius = v/w and speed = the outer
/// wheel's speed. Saturates to int16; NaN gives a stop.
BaseControl base_control(double v, double w, double wheelbase = kWheelbase);
/// The body rates a Base Control command means (the device's side of the same rule).
void body_rates(const BaseControl& c, double& v, double& w, double wheelbase = kWheelbase);

std::size_t encode(const BaseControl& c, std::uint8_t (&out)[kBaseControlFrame]);
/// A feedback frame with Basic Sensor Data and an Inertial Sensor Data sub-payload (heading in 0.01°). `bad_checksum`
/// writes a wrong checksum (the emulator's knob). Returns the frame's size (30 bytes), 0 when `cap` is too small.
std::size_t encode_feedback(const BasicSensorData& s, std::int16_t heading_centideg, std::uint8_t* out, std::size_t cap,
                            bool bad_checksum = false);

/// Splits a byte stream into frames: resynchronises on 0xAA 0x55, checks the checksum, and hands each good
/// frame's sub-payload bytes to the callback. Any byte sequence is safe to feed.
class FrameParser {
 public:
  template <typename F>
  void feed(const std::uint8_t* bytes, std::size_t n, F&& on_payload) {
    for (std::size_t i = 0; i < n; ++i)
      if (push(bytes[i])) on_payload(static_cast<const std::uint8_t*>(buf_), static_cast<std::size_t>(length_));
  }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t checksum_errors() const { return checksum_errors_; }
  std::uint64_t skipped_bytes() const { return skipped_; }

 private:
  bool push(std::uint8_t b);  // true when a good frame ended with this byte
  enum class Stage : std::uint8_t { kSync0, kSync1, kLength, kPayload, kChecksum } stage_{Stage::kSync0};
  std::uint8_t buf_[256]{};
  std::uint8_t length_{0}, got_{0}, xor_{0};
  std::uint64_t frames_{0}, checksum_errors_{0}, skipped_{0};
};

enum class Parse : std::uint8_t { kOk, kNoSensorData, kBadSubPayload };
/// The Basic Sensor Data of a feedback frame's sub-payloads (each sub-payload checked to fit; its size must be 15).
Parse parse_feedback(const std::uint8_t* payload, std::size_t n, BasicSensorData& out);
/// The Base Control of a command frame's sub-payloads (the emulator's side); false when there is none or it is bad.
bool parse_command(const std::uint8_t* payload, std::size_t n, BaseControl& out);

/// Wheel travel in ticks between two readings of a 16-bit encoder (wrap-safe: |Δ| < 32768 ticks per reading).
inline int encoder_delta(std::uint16_t now, std::uint16_t before) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(now - before)); }

}  // namespace duet::dev::kobuki
