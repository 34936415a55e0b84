// SPDX-License-Identifier: Apache-2.0
// duet_netns_probe — stands in for the planner on another host: waits for an arm's state, commands joint 0 at
// 0.2 rad/s for 1 s, and checks that the arm moved. Exit 0 when it did.
//   duet_netns_probe BACKEND DOMAIN TOPIC_PREFIX INSTANCE
#include <chrono>
#include <cstdio>
#include <thread>

#include "duet/mw/participant.hpp"

int main(int argc, char** argv) {
  if (argc != 5) return 2;
  using namespace duet::mw;
  ParticipantOptions o;
  o.backend = parse_backend(argv[1]);
  o.domain = std::atoi(argv[2]);
  auto p = Participant::create(o);
  const std::string base = std::string(argv[3]) + "/" + argv[4] + "/";
  Subscriber<KinematicState> state(*p, base + "state", state_qos(1000000));
  Publisher<JointVelocityCommand> cmd(*p, base + "command", command_qos());
  KinematicState s0, s1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(state.wait_for_data(100000000) && state.take_latest(s0)))
    if (std::chrono::steady_clock::now() > deadline) return std::printf("NO-STATE\n"), 1;
  while (cmd.status().matched_readers < 1) {
    if (std::chrono::steady_clock::now() > deadline) return std::printf("NO-MATCH\n"), 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("STATE seq %llu q0 %.4f\n", static_cast<unsigned long long>(s0.header.seq), s0.q.at(0));
  JointVelocityCommand c;
  c.target = argv[4];
  c.qdot.assign(s0.q.size(), 0.0);
  c.qdot[0] = 0.2;
  for (int i = 0; i < 50; ++i) {
    c.header.seq = static_cast<std::uint64_t>(i);
    c.valid_until_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count() +
                       100000000;
    cmd.publish(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the command rate itself
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  state.wait_for_data(1000000000);
  state.take_latest(s1);
  const double moved = s1.q.at(0) - s0.q.at(0);
  std::printf("MOVED %.4f\n", moved);
  return moved > 0.1 ? 0 : 1;
}
