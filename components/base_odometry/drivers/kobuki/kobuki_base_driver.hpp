// SPDX-License-Identifier: Apache-2.0
#pragma once
// `kobuki` driver: a Kobuki (TurtleBot 2) differential base over its serial protocol (libs/devices/kobuki.hpp).
//
// An I/O thread owns the serial device: it (re)opens it, splits the byte stream into frames, integrates the
// odometry from the wrapping 16-bit encoders with the published constants, and answers every feedback frame
// (50 Hz) with a Base Control command from the component's latest wheel rates — at the device's pace, not at the
// component's 1 kHz, which would overrun 115200 baud. The device has no command timeout, so the driver has one:
// no write() for command_timeout_s, or the component deactivated, and it sends speed 0.
//
// Status: fault on a bumper, wheel-drop or cliff event, on silence (no feedback for feedback_timeout_s) and while
// the device is gone (it is reopened every 0.5 s: unplugging and plugging back in recovers); frames with a bad
// checksum or a bad sub-payload are refused and counted.
#include <atomic>
#include <mutex>
#include <thread>

#include "../../base_core.hpp"
#include "duet/dev/kobuki.hpp"
#include "duet/dev/serial_port.hpp"

namespace duet::components {

class KobukiBaseDriver final : public BaseDriver {
 public:
  KobukiBaseDriver(const config::KobukiSettings& s, const Vector3d& pose0, const std::string& origin);
  ~KobukiBaseDriver() override;
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, Vector3d& pose, VectorXq& inputs) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& inputs) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;
  std::uint64_t device_rejected() const noexcept override;
  /// Frames taken, Base Control commands sent (for tests).
  std::uint64_t frames() const;
  std::uint64_t commands_sent() const;

 private:
  void io_loop() noexcept;
  void on_feedback(const dev::kobuki::BasicSensorData& s, std::int64_t now) noexcept;
  rt::DriverStatus status_locked(std::int64_t now) const noexcept;

  config::KobukiSettings s_;
  std::thread thread_;
  std::atomic<bool> running_{true};

  mutable std::mutex m_;  // guards what follows
  Vector3d pose_;
  double rate_r_{0}, rate_l_{0};          // measured wheel rates, rad/s
  double v_cmd_{0}, w_cmd_{0};            // from the latest write()
  std::int64_t cmd_at_{0}, last_frame_{0};
  bool active_{false}, have_frame_{false}, open_{false};
  dev::kobuki::BasicSensorData last_{};
  std::string open_error_;
  std::uint64_t frames_{0}, sent_{0}, refused_{0}, checksum_errors_{0};
};

}  // namespace duet::components
