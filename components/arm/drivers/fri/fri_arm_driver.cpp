// SPDX-License-Identifier: Apache-2.0
#include "fri_arm_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "duet/error.hpp"
#include "duet/rt/clock.hpp"

namespace duet::components {

namespace fri = dev::fri;

namespace {
constexpr std::int64_t kHoldAfterNs = 100000000;  // no write() for 100 ms (a stalled component): hold position
constexpr std::int64_t kLimitFaultNs = 1000000000;  // a refused out-of-limit measurement keeps the link in fault this long
double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
const char* quality_name(std::uint16_t q) {
  static const char* const n[] = {"UNACCEPTABLE", "BAD", "OK", "PERFECT"};
  return q < 4 ? n[q] : "?";
}
}  // namespace

FriArmDriver::FriArmDriver(const config::FriSettings& s, double rate_hz) : s_(s), rate_hz_(rate_hz) {
  if (!s_.has_port()) s_.set_port(fri::kDefaultPort);
  DUET_THROW_UNLESS(ConfigError, s_.port() <= 65535, "fri.port: ", s_.port(), ", expected 1..65535");
  DUET_THROW_UNLESS(ConfigError, std::isfinite(s_.timeout_s()) && s_.timeout_s() >= 0 && s_.timeout_s() <= 10,
                    "fri.timeout_s: ", s_.timeout_s(), ", expected 0 (default) < t <= 10 s");
  if (s_.bind().empty()) s_.set_bind("127.0.0.1");
  dev::Endpoint::parse(s_.bind(), 1, "fri.bind");  // the address is checked at load time, the socket at configure
  if (!s_.krc().empty()) krc_ = s_.krc().find(':') == std::string::npos ? dev::Endpoint::parse(s_.krc(), 0, "fri.krc")
                                                                         : dev::Endpoint::parse(s_.krc(), "fri.krc");
  latency_us_ = std::make_unique<std::array<float, kLatencyRing>>();
}

FriArmDriver::~FriArmDriver() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void FriArmDriver::configure(const kin::SerialChain& chain, const VectorXq& q0) {
  DUET_THROW_UNLESS(ConfigError, chain.dof() == fri::kJoints, "driver fri: the robot '", chain.name(), "' has ", chain.dof(),
                    " joints; FRI 1.0 drives the 7 of an LWR 4");
  for (int i = 0; i < fri::kJoints; ++i) {
    lower_[i] = chain.lower_limits()[i];
    upper_[i] = chain.upper_limits()[i];
    target_[i] = static_cast<float>(q0[i]);
  }
  source_ = std::make_unique<dev::SourceLock>(krc_, static_cast<std::int64_t>(1e9 * timeout_s_locked()));
  socket_ = std::make_unique<dev::UdpSocket>(
      dev::Endpoint::parse(s_.bind(), static_cast<std::uint16_t>(s_.port()), "fri.bind"));
  running_ = true;
  thread_ = std::thread([this] { receive_loop(); });
}

void FriArmDriver::receive_loop() noexcept {
  alignas(8) std::uint8_t buf[2048];
  fri::MsrData m;
  dev::Endpoint from;
  while (running_) {
    const long n = socket_->receive(buf, sizeof buf, 50, &from);
    if (n <= 0) continue;
    const std::int64_t t = rt::mono_ns();
    const fri::Parse p = n > static_cast<long>(sizeof buf) ? fri::Parse::kWrongSize
                                                            : fri::decode(buf, static_cast<std::size_t>(n), m);
    std::lock_guard<std::mutex> lock(m_);
    if (!source_->admits(from, t)) {  // another sender: dropped unread, whatever it holds
      ++counters_.foreign;
      continue;
    }
    if (p != fri::Parse::kOk) {
      ++counters_.refused[static_cast<std::size_t>(p)];
      continue;
    }
    double value = 0;
    if (const int j = outside_limits(m, value); j >= 0) {  // never taken, never answered: the KRC's own timeout stops it
      ++counters_.out_of_limits;
      limit_fault_at_ = t, limit_joint_ = j, limit_value_ = value;
      continue;
    }
    // A duplicated or reordered datagram is not a new measurement: answering it twice would integrate twice. After
    // a silence longer than the timeout the KRC may have restarted its counter: take its sequence as it comes.
    const auto timeout_ns = static_cast<std::int64_t>(1e9 * timeout_s_locked());
    if (have_msr_ && t - last_rx_ <= timeout_ns && !fri::newer(m.head.send_seq, last_seq_)) {
      ++counters_.out_of_order;
      continue;
    }
    source_->taken(from, t);
    answer(m, from, t);
  }
}

int FriArmDriver::outside_limits(const fri::MsrData& m, double& value) const noexcept {
  for (int i = 0; i < fri::kJoints; ++i) {
    const double measured = m.data.msr_jnt_pos[i];
    const double mirrored = static_cast<double>(m.data.cmd_jnt_pos[i]) + m.data.cmd_jnt_pos_fri_offset[i];
    for (const double q : {measured, mirrored})
      if (!(q >= lower_[i] - kLimitMarginRad && q <= upper_[i] + kLimitMarginRad)) {  // NaN fails too
        value = q;
        return i;
      }
  }
  return -1;
}

float FriArmDriver::clamped(int joint, double q) const noexcept {
  return static_cast<float>(std::clamp(q, lower_[joint], upper_[joint]));
}

void FriArmDriver::answer(const fri::MsrData& m, const dev::Endpoint& krc, std::int64_t t_rx) noexcept {
  ++counters_.received;
  const double T = std::clamp(static_cast<double>(m.intf.desired_cmd_sample_time), 0.0005, 0.1);
  if (have_msr_ && static_cast<double>(t_rx - last_rx_) > 2e9 * std::max(T, static_cast<double>(m.intf.desired_msr_sample_time))) {
    ++counters_.late;
    ++late_in_window_;
  }
  const double dt_meas = have_msr_ ? std::clamp(seconds(t_rx - last_rx_), 1e-4, 0.2) : 0.0;
  for (int i = 0; i < fri::kJoints; ++i) {
    const double q = m.data.msr_jnt_pos[i];
    qdot_meas_[i] = have_msr_ ? (q - q_prev_[i]) / dt_meas : 0.0;
    q_prev_[i] = q;
  }
  const bool command_mode = m.intf.state == static_cast<std::uint16_t>(fri::State::kCmd);
  const bool fresh = active_ && t_rx - qdot_at_ < kHoldAfterNs;
  for (int i = 0; i < fri::kJoints; ++i) {
    if (!command_mode) {
      // Monitor mode: follow what the KRC commands itself, so command mode starts where the robot is.
      target_[i] = clamped(i, static_cast<double>(m.data.cmd_jnt_pos[i]) + m.data.cmd_jnt_pos_fri_offset[i]);
    } else if (fresh) {
      target_[i] = clamped(i, target_[i] + qdot_cmd_[i] * T);
    }  // command mode, not active or stale rates: hold the target — the arm stays where it is
  }
  msr_ = m;
  have_msr_ = true;
  last_rx_ = t_rx;
  last_seq_ = m.head.send_seq;

  fri::CmdData c;
  c.head = {++send_seq_, m.head.send_seq, static_cast<std::uint16_t>(fri::kCmdSize), fri::kCmdId};
  c.krl = m.krl;  // the KRL user data goes back as it came, except the handshake bit
  const bool want_command = active_ && m.robot.power != 0 && m.intf.quality >= static_cast<std::uint16_t>(fri::Quality::kOk);
  c.krl.bool_data = static_cast<std::uint16_t>(want_command ? (c.krl.bool_data | fri::kKrlRequestCommandMode)
                                                            : (c.krl.bool_data & ~fri::kKrlRequestCommandMode));
  c.cmd.cmd_flags = fri::kCmdJntPos;
  for (int i = 0; i < fri::kJoints; ++i) c.cmd.jnt_pos[i] = target_[i];
  std::uint8_t out[fri::kCmdSize];
  fri::encode(c, out);
  if (socket_->send(out, sizeof out, krc)) ++counters_.answered;
  (*latency_us_)[latency_n_++ % kLatencyRing] = static_cast<float>(static_cast<double>(rt::mono_ns() - t_rx) * 1e-3);
}

double FriArmDriver::timeout_s_locked() const noexcept {
  if (s_.timeout_s() > 0) return s_.timeout_s();
  return 3.0 * std::max(1.0 / rate_hz_, static_cast<double>(msr_.intf.desired_msr_sample_time));
}

rt::DriverStatus FriArmDriver::status_locked(std::int64_t now) const noexcept {
  const double timeout = timeout_s_locked();
  if (!have_msr_)
    return rt::DriverStatus::fault("no FRI measurement received on UDP port %u (is the KRC's FRI program running?)",
                                   static_cast<unsigned>(s_.port()));
  if (limit_joint_ >= 0 && now - limit_fault_at_ < kLimitFaultNs)
    return rt::DriverStatus::fault("a measurement with joint %d at %.4g rad, outside its limits [%.3f, %.3f], was refused",
                                   limit_joint_ + 1, limit_value_, lower_[static_cast<std::size_t>(limit_joint_)],
                                   upper_[static_cast<std::size_t>(limit_joint_)]);
  const double silent = seconds(now - last_rx_);
  if (silent > timeout)
    return rt::DriverStatus::fault("no FRI measurement for %.1f ms (limit %.1f ms)", silent * 1e3, timeout * 1e3);
  if (msr_.robot.power == 0) return rt::DriverStatus::fault("the KRC reports the drives off (robot.power 0)");
  if (msr_.intf.quality == static_cast<std::uint16_t>(fri::Quality::kUnacceptable))
    return rt::DriverStatus::fault("FRI quality UNACCEPTABLE (answer rate %.1f %%, latency %.2f ms)",
                                   100.0 * msr_.intf.stat.answer_rate, 1e3 * msr_.intf.stat.latency);
  if (msr_.intf.quality == static_cast<std::uint16_t>(fri::Quality::kBad))
    return rt::DriverStatus::degraded("FRI quality BAD (answer rate %.1f %%)", 100.0 * msr_.intf.stat.answer_rate);
  if (late_last_window_ >= kLateDegraded)
    return rt::DriverStatus::degraded("%u measurements came later than twice the sample time in the last second",
                                      static_cast<unsigned>(late_last_window_));
  if (source_ && source_->foreign_within(now, 1000000000)) {
    char krc[32], other[32];
    source_->source().format(krc, sizeof krc);
    source_->last_foreign().format(other, sizeof other);
    return rt::DriverStatus::degraded("%llu datagrams from another sender (the last from %s) dropped; the KRC is %s",
                                      static_cast<unsigned long long>(source_->foreign()), other, krc);
  }
  if (active_ && msr_.intf.state != static_cast<std::uint16_t>(fri::State::kCmd))
    return rt::DriverStatus::degraded("monitor mode: command mode requested (quality %s)", quality_name(msr_.intf.quality));
  return rt::DriverStatus::ok();
}

rt::DriverStatus FriArmDriver::activate(rt::MonoTime) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  const rt::DriverStatus st = status_locked(rt::mono_ns());
  if (st.is_fault()) {
    active_ = false;
    return st;
  }
  // Start from the measured state: the target is the KRC's own commanded position, the rates zero.
  for (int i = 0; i < fri::kJoints; ++i) {
    if (msr_.intf.state != static_cast<std::uint16_t>(fri::State::kCmd))
      target_[i] = clamped(i, static_cast<double>(msr_.data.cmd_jnt_pos[i]) + msr_.data.cmd_jnt_pos_fri_offset[i]);
    qdot_cmd_[i] = 0;
  }
  active_ = true;
  return rt::DriverStatus::ok();
}

