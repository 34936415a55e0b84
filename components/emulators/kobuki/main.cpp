// SPDX-License-Identifier: Apache-2.0
// duet_kobuki_emulator CONFIG.yaml — a Kobuki base on a pseudo-terminal pair: the Kobuki serial protocol's device
// side (Base Control in, Basic Sensor Data + Inertial Sensor Data out at 50 Hz), differential kinematics with the
// published constants, 16-bit encoders that wrap, and knobs for encoder noise, checksum errors, a bumper event and
// unplugging (the pty closes, and a new one appears at the same link). Prints the device path; `link` names a
// symlink to it for the driver's kobuki.device. Health on DDS like a component.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/emulators.pb.h"
#include "duet/dev/kobuki.hpp"
#include "duet/dev/serial_port.hpp"
#include "duet/error.hpp"
#include "emulator_main.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/mw/topics.hpp"

namespace duet::emulators {
namespace {

namespace kb = dev::kobuki;

/// Whether `link` may be made or replaced: nothing there, or a symbolic link.
bool replaceable(const std::string& link) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::symlink_status(link, ec);
  return !std::filesystem::exists(st) || std::filesystem::is_symlink(st);
}

config::KobukiEmulatorConfig load(const std::string& path) {
  config::KobukiEmulatorConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("kobuki");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing");
  DUET_THROW_UNLESS(ConfigError, !c.link().empty(), path, ": link: missing (the device path the driver opens)");
  DUET_THROW_UNLESS(ConfigError, replaceable(c.link()), path, ": link: ", c.link(),
                    " exists and is not a symbolic link; the emulator makes and removes only a link of its own (name another path)");
  DUET_THROW_UNLESS(ConfigError, c.initial_pose_size() == 0 || c.initial_pose_size() == 3, path, ": initial_pose: has ",
                    c.initial_pose_size(), " entries, expected 3");
  DUET_THROW_UNLESS(ConfigError, c.checksum_error_rate() >= 0 && c.checksum_error_rate() <= 1, path,
                    ": checksum_error_rate: ", c.checksum_error_rate(), ", expected 0..1");
  DUET_THROW_UNLESS(ConfigError, c.encoder_noise_ticks() >= 0 && c.encoder_noise_ticks() <= 100, path,
                    ": encoder_noise_ticks: ", c.encoder_noise_ticks(), ", expected 0..100");
  for (const double v : {c.bumper_at_s(), c.bumper_for_s(), c.unplug_at_s(), c.unplug_for_s()})
    DUET_THROW_UNLESS(ConfigError, std::isfinite(v) && v >= 0, path, ": bumper_*/unplug_* times: expected >= 0 s");
  DUET_THROW_UNLESS(ConfigError, c.initial_encoder() <= 65535, path, ": initial_encoder: ", c.initial_encoder(), ", expected 0..65535");
  return c;
}

bool within(double t, double at, double length) { return at > 0 && t >= at && (length == 0 || t < at + length); }

/// Points `link` at the pty's device atomically (a driver never sees a missing or half-made link); never over a
/// file that is not a symbolic link.
void point_link(const std::string& link, const std::string& target) {
  DUET_THROW_UNLESS(Error, replaceable(link), link, ": exists and is not a symbolic link: not replaced");
  const std::string tmp = link + ".tmp" + std::to_string(getpid());
  std::filesystem::remove(tmp);
  std::filesystem::create_symlink(target, tmp);
  std::filesystem::rename(tmp, link);
}

/// Removes `link` only while it is the link this emulator made (to `target`): whatever else is there now stays.
void remove_own_link(const std::string& link, const std::string& target) {
  std::error_code ec;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(link, ec)) && std::filesystem::read_symlink(link, ec) == target)
    std::filesystem::remove(link, ec);
}

