// SPDX-License-Identifier: Apache-2.0
// duet_secure_probe BACKEND DOMAIN ENCLAVE|- — an independent participant for secure_test: reads an arm's state and
// commands it (full-speed, valid commands) until SIGTERM, then prints what it achieved on one line:
//   probe samples=N matched=M endpoints=K refused=<why the vendor refused an endpoint, or nothing>
// and on a second line every remote endpoint it ever discovered (so a test can say which one a probe missed):
//   probe seen=<topic>/<W|R>@<participant GUID prefix>,...
// ENCLAVE "-" = no identity at all. Exit 0 after printing.
//
// It prints "probe heard the arm" at its first sample of the arm's state (the test starts the intruders after the
// read-only probe has printed it).
//
// Fast DDS 2.9.1 with DDS-Security now and then leaves one pair of participants unmatched for good (docs/security.md;
// the planner and `duet launch` recover by building their participant again). A probe that may read the arm's state
// does the same: when it has discovered endpoints of the deployment (it was admitted to the domain) but no writer of
// the arm's state 2 s later — the test starts the probes once the arms are up — it builds its participant again (at
// most 3 times) and says so on the result line (rewired=N), so the test reports how often the vendor lost a pair.
// (It waited for the planner's status writer first, and a CI run showed that too late: the probe saw that writer 8 s
// after it started, rebuilt 1 s later, and the task ended before the new participant had finished its handshakes.)
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <set>
#include <string>
#include <thread>

#include <unistd.h>

#include "duet/mw/participant.hpp"

namespace {
std::atomic<bool> g_stop{false};
// One write(2) per line: a vendor's logging thread (DUET_FASTDDS_LOG) writes to the same stdout and must not split it.
void print_line(std::string line) {
  std::cout.flush();
  line += '\n';
  for (std::size_t done = 0; done < line.size();) {
    const ssize_t n = ::write(1, line.data() + done, line.size() - done);
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}
}

namespace mw = duet::mw;

// One participant and the probe's two endpoints on it; a refused endpoint stays empty and says why in `refused`.
struct Wiring {
  std::unique_ptr<mw::Participant> p;
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  std::string refused;
};

Wiring wire(const mw::ParticipantOptions& o) {
  Wiring w;
  w.p = mw::Participant::create(o);
  try {
    w.state = std::make_unique<mw::Subscriber<mw::KinematicState>>(
        *w.p, "duet/assist/arm_left/state", mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0});
  } catch (const mw::MiddlewareError& e) {
    w.refused += std::string(" reader: ") + e.what();
  }
  try {
    w.command = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*w.p, "duet/assist/arm_left/command", mw::command_qos());
  } catch (const mw::MiddlewareError& e) {
    w.refused += std::string(" writer: ") + e.what();
  }
  return w;
}

constexpr auto kPairLost = std::chrono::seconds(2);  // the deployment's endpoints seen, the arm's state writer not, this long
constexpr int kMaxRewires = 3;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: duet_secure_probe BACKEND DOMAIN ENCLAVE|-\n";
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  mw::ParticipantOptions o;
  o.backend = mw::parse_backend(argv[1]);
  o.domain = std::atoi(argv[2]);
  o.interface = "lo";
  if (std::string(argv[3]) != "-") o.security_enclave = argv[3];
  Wiring w;
  try {
    w = wire(o);
  } catch (const mw::MiddlewareError& e) {  // a vendor may refuse the participant itself (permissions for another domain)
    std::cout << "probe ready" << std::endl;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    print_line("probe samples=0 matched=0 endpoints=0 refused= participant: " + std::string(e.what()));
    return 0;
  }
  std::cout << "probe ready" << std::endl;
  const std::string refused = w.refused;  // the first wiring's verdicts (a rebuilt one is refused alike)
  long samples = 0;
  int matched = 0, rewires = 0;
  std::size_t endpoints = 0;
  std::set<std::string> seen;
  mw::KinematicState s;
  mw::JointVelocityCommand c;
  c.target = "arm_left";
  c.qdot = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  std::chrono::steady_clock::time_point admitted{};  // when this participant first discovered the deployment; epoch = not yet
  bool arm_heard = false;  // by this participant: after that, the arm going away at the end is no stall
  bool said_heard = false;
  while (!g_stop) {
    if (w.state)
      while (w.state->take(s)) ++samples;
    if (samples > 0 && !said_heard) {
      print_line("probe heard the arm");
      said_heard = true;
    }
    if (w.command) {
      c.header.seq++;
      c.valid_until_ns = std::chrono::system_clock::now().time_since_epoch().count() + 10'000'000'000LL;
      w.command->publish(c);
      matched = std::max(matched, w.command->status().matched_readers);
    }
    // The deployment's endpoints, as this participant discovered them (its own two are local and not counted).
    std::size_t n = 0;
    bool arm_state_writer = false;
    for (const auto& e : w.p->endpoints()) {
      if (e.topic.rfind("duet/", 0) != 0) continue;
      seen.insert(e.topic + (e.is_writer ? "/W@" : "/R@") + e.guid.substr(0, e.guid.find('|')));
      if (e.topic != "duet/assist/arm_left/state" && e.topic != "duet/assist/arm_left/command") ++n;
      arm_state_writer |= e.is_writer && e.topic == "duet/assist/arm_left/state";
    }
    endpoints = std::max(endpoints, n);
    arm_heard |= arm_state_writer;
    if (n > 0 && admitted == std::chrono::steady_clock::time_point{}) admitted = std::chrono::steady_clock::now();
    if (w.state && admitted != std::chrono::steady_clock::time_point{} && !arm_heard && rewires < kMaxRewires &&
        std::chrono::steady_clock::now() - admitted > kPairLost) {
      std::string stalled;
      for (const std::string& h : w.p->unfinished_handshakes(1'000'000'000)) stalled += (stalled.empty() ? "" : "; ") + h;
      print_line("probe rebuilds its participant; handshakes not finished: " + (stalled.empty() ? std::string("none") : stalled));
      w.command.reset();  // endpoints before their participant; then a new participant, new handshakes
      w.state.reset();
      w.p.reset();
      try {
        w = wire(o);
      } catch (const mw::MiddlewareError& e) {
        print_line("probe failed to build its participant again: " + std::string(e.what()));
        return 1;
      }
      ++rewires;
      admitted = {};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a 100 Hz attacker's pace, not synchronisation
  }
  print_line("probe samples=" + std::to_string(samples) + " matched=" + std::to_string(matched) +
             " endpoints=" + std::to_string(endpoints) + " rewired=" + std::to_string(rewires) + " refused=" + refused);
  std::string list;
  for (const auto& e : seen) list += (list.empty() ? "" : ",") + e;
  print_line("probe seen=" + list);
  return 0;
}
