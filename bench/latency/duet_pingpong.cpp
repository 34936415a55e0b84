// SPDX-License-Identifier: Apache-2.0
#include <thread>

#include "duet/mw/participant.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "pingpong.hpp"
#include "sample.hpp"

namespace duet::bench {
namespace {

mw::KinematicState make_state() {
  mw::KinematicState s;
  s.header.frame_id = "world";
  s.subsystem = "arm_left";
  s.jacobian.assign(8 * kJoints, 0.25);
  s.q.assign(kJoints, 0.1);
  s.qdot.assign(kJoints, 0.0);
  for (int i = 0; i < kJoints; ++i) s.joint_names.push_back("a" + std::to_string(i + 1));
  s.lower_limits.assign(kJoints, -2.9);
  s.upper_limits.assign(kJoints, 2.9);
  s.velocity_limits.assign(kJoints, 1.9);
  return s;
}

std::unique_ptr<mw::Participant> participant(const std::string& backend, int domain) {
  mw::ParticipantOptions o;
  o.domain = domain;
  o.backend = mw::parse_backend(backend);
  o.interface = "lo";
  o.shared_memory = use_shared_memory();
  return mw::Participant::create(o);
}

}  // namespace

PingResult duet_ping(const std::string& backend, const PingOptions& o) {
  auto p = participant(backend, o.domain);
  const mw::Qos q = mw::command_qos();
  mw::Publisher<mw::KinematicState> ping(*p, "duet/bench/ping", q);
  mw::Subscriber<mw::KinematicState> pong(*p, "duet/bench/pong", q);
  while (ping.status().matched_readers < 1 || pong.status().matched_writers < 1)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  mw::KinematicState out = make_state(), in;
  PingResult r;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < o.warmup + o.count; ++i) {
    next += std::chrono::microseconds(o.period_us);
    std::this_thread::sleep_until(next);
    const bool measured = i >= o.warmup;
    duet::testing::AllocationScope scope;
    out.header.seq = static_cast<std::uint64_t>(i);
    const std::int64_t t0 = now_ns();
    out.header.stamp_ns = t0;
    ping.publish(out);
    bool got = false;
    while (!got && pong.wait_for_data(100000000)) {
      while (pong.take(in)) got = got || in.header.seq == static_cast<std::uint64_t>(i);
    }
    const std::int64_t t1 = now_ns();
    if (!measured) continue;
    r.ping_allocations += scope.allocations();
    if (got) r.rtt_us.push_back(static_cast<double>(t1 - t0) / 1e3);
    else ++r.timeouts;
  }
  return r;
}

void duet_pong(const std::string& backend, int domain, const std::atomic<bool>& stop) {
  auto p = participant(backend, domain);
  const mw::Qos q = mw::command_qos();
  mw::Subscriber<mw::KinematicState> ping(*p, "duet/bench/ping", q);
  mw::Publisher<mw::KinematicState> pong(*p, "duet/bench/pong", q);
  mw::KinematicState s;
  while (!stop) {
    if (!ping.wait_for_data(100000000)) continue;
    while (ping.take(s)) pong.publish(s);
  }
}

}  // namespace duet::bench
