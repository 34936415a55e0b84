// SPDX-License-Identifier: Apache-2.0
#include "kobuki_base_driver.hpp"

#include <cmath>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"

namespace duet::components {

namespace kb = dev::kobuki;

namespace {
constexpr std::int64_t kReopenNs = 500000000;
double ticks_to_rad(int ticks) { return 2.0 * M_PI * ticks / kb::kTicksPerRev; }
}  // namespace

KobukiBaseDriver::KobukiBaseDriver(const config::KobukiSettings& s, const Vector3d& pose0, const std::string& origin)
    : s_(s), pose_(pose0) {
  DUET_THROW_UNLESS(ConfigError, !s_.device().empty(), origin, ": kobuki.device: missing (e.g. /dev/ttyUSB0)");
  if (s_.baud() == 0) s_.set_baud(115200);
  DUET_THROW_UNLESS(ConfigError, s_.baud() == 115200, origin, ": kobuki.baud: ", s_.baud(), ", the Kobuki speaks 115200");
  if (s_.feedback_timeout_s() == 0) s_.set_feedback_timeout_s(0.1);
  if (s_.command_timeout_s() == 0) s_.set_command_timeout_s(0.1);
  DUET_THROW_UNLESS(ConfigError, s_.feedback_timeout_s() > 0.02 && s_.feedback_timeout_s() <= 5, origin,
                    ": kobuki.feedback_timeout_s: ", s_.feedback_timeout_s(), ", expected 0.02 < t <= 5 s (frames come at 50 Hz)");
  DUET_THROW_UNLESS(ConfigError, s_.command_timeout_s() > 0 && s_.command_timeout_s() <= 5, origin,
                    ": kobuki.command_timeout_s: ", s_.command_timeout_s(), ", expected 0 < t <= 5 s");
  thread_ = std::thread([this] { io_loop(); });
}

KobukiBaseDriver::~KobukiBaseDriver() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void KobukiBaseDriver::io_loop() noexcept {
  dev::SerialPort port;
  kb::FrameParser parser;
  std::uint8_t buf[512];
  std::int64_t last_try = 0;
  std::uint64_t seen_checksum_errors = 0;
  while (running_) {
    const std::int64_t now = rt::mono_ns();
    if (!port.is_open()) {
      if (now - last_try < kReopenNs) {
        port.read(buf, 0, 10);  // not open: returns at once; wait a little
        struct timespec ts{0, 10000000};
        nanosleep(&ts, nullptr);
        continue;
      }
      last_try = now;
      const bool ok = port.open(s_.device(), static_cast<int>(s_.baud()));
      std::lock_guard<std::mutex> lock(m_);
      open_ = ok;
      open_error_ = ok ? "" : port.error();
      have_frame_ = false;  // odometry goes on from the next frame; no jump from a stale encoder reference
      parser = kb::FrameParser();
      seen_checksum_errors = 0;
      continue;
    }
    const long n = port.read(buf, sizeof buf, 20);
    if (n < 0) {
      port.close();
      std::lock_guard<std::mutex> lock(m_);
      open_ = false;
      open_error_ = s_.device() + " is gone (unplugged?)";
      continue;
    }
    if (n == 0) continue;
    const std::int64_t t = rt::mono_ns();
    const auto count_checksum_errors = [&] {
      if (parser.checksum_errors() == seen_checksum_errors) return;
      std::lock_guard<std::mutex> lock(m_);
      checksum_errors_ += parser.checksum_errors() - seen_checksum_errors;
      seen_checksum_errors = parser.checksum_errors();
    };
    parser.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* payload, std::size_t len) {
      count_checksum_errors();  // before the answer: what was refused is counted by the time the device hears back
      kb::BasicSensorData s;
      if (kb::parse_feedback(payload, len, s) != kb::Parse::kOk) {
        std::lock_guard<std::mutex> lock(m_);
        ++refused_;
        return;
      }
      on_feedback(s, t);
      // Answer at the device's pace with the current command (or a stop).
      double v = 0, w = 0;
      {
        std::lock_guard<std::mutex> lock(m_);
        if (active_ && t - cmd_at_ < static_cast<std::int64_t>(s_.command_timeout_s() * 1e9)) v = v_cmd_, w = w_cmd_;
      }
      std::uint8_t out[kb::kBaseControlFrame];
      kb::encode(kb::base_control(v, w), out);
      if (port.write(out, sizeof out)) {
        std::lock_guard<std::mutex> lock(m_);
        ++sent_;
      }
    });
    count_checksum_errors();
  }
  // Leaving: a last stop, as the device would go on with its last command.
  if (port.is_open()) {
    std::uint8_t out[kb::kBaseControlFrame];
    kb::encode(kb::BaseControl{}, out);
    port.write(out, sizeof out);
  }
}

