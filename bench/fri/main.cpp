// SPDX-License-Identifier: Apache-2.0
// duet bench fri [--seconds S] [--rate HZ]: the fri arm driver's answer latency on loopback at the KRC's rate.
// This process plays the KRC: every period (clock_nanosleep, absolute) it sends a 916-byte measurement to the
// driver's port and waits for the 376-byte answer. Reported, side by side in the same run:
//   driver    datagram in → datagram out inside the driver (its receive thread's own timestamps)
//   round     the KRC's view: measurement sent → answer received (adds loopback both ways)
//   echo      the floor of this machine: the same round trip against a bare UDP echo thread
// p50/p99/max in µs, and the answers that missed the period. Prints one JSON line at the end.
#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "drivers/fri/fri_arm_driver.hpp"
#include "duet/dev/fri.hpp"
#include "duet/dev/udp_socket.hpp"
#include "duet/kin/robot_description.hpp"

#include "../common/stats.hpp"

namespace {

namespace fri = duet::dev::fri;
using duet::dev::Endpoint;
using duet::dev::UdpSocket;

std::int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

using duet::bench::Stats;
using duet::bench::stats;

/// Round trips at `rate` for `seconds` against `to`; µs each; `late` counts answers that missed the period.
std::vector<double> krc_rounds(UdpSocket& krc, const Endpoint& to, double rate, double seconds, std::size_t& late) {
  fri::MsrData m;
  m.head = {0, 0, static_cast<std::uint16_t>(fri::kMsrSize), fri::kMsrId};
  m.intf.state = static_cast<std::uint16_t>(fri::State::kMon);
  m.intf.quality = static_cast<std::uint16_t>(fri::Quality::kPerfect);
  m.intf.desired_msr_sample_time = m.intf.desired_cmd_sample_time = static_cast<float>(1.0 / rate);
  m.robot.power = 0x7f;
  std::uint8_t out[fri::kMsrSize], in[2048];
  const auto period = static_cast<std::int64_t>(1e9 / rate);
  std::vector<double> rtt;
  std::int64_t next = now_ns() + period;
  const std::int64_t end = next + static_cast<std::int64_t>(seconds * 1e9);
  late = 0;
  while (next < end) {
    timespec ts{static_cast<time_t>(next / 1000000000), static_cast<long>(next % 1000000000)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    ++m.head.send_seq;
    fri::encode(m, out);
    const std::int64_t t0 = now_ns();
    krc.send(out, sizeof out, to);
    const long n = krc.receive_until(in, sizeof in, next + period);
    const std::int64_t t1 = now_ns();
    if (n > 0) rtt.push_back(static_cast<double>(t1 - t0) * 1e-3);
    if (n <= 0 || t1 - t0 > period) ++late;  // no answer within the sample time: the KRC counts a miss
    next += period;
  }
  return rtt;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10, rate = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (a == "--rate") rate = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: duet_bench_fri [--seconds S] [--rate HZ]\n");
      return 2;
    }
  }
  if (!(seconds > 0 && seconds <= 3600 && rate >= 10 && rate <= 10000)) {
    std::fprintf(stderr, "duet_bench_fri: --seconds 0..3600, --rate 10..10000\n");
    return 2;
  }
  const char* src = std::getenv("DUET_SOURCE_DIR");
  const std::string root = src ? src : DUET_SOURCE_DIR_FALLBACK;
  const duet::kin::SerialChain chain = duet::kin::load_robot(root + "/config/robots/kuka_lwr4.yaml");
  duet::config::FriSettings s;
  s.set_port(0);
  s.set_bind("127.0.0.1");
  s.set_timeout_s(1.0);
  duet::components::FriArmDriver driver(s, rate);
  driver.configure(chain, duet::VectorXq::Zero(7));
  UdpSocket krc(Endpoint::parse("127.0.0.1", 0, "krc"));
  std::size_t late_driver = 0, late_echo = 0;
  const std::vector<double> round = krc_rounds(krc, Endpoint::parse("127.0.0.1", driver.port(), "driver"), rate, seconds, late_driver);
  const Stats inside = stats(driver.answer_latencies_us()), rt = stats(round);

  // The peer: a bare echo on a thread, the same socket API, nothing else.
  UdpSocket echo(Endpoint::parse("127.0.0.1", 0, "echo"));
  std::atomic<bool> run{true};
  std::thread t([&] {
    std::uint8_t b[2048];
    Endpoint from;
    while (run) {
      const long n = echo.receive(b, sizeof b, 50, &from);
      if (n > 0) echo.send(b, static_cast<std::size_t>(std::min<long>(n, static_cast<long>(fri::kCmdSize))), from);
    }
  });
  const Stats floor = stats(krc_rounds(krc, echo.local(), rate, seconds, late_echo));
  run = false;
  t.join();

  std::printf("FRI answer latency on loopback, %.0f Hz for %.0f s (%zu measurements)\n", rate, seconds, rt.n);
  std::printf("  %-34s %9s %9s %9s %8s\n", "", "p50 us", "p99 us", "max us", "late");
  std::printf("  %-34s %9.1f %9.1f %9.1f %8s\n", "driver: datagram in -> out", inside.p50, inside.p99, inside.max, "");
  std::printf("  %-34s %9.1f %9.1f %9.1f %8zu\n", "KRC round trip (driver)", rt.p50, rt.p99, rt.max, late_driver);
  std::printf("  %-34s %9.1f %9.1f %9.1f %8zu\n", "KRC round trip (bare UDP echo)", floor.p50, floor.p99, floor.max, late_echo);
  std::printf("{\"rate_hz\": %.0f, \"seconds\": %.0f, \"driver_p50_us\": %.1f, \"driver_p99_us\": %.1f, \"driver_max_us\": %.1f, "
              "\"round_p50_us\": %.1f, \"round_p99_us\": %.1f, \"round_max_us\": %.1f, \"late\": %zu, \"echo_p50_us\": %.1f, "
              "\"echo_p99_us\": %.1f, \"echo_max_us\": %.1f}\n",
              rate, seconds, inside.p50, inside.p99, inside.max, rt.p50, rt.p99, rt.max, late_driver, floor.p50, floor.p99, floor.max);
  return 0;
}
