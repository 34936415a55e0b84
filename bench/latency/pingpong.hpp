// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ping-pong of a 7-joint KinematicState: three implementations of one contract so that they are measured the
// same way — the pinger stamps, publishes on <topic>/ping, blocks in the API's wait until the pong arrives on
// <topic>/pong, takes it and records the round trip in the application thread.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace duet::bench {

struct PingResult {
  std::vector<double> rtt_us;     ///< one per answered ping (after warm-up)
  int timeouts{0};                ///< pings without a pong within 100 ms
  std::size_t ping_allocations{0};  ///< heap allocations of the ping thread's publish+take after warm-up
};

struct PingOptions {
  int domain{0};
  int count{2000};      ///< measured pings
  int warmup{200};      ///< pings dropped at the start
  int period_us{1000};  ///< 1 kHz
};

/// The transport of every ping and pong in this process: UDP on loopback (false) or, beside it, each vendor's shared
/// memory between processes (Cyclone DDS: iceoryx, RouDi running; Fast DDS: its SHM transport).
inline bool& use_shared_memory() {
  static bool v = false;
  return v;
}

// Duet's layer (duet::mw) with a given backend on each side.
PingResult duet_ping(const std::string& backend, const PingOptions& o);
void duet_pong(const std::string& backend, int domain, const std::atomic<bool>& stop);
// Written directly against each vendor's API, with the same QoS (reliable, keep-last 1, XCDR1) and transport
// settings (UDP on loopback) as Duet's backends.
PingResult raw_fastdds_ping(const PingOptions& o);
void raw_fastdds_pong(int domain, const std::atomic<bool>& stop);
PingResult raw_cyclonedds_ping(const PingOptions& o);
void raw_cyclonedds_pong(int domain, const std::atomic<bool>& stop);

}  // namespace duet::bench
