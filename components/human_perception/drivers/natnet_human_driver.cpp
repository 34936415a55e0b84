// SPDX-License-Identifier: Apache-2.0
#include "natnet_human_driver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "duet/dev/natnet.hpp"
#include "duet/dev/source_lock.hpp"
#include "duet/dev/udp_socket.hpp"
#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/rt/clock.hpp"

namespace duet::components {
namespace {

namespace nn = dev::natnet;
using dq::DualQuaternion;

class NatNetHuman final : public HumanDriver {
 public:
  NatNetHuman(const config::NatNetSettings& s, const std::string& origin, double rate_hz) : s_(s) {
    const std::string server = s.server().empty() ? "127.0.0.1" : s.server();
    const std::string local = s.local_address().empty() ? "127.0.0.1" : s.local_address();
    const std::uint16_t data_port = s.data_port() ? static_cast<std::uint16_t>(s.data_port()) : nn::kDefaultDataPort;
    const std::uint16_t command_port = s.command_port() ? static_cast<std::uint16_t>(s.command_port()) : nn::kDefaultCommandPort;
    DUET_THROW_UNLESS(ConfigError, s.data_port() <= 65535 && s.command_port() <= 65535, origin,
                      ": natnet.data_port/command_port: expected 1..65535");
    DUET_THROW_UNLESS(ConfigError, s.hand_id() != 0, origin, ": natnet.hand_id: missing (Motive's rigid-body id of the hand)");
    DUET_THROW_UNLESS(ConfigError, s.version_size() == 0 || s.version_size() == 2, origin, ": natnet.version: has ",
                      s.version_size(), " entries, expected [major, minor]");
    if (s.version_size() == 2) {
      version_ = {static_cast<std::uint8_t>(s.version(0)), static_cast<std::uint8_t>(s.version(1))};
      DUET_THROW_UNLESS(ConfigError, (s.version(0) == 3 || s.version(0) == 4) && s.version(1) >= 0 && s.version(1) <= 9, origin,
                        ": natnet.version: [", s.version(0), ", ", s.version(1), "], expected NatNet 3.x or 4.x");
    }
    tracker_ = s.tracker_pose_size() ? kin::frame_from_config(s.tracker_pose(), origin, "natnet.tracker_pose")
                                     : DualQuaternion::identity();
    timeout_ns_ = static_cast<std::int64_t>(1e9 * (s.timeout_s() > 0 ? s.timeout_s() : 3.0 / rate_hz));
    DUET_THROW_UNLESS(ConfigError, std::isfinite(s.timeout_s()) && s.timeout_s() >= 0 && s.timeout_s() <= 10, origin,
                      ": natnet.timeout_s: ", s.timeout_s(), ", expected 0 (default) .. 10 s");
    try {
      if (s.multicast()) {
        data_ = std::make_unique<dev::UdpSocket>(dev::Endpoint::parse("0.0.0.0", data_port, "natnet"), true);
        data_->join_multicast(s.multicast_group().empty() ? nn::kDefaultMulticastGroup : s.multicast_group(), local);
      } else {
        data_ = std::make_unique<dev::UdpSocket>(dev::Endpoint::parse(local, data_port, origin + ": natnet.local_address"));
        command_ = std::make_unique<dev::UdpSocket>(dev::Endpoint::parse(local, 0, origin + ": natnet.local_address"));
        server_ = dev::Endpoint::parse(server, command_port, origin + ": natnet.server");
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const Error& e) {
      throw ConfigError(origin + ": natnet: " + e.what());
    }
    // Frames from the server only (multicast: from the address given, else any), locked to the first sender.
    std::optional<dev::Endpoint> expected;
    if (!s.multicast() || !s.server().empty()) expected = dev::Endpoint::parse(server, 0, origin + ": natnet.server");
    source_ = std::make_unique<dev::SourceLock>(expected, timeout_ns_);
    running_ = true;
    thread_ = std::thread([this] { receive_loop(); });
  }
  ~NatNetHuman() override {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  rt::DriverStatus read(rt::MonoTime now, mw::HumanState& out, bool& fresh) noexcept override {
    std::lock_guard<std::mutex> lock(m_);
    now_ = now.ns;  // the receive thread stamps frames on the same clock (rt::mono_ns)
    fresh = read_frame(out);
    return status_locked();
  }

  std::uint64_t device_rejected() const noexcept override {
    std::lock_guard<std::mutex> lock(m_);
    return refused_ + implausible_ + source_->foreign();
  }

 private:
  bool read_frame(mw::HumanState& out) noexcept {
    if (!have_frame_ || frame_.frame_number == published_) return false;  // nothing new
    published_ = frame_.frame_number;
    const nn::RigidBody* hand = frame_.find(s_.hand_id());
    hand_valid_ = hand && hand->tracking_valid;
    if (!hand_valid_) return false;  // occluded: the hand goes stale
    if (!plausible(*hand)) return false;  // a zero quaternion, a hand kilometres away: stale as well, and counted
    out.hand = mw::DualQuaternion::from(to_robot(*hand));
    const nn::RigidBody* wrist = s_.wrist_id() ? frame_.find(s_.wrist_id()) : nullptr;
    const nn::RigidBody* elbow = s_.elbow_id() ? frame_.find(s_.elbow_id()) : nullptr;
    out.has_wrist = wrist && wrist->tracking_valid && plausible(*wrist);
    out.wrist = out.has_wrist ? mw::DualQuaternion::from(to_robot(*wrist)) : out.hand;
    out.has_elbow = elbow && elbow->tracking_valid && plausible(*elbow);
    if (out.has_elbow) out.elbow = mw::DualQuaternion::from(to_robot(*elbow));
    out.arm_q.clear();
    out.arm_jacobian.clear();
    return true;
  }

  rt::DriverStatus status_locked() const noexcept {
    if (!have_frame_)
      return rt::DriverStatus::fault("no NatNet frame yet (%s)", s_.multicast() ? "multicast" : connected_ ? "connected" : "connecting to Motive");
    const double silent = static_cast<double>(now_ - frame_at_) * 1e-9;
    if (now_ - frame_at_ > timeout_ns_)
      return rt::DriverStatus::fault("no NatNet frame for %.0f ms (limit %.0f ms)", silent * 1e3, static_cast<double>(timeout_ns_) * 1e-6);
    if (!hand_valid_) return rt::DriverStatus::degraded("the hand (rigid body %d) is not tracked", s_.hand_id());
    if (implausible_at_ > 0 && now_ - implausible_at_ < kReportNs)
      return rt::DriverStatus::degraded("rigid body %d refused: quaternion norm %.3g, position %.3g m from the tracker origin "
                                        "(%llu bodies refused)", implausible_id_, implausible_norm_, implausible_range_,
                                        static_cast<unsigned long long>(implausible_));
    if (source_->foreign_within(now_, kReportNs)) {
      char from[32];
      source_->last_foreign().format(from, sizeof from);
      return rt::DriverStatus::degraded("%llu datagrams from another sender (the last from %s) dropped",
                                        static_cast<unsigned long long>(source_->foreign()), from);
    }
    return rt::DriverStatus::ok();
  }

  // Motive streams unit quaternions and positions inside a capture volume of a few metres. Anything far from that
  // (a zero quaternion normalises to NaN) is not a measurement of a hand.
  static constexpr double kMaxRangeM = 100.0;
  static constexpr double kNormTolerance = 0.1;
  static constexpr std::int64_t kReportNs = 1000000000;  // health reports a refusal for a second
  // A frame number this far behind the last is a restarted server, not a reordered datagram (≥ 2 s at 240 Hz).
  static constexpr std::int64_t kReorderWindow = 500;

  bool plausible(const nn::RigidBody& b) noexcept {
    const double norm = std::sqrt(static_cast<double>(b.qw) * b.qw + static_cast<double>(b.qx) * b.qx +
                                  static_cast<double>(b.qy) * b.qy + static_cast<double>(b.qz) * b.qz);
    const double range = std::sqrt(static_cast<double>(b.x) * b.x + static_cast<double>(b.y) * b.y + static_cast<double>(b.z) * b.z);
    if (std::abs(norm - 1.0) <= kNormTolerance && range <= kMaxRangeM) return true;  // NaN fails both
    ++implausible_;
    implausible_at_ = now_, implausible_id_ = b.id, implausible_norm_ = norm, implausible_range_ = range;
    return false;
  }

  DualQuaternion to_robot(const nn::RigidBody& b) const {
    dq::Quaternion r{b.qw, b.qx, b.qy, b.qz};
    const double n = std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
    r = (1.0 / n) * r;
    return dq::conj(tracker_) * dq::from_rotation_translation(r, dq::Quaternion{0, b.x, b.y, b.z});
  }

  void receive_loop() noexcept {
    static thread_local std::uint8_t buf[nn::kMaxPacket];
    std::int64_t last_hello = 0;
    while (running_) {
      const std::int64_t now = rt::mono_ns();
      {
        // A server that went quiet may have restarted and forgotten us: connect again (unicast).
        std::lock_guard<std::mutex> lock(m_);
        if (connected_ && now - std::max(frame_at_, connected_at_) > 1000000000) connected_ = false;
      }
      if (command_ && now - last_hello > (connected_ ? 1000000000 : 250000000)) {
        // Unicast: NAT_CONNECT until the server answers, then a keep-alive every second.
        std::uint8_t out[512];
        const std::size_t n = connected_ ? nn::build_keep_alive(out, sizeof out) : nn::build_connect(version_, out, sizeof out);
        command_->send(out, n, server_);
        last_hello = now;
      }
      if (command_) {
        dev::Endpoint from;
        const long n = command_->receive(buf, sizeof buf, 0, &from);
        nn::Version v;
        std::uint16_t port;
        if (n > 0 && from == server_ && nn::parse_server_info(buf, static_cast<std::size_t>(n), v, port) && v.supported()) {
          std::lock_guard<std::mutex> lock(m_);
          version_ = v;  // the server's version wins over the file's
          connected_ = true;
          connected_at_ = rt::mono_ns();
        }
      }
      dev::Endpoint from;
      const long n = data_->receive(buf, sizeof buf, 10, &from);
      if (n <= 0) continue;
      std::lock_guard<std::mutex> lock(m_);
      if (!source_->admits(from, rt::mono_ns())) continue;  // another sender: dropped unread, counted by the lock
      if (n > static_cast<long>(sizeof buf) || nn::message_id(buf, static_cast<std::size_t>(n)) != nn::kFrameOfData) {
        ++refused_;
        continue;
      }
      nn::Frame f;
      if (nn::parse_frame(buf, static_cast<std::size_t>(n), version_, f) != nn::Parse::kOk) {
        ++refused_;
        continue;
      }
      const std::int64_t behind = static_cast<std::int64_t>(frame_.frame_number) - f.frame_number;
      if (have_frame_ && rt::mono_ns() - frame_at_ <= timeout_ns_ && behind >= 0 && behind < kReorderWindow) {
        ++refused_;  // a duplicated or reordered frame (after a silence or far behind: a restarted server's, taken)
        continue;
      }
      source_->taken(from, rt::mono_ns());
      frame_ = f;
      have_frame_ = true;
      frame_at_ = rt::mono_ns();
    }
  }

  config::NatNetSettings s_;
  nn::Version version_{4, 1};
  DualQuaternion tracker_;
  std::int64_t timeout_ns_;
  std::unique_ptr<dev::UdpSocket> data_, command_;
  dev::Endpoint server_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex m_;
  nn::Frame frame_;
  bool have_frame_{false}, connected_{false}, hand_valid_{false};
  std::int64_t frame_at_{0}, now_{0}, connected_at_{0};
  std::int32_t published_{-1};
  std::uint64_t refused_{0}, implausible_{0};
  std::unique_ptr<dev::SourceLock> source_;
  std::int64_t implausible_at_{0};
  std::int32_t implausible_id_{0};
  double implausible_norm_{0}, implausible_range_{0};
};

}  // namespace

std::unique_ptr<HumanDriver> make_natnet_driver(const config::NatNetSettings& s, const std::string& origin, double rate_hz) {
  return std::make_unique<NatNetHuman>(s, origin, rate_hz);
}

}  // namespace duet::components
