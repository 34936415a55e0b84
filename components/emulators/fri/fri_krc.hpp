// SPDX-License-Identifier: Apache-2.0
#pragma once
// The KRC side of FRI 1.0 for an LWR 4, without sockets or clock (the process feeds it time and datagrams):
// a joint-position servo (first-order lag, joint and velocity limits of the robot file), the MON → CMD handshake
// of Duet's KRL program (fri::kKrlRequestCommandMode), drive power, and the connection quality measured from the
// remote's answers.
//
// Quality (the public FRI 1.0 documents give no thresholds; these are Duet's, over the last 100 measurements):
//   PERFECT  answer rate ≥ 99 % and mean answer latency ≤ 20 % of the sample time
//   OK       answer rate ≥ 95 % and mean latency ≤ 50 %
//   BAD      answer rate ≥ 80 %
//   UNACCEPTABLE otherwise, and until 20 measurements have been sent.
// An answer counts when its reflSeqCount names a measurement of the window and it arrives before the next
// measurement is due. Command mode needs quality ≥ OK and the drives on, and ends when either is lost or the
// remote withdraws its request (the KRC then holds the position it has).
#include <array>
#include <cstdint>

#include "duet/dev/fri.hpp"
#include "duet/kin/serial_chain.hpp"

namespace duet::emulators {

class FriKrc {
 public:
  FriKrc(const kin::SerialChain& chain, const VectorXq& q0, double sample_time_s, double servo_tau_s, int handshake_cycles);
  /// The measurement to send at `t` (s): advances the servo by one sample time, updates quality and state.
  const dev::fri::MsrData& next_measurement(double t);
  /// A datagram from the remote, received at `t`. Returns false (and counts it) when refused.
  bool on_datagram(const std::uint8_t* bytes, std::size_t n, double t);
  void set_power(bool on) { power_ = on; }
  /// A measurement that was dropped (loss knob): it stays unanswered.
  dev::fri::State state() const { return state_; }
  dev::fri::Quality quality() const { return quality_; }
  const VectorXq& q() const { return q_; }
  std::uint64_t answers() const { return answers_; }
  std::uint64_t refused() const { return refused_; }
  double answer_rate() const { return answer_rate_; }
  double mean_latency_s() const { return latency_; }

 private:
  void update_quality();
  const kin::SerialChain& chain_;
  double T_, tau_;
  int handshake_cycles_, handshake_{0};
  VectorXq q_, krl_q_, commanded_;
  bool power_{true}, request_{false};
  dev::fri::State state_{dev::fri::State::kMon};
  dev::fri::Quality quality_{dev::fri::Quality::kUnacceptable};
  dev::fri::MsrData msr_;
  std::uint16_t seq_{0}, last_cmd_seq_{0};
  struct Sent {
    std::uint16_t seq{0};
    double at{0}, latency{-1};  // -1: not answered (in time)
  };
  static constexpr std::size_t kWindow = 100;
  std::array<Sent, kWindow> window_{};
  std::size_t sent_{0};
  std::uint64_t answers_{0}, refused_{0}, missed_{0};
  double answer_rate_{0}, latency_{0}, jitter_{0};
};

}  // namespace duet::emulators
