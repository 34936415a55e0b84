// SPDX-License-Identifier: Apache-2.0
#pragma once
// `fri` driver: the remote side of KUKA FRI 1.0 for an LWR 4 (libs/devices/fri.hpp has the datagrams).
//
// The KRC is the clock: it sends a measurement every sample time and expects one answer per measurement before
// its next one. So the answer is made on the driver's own receive thread, the moment a measurement arrives — not
// in the component's loop, which would add up to one period of latency and miss the KRC's budget. The component's
// read()/write() only exchange the latest measured state and the latest joint rates with that thread (a short
// mutex section, no allocation).
//
// Joint position control (FRI_CTRL POSITION): in command mode the thread integrates the component's q̇ over the
// KRC's command sample time into jntPos (clamped to the joint limits); in monitor mode it mirrors cmdJntPos +
// cmdJntPosFriOffset, so the switch to command mode has no jump. Command mode is requested through the KRL
// handshake (fri::kKrlRequestCommandMode) only while the component is active, the drives are on and the quality
// is at least OK.
//
// One KRC only (dev::SourceLock): `fri.krc` names its address (and port), else the first valid sender is locked; every
// other sender's datagrams are dropped unread and counted, and health is degraded while they arrive. A measurement
// whose joint values lie outside the model's limits (beyond kLimitMarginRad) is never taken nor answered: a fault
// for a second. What the driver commands — the mirrored position included — is clamped to the limits.
//
// Status: fault on silence (no valid measurement for timeout_s), drives off, or quality UNACCEPTABLE; degraded on
// quality BAD, 5 or more measurements a second later than twice the sample time (missed cycle budgets), or monitor mode while the
// component wants to move. Refused datagrams (wrong size or id, packetSize mismatch, bad enum, NaN, a
// sendSeqCount that is not newer than the last) are counted per cause.
#include <array>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "../arm_driver.hpp"
#include "duet/dev/fri.hpp"
#include "duet/dev/source_lock.hpp"
#include "duet/dev/udp_socket.hpp"

namespace duet::components {

class FriArmDriver final : public ArmDriver {
 public:
  /// `rate_hz`: the component's rate (for the default silence timeout).
  FriArmDriver(const config::FriSettings& s, double rate_hz);
  ~FriArmDriver() override;
  void configure(const kin::SerialChain& chain, const VectorXq& q0) override;
  rt::DriverStatus activate(rt::MonoTime now) noexcept override;
  rt::DriverStatus read(rt::MonoTime now, VectorXq& q, VectorXq& qdot) noexcept override;
  rt::DriverStatus write(rt::MonoTime now, const VectorXq& qdot) noexcept override;
  void deactivate(rt::MonoTime now) noexcept override;
  std::uint64_t device_rejected() const noexcept override;

  struct Counters {
    std::uint64_t received{0}, answered{0}, out_of_order{0}, late{0}, foreign{0}, out_of_limits{0};
    std::array<std::uint64_t, dev::fri::kParseResults> refused{};  ///< by dev::fri::Parse
  };
  Counters counters() const;
  /// The port the driver listens on (the configured one, or the kernel's choice for port 0 in tests).
  std::uint16_t port() const { return socket_ ? socket_->local().port() : 0; }
  /// Answer latencies (measurement received → command sent), µs, the last up to 65536.
  std::vector<double> answer_latencies_us() const;

 private:
  void receive_loop() noexcept;
  void answer(const dev::fri::MsrData& m, const dev::Endpoint& krc, std::int64_t t_rx) noexcept;
  /// The first joint (and its value) of `m` outside the limits, measured or mirrored; -1 when all are inside.
  int outside_limits(const dev::fri::MsrData& m, double& value) const noexcept;
  float clamped(int joint, double q) const noexcept;
  rt::DriverStatus status_locked(std::int64_t now) const noexcept;
  /// The silence limit: fri.timeout_s, or 3 cycles of the component (at least 3 KRC sample times).
  double timeout_s_locked() const noexcept;

  config::FriSettings s_;
  std::optional<dev::Endpoint> krc_;  // fri.krc (port 0: any)
  double rate_hz_;
  std::unique_ptr<dev::UdpSocket> socket_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::array<double, dev::fri::kJoints> lower_{}, upper_{};
  /// How far beyond a model limit a measured joint may be (encoder noise at a limit, a model a little tighter than
  /// the robot) before the measurement is refused: 0.02 rad (1.1°).
  static constexpr double kLimitMarginRad = 0.02;

  mutable std::mutex m_;  // guards everything below
  dev::fri::MsrData msr_{};
  bool have_msr_{false}, active_{false};
  static constexpr std::uint32_t kLateDegraded = 5;  // late measurements per second that make the link degraded
  std::uint32_t late_in_window_{0}, late_last_window_{0};
  std::int64_t last_rx_{0}, qdot_at_{0}, window_start_{0};
  std::uint16_t send_seq_{0}, last_seq_{0};
  std::unique_ptr<dev::SourceLock> source_;
  std::int64_t limit_fault_at_{0};
  int limit_joint_{-1};
  double limit_value_{0};
  std::array<float, dev::fri::kJoints> target_{};
  std::array<double, dev::fri::kJoints> qdot_cmd_{}, q_prev_{}, qdot_meas_{};
  Counters counters_;
  static constexpr std::size_t kLatencyRing = 65536;
  std::unique_ptr<std::array<float, kLatencyRing>> latency_us_;
  std::size_t latency_n_{0};
};

}  // namespace duet::components
