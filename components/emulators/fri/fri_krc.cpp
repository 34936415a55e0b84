// SPDX-License-Identifier: Apache-2.0
#include "fri_krc.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace duet::emulators {

namespace fri = dev::fri;

FriKrc::FriKrc(const kin::SerialChain& chain, const VectorXq& q0, double sample_time_s, double servo_tau_s, int handshake_cycles)
    : chain_(chain), T_(sample_time_s), tau_(servo_tau_s), handshake_cycles_(handshake_cycles), q_(q0), krl_q_(q0), commanded_(q0) {}

void FriKrc::update_quality() {
  const std::size_t n = std::min(sent_, kWindow);
  std::size_t answered = 0;
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (window_[i].latency >= 0) {
      ++answered;
      sum += window_[i].latency;
      sum2 += window_[i].latency * window_[i].latency;
    }
  answer_rate_ = n ? static_cast<double>(answered) / static_cast<double>(n) : 0.0;
  latency_ = answered ? sum / static_cast<double>(answered) : 0.0;
  jitter_ = answered ? std::sqrt(std::max(0.0, sum2 / static_cast<double>(answered) - latency_ * latency_)) : 0.0;
  if (n < 20) quality_ = fri::Quality::kUnacceptable;
  else if (answer_rate_ >= 0.99 && latency_ <= 0.2 * T_) quality_ = fri::Quality::kPerfect;
  else if (answer_rate_ >= 0.95 && latency_ <= 0.5 * T_) quality_ = fri::Quality::kOk;
  else if (answer_rate_ >= 0.80) quality_ = fri::Quality::kBad;
  else quality_ = fri::Quality::kUnacceptable;
}

const fri::MsrData& FriKrc::next_measurement(double t) {
  // The measurement that is now a full sample time old and still unanswered is missed.
  if (sent_ > 0 && window_[(sent_ - 1) % kWindow].latency < 0) ++missed_;
  update_quality();
  const bool good = quality_ >= fri::Quality::kOk && power_;
  if (state_ == fri::State::kCmd && !(good && request_)) {
    state_ = fri::State::kMon;  // FRISTOP: hold where the arm is
    krl_q_ = q_;
    commanded_ = q_;
  } else if (state_ == fri::State::kMon) {
    handshake_ = good && request_ ? handshake_ + 1 : 0;
    if (handshake_ >= handshake_cycles_) {
      state_ = fri::State::kCmd;  // FRISTART: the KRL position is where the arm is, the offset starts at zero
      krl_q_ = q_;
      commanded_ = q_;
      handshake_ = 0;
    }
  }
  // The servo: first-order lag to the commanded position, at most the velocity limit, within the joint limits.
  if (power_) {
    const double a = 1.0 - std::exp(-T_ / tau_);
    for (int i = 0; i < q_.size(); ++i) {
      const double vmax = chain_.velocity_limits()[i] * T_;
      const double step = std::clamp(a * ((state_ == fri::State::kCmd ? commanded_[i] : krl_q_[i]) - q_[i]), -vmax, vmax);
      q_[i] = std::clamp(q_[i] + step, chain_.lower_limits()[i], chain_.upper_limits()[i]);
    }
  }
  fri::MsrData& m = msr_;
  m.head = {++seq_, last_cmd_seq_, static_cast<std::uint16_t>(fri::kMsrSize), fri::kMsrId};
  m.intf.timestamp = static_cast<float>(t);
  m.intf.state = static_cast<std::uint16_t>(state_);
  m.intf.quality = static_cast<std::uint16_t>(quality_);
  m.intf.desired_msr_sample_time = static_cast<float>(T_);
  m.intf.desired_cmd_sample_time = static_cast<float>(T_);
  m.intf.safety_limits = 1.0f;
  m.intf.stat = {static_cast<float>(answer_rate_), static_cast<float>(latency_), static_cast<float>(jitter_),
                 static_cast<float>(1.0 - answer_rate_), static_cast<std::uint32_t>(missed_)};
  m.robot.power = power_ ? 0x7f : 0;  // one bit per drive
  m.robot.control = static_cast<std::uint16_t>(fri::Control::kPosition);
  for (float& c : m.robot.temperature) c = 30.0f;
  // The tool pose, row-major 3×4 (msrCartPos); dynamics (torques, Jacobian, mass matrix, gravity) are not modelled
  // here and stay zero.
  const dq::DualQuaternion x = chain_.fkm(q_);
  const dq::Quaternion p = dq::translation(x);
  const Eigen::Matrix3d R = Eigen::Quaterniond(x.p.w, x.p.x, x.p.y, x.p.z).toRotationMatrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.data.msr_cart_pos[r * 4 + c] = static_cast<float>(R(r, c));
    m.data.msr_cart_pos[r * 4 + 3] = static_cast<float>(r == 0 ? p.x : r == 1 ? p.y : p.z);
  }
  for (int i = 0; i < q_.size(); ++i) {
    m.data.msr_jnt_pos[i] = static_cast<float>(q_[i]);
    m.data.cmd_jnt_pos[i] = static_cast<float>(krl_q_[i]);
    m.data.cmd_jnt_pos_fri_offset[i] = static_cast<float>(state_ == fri::State::kCmd ? commanded_[i] - krl_q_[i] : 0.0);
  }
  window_[sent_ % kWindow] = {seq_, t, -1};
  ++sent_;
  return msr_;
}

bool FriKrc::on_datagram(const std::uint8_t* bytes, std::size_t n, double t) {
  fri::CmdData c;
  if (fri::decode(bytes, n, c) != fri::Parse::kOk) {
    ++refused_;
    return false;
  }
  // Only an answer to the latest measurement, within its sample time, counts (the KRC's budget).
  Sent& last = window_[(sent_ - 1) % kWindow];
  if (sent_ == 0 || c.head.refl_seq != last.seq || last.latency >= 0) {
    ++refused_;
    return false;
  }
  last.latency = t - last.at;
  ++answers_;
  last_cmd_seq_ = c.head.send_seq;
  request_ = (c.krl.bool_data & fri::kKrlRequestCommandMode) != 0;
  if (state_ == fri::State::kCmd && (c.cmd.cmd_flags & fri::kCmdJntPos))
    for (int i = 0; i < q_.size(); ++i)
      commanded_[i] = std::clamp(static_cast<double>(c.cmd.jnt_pos[i]), chain_.lower_limits()[i], chain_.upper_limits()[i]);
  return true;
}

}  // namespace duet::emulators