int run(const std::string& path) {
  auto& stop = rt::install_stop_signals();
  const config::KobukiEmulatorConfig c = load(path);
  auto participant = mw::Participant::create(rt::participant_options(c.dds(), path));
  rt::PeriodicLoop loop(50.0, &stop);
  rt::HealthReporter health(*participant, mw::topic(c.robot_name(), c.instance(), "health"), c.instance(), "emulator", 50.0);
  std::mt19937_64 rng(c.seed());
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  double x = c.initial_pose_size() ? c.initial_pose(0) : 0, y = c.initial_pose_size() ? c.initial_pose(1) : 0,
         phi = c.initial_pose_size() ? c.initial_pose(2) : 0;
  double ticks_l = c.initial_encoder() ? c.initial_encoder() : 65000, ticks_r = ticks_l;  // continuous; sent mod 65536
  kb::BaseControl cmd;
  kb::FrameParser parser;
  std::unique_ptr<dev::PseudoTerminal> pty = std::make_unique<dev::PseudoTerminal>();
  point_link(c.link(), pty->slave_path());
  rt::log_info(c.instance(), "Kobuki emulator on " + pty->slave_path() + " (link " + c.link() + ")");
  std::cout << "device " << pty->slave_path() << std::endl;
  const std::int64_t t0 = rt::mono_ns();
  std::uint64_t commands = 0, refused = 0, frames = 0;
  std::uint8_t buf[512], out[64];
  bool bumper_was = false;
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    const double t = static_cast<double>(wake - t0) * 1e-9;
    const double dt = 1.0 / 50.0;
    const bool plugged = !within(t, c.unplug_at_s(), c.unplug_for_s());
    if (!plugged && pty) {
      remove_own_link(c.link(), pty->slave_path());
      pty.reset();  // the device disappears: the driver's reads fail
      cmd = {};
      rt::log_warn(c.instance(), "unplugged");
    } else if (plugged && !pty) {
      pty = std::make_unique<dev::PseudoTerminal>();
      point_link(c.link(), pty->slave_path());
      rt::log_info(c.instance(), "plugged in again on " + pty->slave_path());
    }
    if (pty) {
      for (long n; (n = pty->read(buf, sizeof buf, 0)) > 0;)
        parser.feed(buf, static_cast<std::size_t>(n), [&](const std::uint8_t* payload, std::size_t len) {
          kb::BaseControl b;
          if (kb::parse_command(payload, len, b)) {
            cmd = b;
            ++commands;
          } else {
            ++refused;
          }
        });
    }
    // The base moves as commanded (the device has no timeout of its own) — differential kinematics.
    double v = 0, w = 0;
    kb::body_rates(cmd, v, w);
    if (!plugged) v = w = 0;
    const double vr = v + w * kb::kWheelbase / 2, vl = v - w * kb::kWheelbase / 2;
    const double per_m = kb::kTicksPerRev / (2 * M_PI * kb::kWheelRadius);
    ticks_r += vr * dt * per_m;
    ticks_l += vl * dt * per_m;
    x += v * dt * std::cos(phi + 0.5 * w * dt);
    y += v * dt * std::sin(phi + 0.5 * w * dt);
    phi += w * dt;
    const bool bumper = within(t, c.bumper_at_s(), c.bumper_for_s());
    if (bumper != bumper_was) rt::log_warn(c.instance(), bumper ? "bumper pressed" : "bumper released");
    bumper_was = bumper;
    if (pty) {
      kb::BasicSensorData s;
      s.timestamp_ms = static_cast<std::uint16_t>(static_cast<std::int64_t>(t * 1000) & 0xffff);
      s.bumper = bumper ? kb::kBumperCentral : 0;
      const auto wrap = [&](double ticks) {
        const double n = c.encoder_noise_ticks() > 0 ? ticks + c.encoder_noise_ticks() * noise(rng) : ticks;
        return static_cast<std::uint16_t>(static_cast<std::int64_t>(std::llround(n)) & 0xffff);
      };
      s.left_encoder = wrap(ticks_l);
      s.right_encoder = wrap(ticks_r);
      s.battery = 160;
      const auto heading = static_cast<std::int16_t>(std::lround(std::remainder(phi, 2 * M_PI) * 18000.0 / M_PI));
      const std::size_t n = kb::encode_feedback(s, heading, out, sizeof out, u(rng) < c.checksum_error_rate());
      if (pty->write(out, n)) ++frames;
    }
    if (health.due(wake)) {
      char line[160];
      std::snprintf(line, sizeof line, "pose x %.4f y %.4f phi %.4f, speed %d mm/s radius %d mm%s", x, y, phi, cmd.speed_mm_s,
                    cmd.radius_mm, plugged ? "" : ", unplugged");
      health.maybe_publish(wake, loop, commands, refused, "active", line);
    }
    loop.end_cycle(rt::mono_ns());
  }
  if (pty) remove_own_link(c.link(), pty->slave_path());
  return 0;
}

}  // namespace
}  // namespace duet::emulators

int main(int argc, char** argv) {
  return duet::emulators::emulator_main(argc, argv, "duet_kobuki_emulator", "a Kobuki base on a pseudo-terminal", duet::emulators::run);
}
