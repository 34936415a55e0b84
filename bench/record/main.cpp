// SPDX-License-Identifier: Apache-2.0
// duet bench record — a synthetic publisher (this process, Cyclone DDS with write batching by default: Fast DDS
// 2.9's reliable writer slows down with its history depth and would be what is measured) → `duet record` (a
// child process) on loopback, per recorder
// backend and message size: sustained messages/s and MB/s written, and samples lost (from Header.seq in the
// file). Then `duet replay` of a 1 kHz recording at rate 1: its timing error p50/p99.
//   duet_bench_record [--seconds S] [--rates 50000,100000,200000,300000] [--backend fastdds|cyclonedds|both]
//                     [--domain-base D] [--out DIR]
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "duet/bag/mcap_reader.hpp"
#include "duet/bag/channel_info.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/process.hpp"

namespace {

using namespace duet;
using Clock = std::chrono::steady_clock;
int g_depth = 100000;  // publisher history (--depth)
std::string g_interface = "lo";
mw::Backend g_publisher = mw::Backend::kCycloneDds;
bool g_batch = true;  // Cyclone write batching in the synthetic publisher (off for the replay-timing source)  // --publisher-backend: the synthetic publisher's vendor  // --interface ("any" = the vendor's default transports, e.g. Fast DDS shared memory)

std::string duet_binary() {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  for (const auto& p : {self / "duet", self / ".." / "tools" / "duet" / "duet"})
    if (std::filesystem::exists(p)) return p.string();
  return DUET_BINARY_DIR_FALLBACK "/tools/duet/duet";
}

struct Result {
  double sent_per_s{0}, written_per_s{0}, mb_per_s{0};
  std::uint64_t sent{0}, recorded{0}, lost{0};
  std::size_t size{0};
};

mw::JointVelocityCommand small_msg(std::uint64_t seq) {
  mw::JointVelocityCommand c;
  c.header.stamp_ns = 1;
  c.header.frame_id = "base";
  c.header.seq = seq;
  c.target = "arm_left";
  c.qdot.assign(7, 0.125);
  c.valid_until_ns = 2;
  return c;
}
mw::KinematicState state_msg(std::uint64_t seq) {
  mw::KinematicState s;
  s.header.frame_id = "torso";
  s.header.seq = seq;
  s.subsystem = "arm_left";
  s.jacobian.assign(8 * 7, 0.5);
  s.q.assign(7, 0.1);
  s.qdot.assign(7, 0.0);
  s.joint_names = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  return s;
}

template <typename T>
Result run(mw::Backend backend, int domain, double rate, double seconds, const std::string& file, T (*make)(std::uint64_t)) {
  Result r;
  r.size = mw::cdr_size(make(1));
  std::filesystem::remove(file);
  std::vector<std::string> argv = {duet_binary(), "record", "-a", "-o", file, "--backend", mw::backend_name(backend), "--domain",
                                   std::to_string(domain), "--status-period", "0.25"};
  if (g_interface != "any") argv.insert(argv.end(), {"--interface", g_interface});
  testing::ChildProcess rec(argv);
  mw::ParticipantOptions po;
  po.backend = g_publisher;
  po.domain = domain;
  po.interface = g_interface == "any" ? "" : g_interface;
  po.socket_buffer_bytes = 4u << 20;
  po.write_batch = g_batch;  // Cyclone: several samples per datagram (the synthetic publisher must outpace the recorder)
  auto p = mw::Participant::create(po);
  // Reliable, with a history deep enough (0.5 s at 200k/s) that a datagram dropped by a full socket buffer can
  // still be repaired: loss then means the recorder did not keep up.
  mw::Qos q = mw::command_qos();
  q.depth = g_depth;
  mw::Publisher<T> pub(*p, "duet/bench/record", q);
  if (!rec.wait_for_output("record: matched duet/bench/record", 30)) {
    std::fprintf(stderr, "recorder did not match:\n%s\n", rec.output().c_str());
    return r;
  }
  // Both sides must know each other (discovery is not symmetric in time) before the first sample.
  const auto match_end = Clock::now() + std::chrono::seconds(10);
  while (pub.status().matched_readers < 1 && Clock::now() < match_end) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // Publish in 1 ms ticks: rate/1000 messages per tick, paced on absolute deadlines.
  const auto per_tick = static_cast<std::uint64_t>(rate / 1000.0);
  const auto t0 = Clock::now();
  auto next = t0;
  std::uint64_t seq = 0;
  T m = make(0);
  while (Clock::now() - t0 < std::chrono::duration<double>(seconds)) {
    for (std::uint64_t k = 0; k < per_tick; ++k) {
      m.header.seq = ++seq;
      pub.publish(m);
    }
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
  pub.flush();
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  r.sent = seq;
  r.sent_per_s = static_cast<double>(seq) / elapsed;
  // Reliable: let the last samples be acknowledged (the recorder's status reaches the count) before stopping it.
  rec.wait_for_output("duet/bench/record " + std::to_string(seq) + " msgs", 10);
  rec.send_signal(SIGINT);
  rec.wait(60);
  std::set<std::uint64_t> seen;
  std::uint64_t first = UINT64_MAX, last = 0, bytes = 0;
  bag::scan_mcap(file, {nullptr, nullptr, [&](const bag::Message& msg) {
                          std::uint64_t s = 0;
                          if (bag::header_seq(msg.data, msg.size, s)) seen.insert(s);
                          first = std::min(first, msg.log_time);
                          last = std::max(last, msg.log_time);
                          bytes += msg.size;
                          return true;
                        }});
  r.recorded = seen.size();
  if (std::getenv("DUET_BENCH_DEBUG")) {
    std::uint64_t prev = 0;
    for (std::uint64_t x : seen) {
      if (x != prev + 1) std::fprintf(stderr, "missing %llu..%llu\n", (unsigned long long)(prev + 1), (unsigned long long)(x - 1));
      prev = x;
    }
    if (prev != seq) std::fprintf(stderr, "missing tail %llu..%llu\n", (unsigned long long)(prev + 1), (unsigned long long)seq);
  }
  r.lost = r.sent - std::min<std::uint64_t>(r.sent, r.recorded);
  const double span = last > first ? static_cast<double>(last - first) * 1e-9 : elapsed;
  r.written_per_s = static_cast<double>(r.recorded) / span;
  r.mb_per_s = static_cast<double>(bytes) / span / 1e6;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3;
  std::vector<double> rates = {50000, 100000, 200000, 300000};
  std::vector<mw::Backend> backends = {mw::Backend::kCycloneDds, mw::Backend::kFastDds};
  int domain = 226;
  std::string out = "/tmp/duet_bench_record";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--seconds") seconds = std::stod(v);
    else if (k == "--rates") {
      rates.clear();
      std::stringstream ss(v);
      for (std::string x; std::getline(ss, x, ',');) rates.push_back(std::stod(x));
    } else if (k == "--backend") {
      if (v != "both") backends = {mw::parse_backend(v)};
    } else if (k == "--domain-base") domain = std::stoi(v);
    else if (k == "--out") out = v;
    else if (k == "--depth") g_depth = std::stoi(v);
    else if (k == "--interface") g_interface = v;
    else if (k == "--publisher-backend") g_publisher = mw::parse_backend(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  std::printf("synthetic publisher (%s, reliable keep-last %d, 1 ms bursts) -> duet record (child process), loopback, %.0f s per run\n",
              mw::backend_name(g_publisher), g_depth, seconds);
  std::printf("recorder   %-11s %-6s %9s %12s %12s %9s %10s %8s\n", "backend", "size", "target/s", "sent/s", "recorded/s", "MB/s", "recorded", "lost");
  for (const mw::Backend b : backends) {
    for (const bool small : {true, false}) {
      for (const double rate : rates) {
        const std::string file = out + "/bench.mcap";
        const Result r = small ? run(b, domain, rate, seconds, file, small_msg) : run(b, domain, rate, seconds, file, state_msg);
        std::printf("recorder   %-11s %4zu B %9.0f %12.0f %12.0f %9.1f %10llu %8llu\n", mw::backend_name(b), r.size, rate, r.sent_per_s,
                    r.written_per_s, r.mb_per_s, static_cast<unsigned long long>(r.recorded), static_cast<unsigned long long>(r.lost));
        std::fflush(stdout);
      }
    }
  }
  // Replay timing at rate 1: a 1 kHz state recording, replayed with nobody listening (publish time against the
  // schedule is what is measured).
  {
    const std::string file = out + "/replay_source.mcap";
    g_batch = false;  // batching would bunch the 1 kHz samples into bursts, and the recording would keep them
    // Another domain: Cyclone DDS fixes a domain's configuration (batching) when a process first creates it.
    const Result r = run(backends.front(), domain + 1, 1000, seconds, file, state_msg);
    const auto rep = testing::run_process({duet_binary(), "replay", file, "--backend", mw::backend_name(backends.front()),
                                           "--domain", std::to_string(domain + 1), "--interface", "lo", "--wait-for-readers", "0",
                                           "--no-keys"},
                                          "", 120);
    std::printf("\nreplay of %llu messages at 1 kHz, rate 1 (%s): %s", static_cast<unsigned long long>(r.recorded),
                mw::backend_name(backends.front()), rep.out.c_str());
  }
  return 0;
}