void KobukiBaseDriver::on_feedback(const kb::BasicSensorData& s, std::int64_t now) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  ++frames_;
  if (have_frame_) {
    // Differential odometry from the wrapping encoders (published constants), midpoint heading.
    const double dl = ticks_to_rad(kb::encoder_delta(s.left_encoder, last_.left_encoder)) * kb::kWheelRadius;
    const double dr = ticks_to_rad(kb::encoder_delta(s.right_encoder, last_.right_encoder)) * kb::kWheelRadius;
    const double ds = 0.5 * (dl + dr), dphi = (dr - dl) / kb::kWheelbase;
    pose_[0] += ds * std::cos(pose_[2] + 0.5 * dphi);
    pose_[1] += ds * std::sin(pose_[2] + 0.5 * dphi);
    pose_[2] += dphi;
    const int dt_ms = static_cast<std::uint16_t>(s.timestamp_ms - last_.timestamp_ms);
    if (dt_ms > 0) {
      rate_r_ = dr / kb::kWheelRadius / (dt_ms * 1e-3);
      rate_l_ = dl / kb::kWheelRadius / (dt_ms * 1e-3);
    }
  }
  last_ = s;
  have_frame_ = true;
  last_frame_ = now;
}

rt::DriverStatus KobukiBaseDriver::status_locked(std::int64_t now) const noexcept {
  if (!open_) return rt::DriverStatus::fault("%s", open_error_.empty() ? "opening the device" : open_error_.c_str());
  if (!have_frame_) return rt::DriverStatus::fault("no feedback from the Kobuki on %s yet", s_.device().c_str());
  const double silent = static_cast<double>(now - last_frame_) * 1e-9;
  if (silent > s_.feedback_timeout_s())
    return rt::DriverStatus::fault("no feedback from the Kobuki for %.0f ms (limit %.0f ms)", silent * 1e3,
                                   s_.feedback_timeout_s() * 1e3);
  if (last_.bumper) return rt::DriverStatus::fault("bumper pressed (0x%02x)", last_.bumper);
  if (last_.wheel_drop) return rt::DriverStatus::fault("wheel drop (0x%02x)", last_.wheel_drop);
  if (last_.cliff) return rt::DriverStatus::fault("cliff detected (0x%02x)", last_.cliff);
  return rt::DriverStatus::ok();
}

rt::DriverStatus KobukiBaseDriver::activate(rt::MonoTime) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  const rt::DriverStatus st = status_locked(rt::mono_ns());
  active_ = !st.is_fault();
  v_cmd_ = w_cmd_ = 0;
  return st;
}

rt::DriverStatus KobukiBaseDriver::read(rt::MonoTime, Vector3d& pose, VectorXq& inputs) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  pose = pose_;
  inputs[0] = rate_r_;
  inputs[1] = rate_l_;
  return status_locked(rt::mono_ns());
}

rt::DriverStatus KobukiBaseDriver::write(rt::MonoTime, const VectorXq& inputs) noexcept {
  // Wheel rates [ω_r ω_l] → body rates with the Kobuki's constants.
  const double wr = std::isfinite(inputs[0]) ? inputs[0] : 0.0, wl = std::isfinite(inputs[1]) ? inputs[1] : 0.0;
  std::lock_guard<std::mutex> lock(m_);
  v_cmd_ = 0.5 * kb::kWheelRadius * (wr + wl);
  w_cmd_ = kb::kWheelRadius * (wr - wl) / kb::kWheelbase;
  cmd_at_ = rt::mono_ns();
  return rt::DriverStatus::ok();
}

void KobukiBaseDriver::deactivate(rt::MonoTime) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  active_ = false;  // the I/O thread answers the next frame with a stop
  v_cmd_ = w_cmd_ = 0;
}

std::uint64_t KobukiBaseDriver::device_rejected() const noexcept {
  std::lock_guard<std::mutex> lock(m_);
  return refused_ + checksum_errors_;
}
std::uint64_t KobukiBaseDriver::frames() const {
  std::lock_guard<std::mutex> lock(m_);
  return frames_;
}
std::uint64_t KobukiBaseDriver::commands_sent() const {
  std::lock_guard<std::mutex> lock(m_);
  return sent_;
}

}  // namespace duet::components
