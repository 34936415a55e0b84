// SPDX-License-Identifier: Apache-2.0
// duet_mw_peer — one side of a conformance or latency test, in its own process.
//   pub  --backend B --domain D --topic T --type TYPE --count N [--period-us P] [--qos reliable|best_effort|state]
//   sub  --backend B --domain D --topic T --type TYPE --count N [--timeout-s S] [--qos ...] [--expect deadline|liveliness]
// pub waits until matched, prints MATCHED, publishes canonical samples 1..N, prints SENT, then stays alive until
// SIGTERM (so reliable repair and liveliness go on). sub checks every sample bit-exactly against the canonical
// one for its sequence number and exits 0 when N good samples arrived (and the expected event fired).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>

#include "canonical_samples.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"

namespace {

using namespace duet::mw;
std::atomic<bool> g_stop{false};
std::atomic<bool> g_go{false};

struct Args {
  std::string role, backend = "cyclonedds", topic = "duet/test/state", type = "KinematicState", qos = "reliable",
              expect, interface = "lo";
  int domain = 0, count = 10, period_us = 1000;
  double timeout_s = 30;
  bool start_on_signal = false;  // pub: after MATCHED, publish only on SIGUSR1 (both sides matched)
};

Args parse(int argc, char** argv) {
  Args a;
  a.role = argc > 1 ? argv[1] : "";
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--backend") a.backend = v;
    else if (k == "--domain") a.domain = std::stoi(v);
    else if (k == "--topic") a.topic = v;
    else if (k == "--type") a.type = v;
    else if (k == "--count") a.count = std::stoi(v);
    else if (k == "--period-us") a.period_us = std::stoi(v);
    else if (k == "--qos") a.qos = v;
    else if (k == "--expect") a.expect = v;
    else if (k == "--timeout-s") a.timeout_s = std::stod(v);
    else if (k == "--interface") a.interface = v == "any" ? "" : v;
    else if (k == "--start-on-signal") a.start_on_signal = v == "1";
    else throw duet::ConfigError("unknown option " + k);
  }
  return a;
}

Qos qos_of(const Args& a) {
  if (a.qos == "state") return state_qos(static_cast<std::int64_t>(a.period_us) * 1000);
  Qos q = command_qos();
  q.depth = 100;  // the conformance stream keeps every sample
  if (a.qos == "best_effort") q.reliability = Reliability::kBestEffort;
  return q;
}

template <typename T>
int run(const Args& a, Participant& p, T (*make)(std::uint64_t)) {
  const Qos q = qos_of(a);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
  if (a.role == "pub") {
    Publisher<T> pub(p, a.topic, q);
    while (pub.status().matched_readers < 1) {
      if (g_stop || std::chrono::steady_clock::now() > deadline) return 2;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // polling a status: no event API for it here
    }
    std::printf("MATCHED\n");
    std::fflush(stdout);
    // A writer can see the match before the reader does (DDS discovery is not symmetric in time); samples
    // written in between are not delivered to a volatile reader. The test starts us once both report it.
    while (a.start_on_signal && !g_go) {
      if (g_stop || std::chrono::steady_clock::now() > deadline) return 2;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    auto next = std::chrono::steady_clock::now();
    for (int i = 1; i <= a.count && !g_stop; ++i) {
      const T s = make(static_cast<std::uint64_t>(i));
      if (!pub.publish(s)) std::printf("WRITE-FAILED %d\n", i);
      next += std::chrono::microseconds(a.period_us);
      std::this_thread::sleep_until(next);  // the publishing rate itself, not synchronisation
    }
    std::printf("SENT %d\n", a.count);
    std::fflush(stdout);
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return 0;
  }
  Subscriber<T> sub(p, a.topic, q);
  T got;
  int good = 0, bad = 0;
  std::map<std::uint64_t, bool> seen;
  while (sub.status().matched_writers < 1) {
    if (std::chrono::steady_clock::now() > deadline) return 5;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // polling a status
  }
  std::printf("SUB-MATCHED\n");
  std::fflush(stdout);
  while (good < a.count) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::printf("TIMEOUT good=%d bad=%d\n", good, bad);
      return 1;
    }
    if (!sub.wait_for_data(100000000)) continue;
    while (sub.take(got)) {
      const std::uint64_t seq = got.header.seq;
      const std::string want = dump(make(seq)), have = dump(got);
      if (want == have && !seen[seq]) {
        ++good;
        seen[seq] = true;
      } else {
        ++bad;
        std::printf("MISMATCH seq=%llu\n  want %s\n  have %s\n", static_cast<unsigned long long>(seq), want.substr(0, 400).c_str(),
                    have.substr(0, 400).c_str());
      }
    }
    if (bad) return 1;
  }
  std::printf("RECEIVED %d bit-exact\n", good);
  std::fflush(stdout);
  if (a.expect == "deadline") {
    while (sub.status().deadline_missed == 0) {
      if (std::chrono::steady_clock::now() > deadline) return 3;
      sub.wait_for_data(10000000);
      while (sub.take(got)) {}
    }
    std::printf("DEADLINE-MISSED %llu\n", static_cast<unsigned long long>(sub.status().deadline_missed));
  } else if (a.expect == "liveliness") {
    std::printf("READY alive=%d\n", sub.status().alive_writers);
    std::fflush(stdout);
    while (sub.status().liveliness_lost == 0) {
      if (std::chrono::steady_clock::now() > deadline) return 4;
      sub.wait_for_data(10000000);
      while (sub.take(got)) {}
    }
    std::printf("LIVELINESS-LOST %llu alive=%d\n", static_cast<unsigned long long>(sub.status().liveliness_lost),
                sub.status().alive_writers);
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGTERM, [](int) { g_stop = true; });
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGUSR1, [](int) { g_go = true; });
  try {
    const Args a = parse(argc, argv);
    if (a.role != "pub" && a.role != "sub") {
      std::fprintf(stderr, "usage: duet_mw_peer pub|sub [options]\n");
      return 2;
    }
    ParticipantOptions o;
    o.domain = a.domain;
    o.backend = parse_backend(a.backend);
    o.interface = a.interface;
    auto p = Participant::create(o);
    namespace t = duet::mw::test;
    if (a.type == "KinematicState") return run<KinematicState>(a, *p, &t::kinematic_state);
    if (a.type == "JointVelocityCommand") return run<JointVelocityCommand>(a, *p, &t::joint_velocity_command);
    if (a.type == "BaseOdometry") return run<BaseOdometry>(a, *p, &t::base_odometry);
    if (a.type == "HumanState") return run<HumanState>(a, *p, &t::human_state);
    if (a.type == "FesCommand") return run<FesCommand>(a, *p, &t::fes_command);
    if (a.type == "TaskStatus") return run<TaskStatus>(a, *p, &t::task_status);
    if (a.type == "ComponentHealth") return run<ComponentHealth>(a, *p, &t::component_health);
    if (a.type == "Wrench") return run<Wrench>(a, *p, &t::wrench);
    if (a.type == "TaskEvent") return run<TaskEvent>(a, *p, &t::task_event);
    std::fprintf(stderr, "unknown type %s\n", a.type.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet_mw_peer: %s\n", e.what());
    return 2;
  }
}
