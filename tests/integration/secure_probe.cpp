// SPDX-License-Identifier: Apache-2.0
// duet_secure_probe BACKEND DOMAIN ENCLAVE|- — an independent participant for secure_test: reads an arm's state and
// commands it (full-speed, valid commands) until SIGTERM, then prints what it achieved on one line:
//   probe samples=N matched=M endpoints=K refused=<why the vendor refused an endpoint, or nothing>
// ENCLAVE "-" = no identity at all. Exit 0 after printing.
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include "duet/mw/participant.hpp"

namespace {
std::atomic<bool> g_stop{false};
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
    std::cout << "probe samples=0 matched=0 endpoints=0 refused= participant: " << e.what() << std::endl;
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
    for (const auto& e : p->endpoints())
      if (e.topic.rfind("duet/", 0) == 0 && e.topic != "duet/assist/arm_left/state" && e.topic != "duet/assist/arm_left/command") ++n;
    endpoints = std::max(endpoints, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a 100 Hz attacker's pace, not synchronisation
  }
  std::cout << "probe samples=" << samples << " matched=" << matched << " endpoints=" << endpoints << " refused=" << refused
            << std::endl;
  return 0;
}
