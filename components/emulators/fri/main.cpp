// SPDX-License-Identifier: Apache-2.0
// duet_fri_emulator CONFIG.yaml — the KRC side of KUKA FRI 1.0 (FriKrc) on a UDP socket: a measurement every
// sample time to the remote, its answers taken until the next one is due; knobs for loss, delay, duplication and
// drive power loss (config/emulators/*.yaml, proto/duet/config/emulators.proto). Health on DDS like a component.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "duet/cfg/file_paths.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/emulators.pb.h"
#include "duet/dev/udp_socket.hpp"
#include "duet/error.hpp"
#include "emulator_main.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/realtime.hpp"
#include "duet/mw/topics.hpp"
#include "fri_krc.hpp"

namespace duet::emulators {
namespace {

namespace fri = dev::fri;

config::FriEmulatorConfig load(const std::string& path) {
  config::FriEmulatorConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("krc");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing");
  DUET_THROW_UNLESS(ConfigError, !c.robot().empty(), path, ": robot: missing (the LWR 4's robot file)");
  if (c.remote().empty()) c.set_remote("127.0.0.1:49938");
  if (c.bind().empty()) c.set_bind("127.0.0.1");
  if (c.sample_time_s() == 0) c.set_sample_time_s(0.001);
  DUET_THROW_UNLESS(ConfigError, c.sample_time_s() >= 0.001 && c.sample_time_s() <= 0.01, path, ": sample_time_s: ",
                    c.sample_time_s(), ", expected 0.001..0.01 s");
  if (c.servo_time_constant_s() == 0) c.set_servo_time_constant_s(0.004);
  DUET_THROW_UNLESS(ConfigError, c.servo_time_constant_s() > 0 && c.servo_time_constant_s() <= 1, path,
                    ": servo_time_constant_s: ", c.servo_time_constant_s(), ", expected 0 < tau <= 1 s");
  for (const auto& [name, v] : {std::pair{"loss", c.loss()}, {"duplicate", c.duplicate()}})
    DUET_THROW_UNLESS(ConfigError, v >= 0 && v <= 1, path, ": ", name, ": ", v, ", expected a probability 0..1");
  DUET_THROW_UNLESS(ConfigError, c.delay_s() >= 0 && c.delay_s() <= 0.05, path, ": delay_s: ", c.delay_s(), ", expected 0..0.05 s");
  DUET_THROW_UNLESS(ConfigError, c.port() <= 65535, path, ": port: ", c.port(), ", expected 0..65535");
  DUET_THROW_UNLESS(ConfigError, std::isfinite(c.power_off_at_s()) && std::isfinite(c.power_off_for_s()) &&
                                     c.power_off_at_s() >= 0 && c.power_off_for_s() >= 0,
                    path, ": power_off_at_s/power_off_for_s: expected >= 0 s");
  rt::check_realtime(c.realtime(), path);
  if (c.handshake_cycles() == 0) c.set_handshake_cycles(10);
  DUET_THROW_UNLESS(ConfigError, c.handshake_cycles() > 0 && c.handshake_cycles() <= 10000, path, ": handshake_cycles: ",
                    c.handshake_cycles(), ", expected 1..10000");
  return c;
}

int run(const std::string& path) {
  auto& stop = rt::install_stop_signals();
  const config::FriEmulatorConfig c = load(path);
  const kin::SerialChain chain = kin::load_robot(cfg::path_beside(path, c.robot()));
  DUET_THROW_UNLESS(ConfigError, chain.dof() == fri::kJoints, path, ": robot: ", chain.name(), " has ", chain.dof(),
                    " joints, an LWR 4 has 7");
  VectorXq q0 = VectorXq::Zero(7);
  if (c.initial_q_size()) {
    DUET_THROW_UNLESS(ConfigError, c.initial_q_size() == 7, path, ": initial_q: has ", c.initial_q_size(), " entries, expected 7");
    for (int i = 0; i < 7; ++i) q0[i] = c.initial_q(i);
  }
  const dev::Endpoint remote = dev::Endpoint::parse(c.remote(), path + ": remote");
  dev::UdpSocket socket(dev::Endpoint::parse(c.bind(), static_cast<std::uint16_t>(c.port()), path + ": bind"));
  FriKrc krc(chain, q0, c.sample_time_s(), c.servo_time_constant_s(), c.handshake_cycles());

  // Before the participant, so that the vendor's threads inherit it (as the components do).
  rt::apply_realtime_logged(c.realtime(), path, c.instance());
  auto participant = mw::Participant::create(rt::participant_options(c.dds(), path));
  rt::PeriodicLoop loop(1.0 / c.sample_time_s(), &stop);
  rt::HealthReporter health(*participant, mw::topic(c.robot_name(), c.instance(), "health"), c.instance(),
                            "emulator", 1.0 / c.sample_time_s());
  rt::log_info(c.instance(), "FRI 1.0 KRC emulator on " + socket.local().to_string() + " → remote " + remote.to_string() +
                                 ", sample time " + std::to_string(c.sample_time_s() * 1e3) + " ms");
  std::mt19937_64 rng(c.seed());
  std::uniform_real_distribution<double> u(0, 1);
  // Measurements in flight for the delay knob (a fixed ring: at 1 kHz and ≤ 50 ms, at most 51).
  struct Pending {
    std::int64_t at;
    std::uint8_t bytes[fri::kMsrSize];
  };
  static Pending pending[64];
  std::size_t head = 0, tail = 0;
  std::uint8_t buf[2048];
  const std::int64_t T = static_cast<std::int64_t>(std::llround(c.sample_time_s() * 1e9));
  const std::int64_t t0 = rt::mono_ns();
  std::int64_t next = t0;
  fri::State last_state = krc.state();
  fri::Quality last_quality = krc.quality();
  bool powered = true;
  while (!stop) {
    const std::int64_t now = rt::mono_ns();
    const double t = static_cast<double>(now - t0) * 1e-9;
    const bool power = !(c.power_off_at_s() > 0 && t >= c.power_off_at_s() &&
                         (c.power_off_for_s() == 0 || t < c.power_off_at_s() + c.power_off_for_s()));
    if (power != powered) rt::log_warn(c.instance(), power ? "drives on" : "drives OFF");
    powered = power;
    krc.set_power(power);
    loop.mark_wake(now);
    const fri::MsrData& m = krc.next_measurement(t);
    if (u(rng) >= c.loss()) {
      Pending& p = pending[head % 64];
      p.at = now + static_cast<std::int64_t>(c.delay_s() * 1e9);
      fri::encode(m, p.bytes);
      ++head;
      if (head - tail > 64) ++tail;  // cannot happen within the delay bound; keeps the ring safe regardless
    }
    if (krc.state() != last_state || krc.quality() != last_quality) {
      static const char* const states[] = {"OFF", "MON", "CMD"};
      static const char* const qualities[] = {"UNACCEPTABLE", "BAD", "OK", "PERFECT"};
      rt::log_info(c.instance(), std::string("state ") + states[static_cast<int>(krc.state())] + ", quality " +
                                     qualities[static_cast<int>(krc.quality())]);
      last_state = krc.state();
      last_quality = krc.quality();
    }
    next += T;
    if (next < now - 10 * T) next = now + T;  // far behind (the process was stopped): start again from now
    // Until the next measurement is due: send what is due, take the answers.
    for (;;) {
      const std::int64_t tn = rt::mono_ns();
      while (tail < head && pending[tail % 64].at <= tn) {
        socket.send(pending[tail % 64].bytes, fri::kMsrSize, remote);
        if (c.duplicate() > 0 && u(rng) < c.duplicate()) socket.send(pending[tail % 64].bytes, fri::kMsrSize, remote);
        ++tail;
      }
      if (tn >= next || stop) break;
      const std::int64_t wake = tail < head ? std::min(next, pending[tail % 64].at) : next;
      const long n = socket.receive_until(buf, sizeof buf, wake);
      if (n > 0)
        krc.on_datagram(buf, n > static_cast<long>(sizeof buf) ? sizeof buf + 1 : static_cast<std::size_t>(n),
                        static_cast<double>(rt::mono_ns() - t0) * 1e-9);
    }
    char line[160];
    std::snprintf(line, sizeof line, "answer rate %.1f %%, mean latency %.0f us, q0 %.4f", 100 * krc.answer_rate(),
                  krc.mean_latency_s() * 1e6, krc.q()[0]);
    if (health.due(now)) health.maybe_publish(now, loop, krc.answers(), krc.refused(), "active", line);
    loop.end_cycle(rt::mono_ns());
  }
  return 0;
}

}  // namespace
}  // namespace duet::emulators

int main(int argc, char** argv) {
  return duet::emulators::emulator_main(argc, argv, "duet_fri_emulator", "the KRC side of KUKA FRI 1.0", duet::emulators::run);
}
