// SPDX-License-Identifier: Apache-2.0
// duet_secure_probe BACKEND DOMAIN ENCLAVE|- — an independent participant for secure_test: reads an arm's state and
// commands it (full-speed, valid commands) until SIGTERM, then prints what it achieved on one line:
//   probe samples=N matched=M endpoints=K refused=<why the vendor refused an endpoint, or nothing>
// and on a second line every remote endpoint it ever discovered (so a test can say which one a probe missed):
//   probe seen=<topic>/<W|R>@<participant GUID prefix>,...
// ENCLAVE "-" = no identity at all. Exit 0 after printing.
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

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: duet_secure_probe BACKEND DOMAIN ENCLAVE|-\n";
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  namespace mw = duet::mw;
  mw::ParticipantOptions o;
  o.backend = mw::parse_backend(argv[1]);
  o.domain = std::atoi(argv[2]);
  o.interface = "lo";
  if (std::string(argv[3]) != "-") o.security_enclave = argv[3];
  std::string refused;
  std::unique_ptr<mw::Participant> p;
  try {
    p = mw::Participant::create(o);
  } catch (const mw::MiddlewareError& e) {  // a vendor may refuse the participant itself (permissions for another domain)
    std::cout << "probe ready" << std::endl;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    print_line("probe samples=0 matched=0 endpoints=0 refused= participant: " + std::string(e.what()));
    return 0;
  }
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  try {
    state = std::make_unique<mw::Subscriber<mw::KinematicState>>(
        *p, "duet/assist/arm_left/state", mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0});
  } catch (const mw::MiddlewareError& e) {
    refused += std::string(" reader: ") + e.what();
  }
  try {
    command = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*p, "duet/assist/arm_left/command", mw::command_qos());
  } catch (const mw::MiddlewareError& e) {
    refused += std::string(" writer: ") + e.what();
  }
  std::cout << "probe ready" << std::endl;
  long samples = 0;
  int matched = 0;
  std::size_t endpoints = 0;
  std::set<std::string> seen;
  mw::KinematicState s;
  mw::JointVelocityCommand c;
  c.target = "arm_left";
  c.qdot = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  while (!g_stop) {
    if (state)
      while (state->take(s)) ++samples;
    if (command) {
      c.header.seq++;
      c.valid_until_ns = std::chrono::system_clock::now().time_since_epoch().count() + 10'000'000'000LL;
      command->publish(c);
      matched = std::max(matched, command->status().matched_readers);
    }
    // The deployment's endpoints, as this participant discovered them (its own two are local and not counted).
    std::size_t n = 0;
    for (const auto& e : p->endpoints()) {
      if (e.topic.rfind("duet/", 0) != 0) continue;
      seen.insert(e.topic + (e.is_writer ? "/W@" : "/R@") + e.guid.substr(0, e.guid.find('|')));
      if (e.topic != "duet/assist/arm_left/state" && e.topic != "duet/assist/arm_left/command") ++n;
    }
    endpoints = std::max(endpoints, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a 100 Hz attacker's pace, not synchronisation
  }
  print_line("probe samples=" + std::to_string(samples) + " matched=" + std::to_string(matched) +
             " endpoints=" + std::to_string(endpoints) + " refused=" + refused);
  std::string list;
  for (const auto& e : seen) list += (list.empty() ? "" : ",") + e;
  print_line("probe seen=" + list);
  return 0;
}