rt::DriverStatus FriArmDriver::read(rt::MonoTime, VectorXq& q, VectorXq& qdot) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  const std::int64_t now = rt::mono_ns();
  if (now - window_start_ >= 1000000000) {  // one late datagram is scheduling noise; several a second are a problem
    late_last_window_ = late_in_window_;
    late_in_window_ = 0;
    window_start_ = now;
  }
  const rt::DriverStatus st = status_locked(now);
  if (!have_msr_) return st;
  for (int i = 0; i < fri::kJoints; ++i) {
    q[i] = msr_.data.msr_jnt_pos[i];
    qdot[i] = qdot_meas_[i];
  }
  return st;
}

rt::DriverStatus FriArmDriver::write(rt::MonoTime, const VectorXq& qdot) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  for (int i = 0; i < fri::kJoints; ++i) qdot_cmd_[i] = std::isfinite(qdot[i]) ? qdot[i] : 0.0;
  qdot_at_ = rt::mono_ns();
  return rt::DriverStatus::ok();  // the outcome is the measurement's: read() reports it
}

void FriArmDriver::deactivate(rt::MonoTime) noexcept {
  std::lock_guard<std::mutex> lock(m_);
  active_ = false;  // the next answers hold the target and clear the command-mode request
  qdot_cmd_.fill(0.0);
}

std::uint64_t FriArmDriver::device_rejected() const noexcept {
  std::lock_guard<std::mutex> lock(m_);
  std::uint64_t n = counters_.out_of_order + counters_.foreign + counters_.out_of_limits;
  for (std::size_t i = 1; i < counters_.refused.size(); ++i) n += counters_.refused[i];
  return n;
}

FriArmDriver::Counters FriArmDriver::counters() const {
  std::lock_guard<std::mutex> lock(m_);
  return counters_;
}

std::vector<double> FriArmDriver::answer_latencies_us() const {
  std::lock_guard<std::mutex> lock(m_);
  const std::size_t n = std::min(latency_n_, kLatencyRing);
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = (*latency_us_)[i];
  return v;
}

}  // namespace duet::components
