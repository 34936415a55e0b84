// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one peer a UDP device driver takes datagrams from (FRI's KRC, NatNet's Motive server). UDP accepts anything
// from anyone: without this, any process that can reach the port steers the driver. A driver may be told the
// device's address (and port); then only it is heard. Either way the driver locks onto the exact address:port of
// the first valid datagram and drops every other sender, counting them so that health can say so. After the locked
// source has been silent for `relock_after_ns` (the driver is then in fault anyway: a restarted device may come
// back from another port), the next valid datagram from an admissible address locks again.
#include <cstdint>
#include <optional>

#include "duet/dev/udp_socket.hpp"

namespace duet::dev {

class SourceLock {
 public:
  /// `expected`: the device's address; its port 0 admits any port of that address. nullopt admits any address.
  SourceLock(std::optional<Endpoint> expected, std::int64_t relock_after_ns)
      : expected_(expected), relock_after_ns_(relock_after_ns) {}

  /// Whether a datagram from `from` received at `now_ns` may be decoded. A refused one is counted as foreign.
  bool admits(const Endpoint& from, std::int64_t now_ns) noexcept {
    const bool ok = locked_ && now_ns - last_taken_ns_ <= relock_after_ns_ ? from == locked_to_ : address_admitted(from);
    if (!ok) {
      ++foreign_;
      last_foreign_ = from;
      last_foreign_ns_ = now_ns;
    }
    return ok;
  }
  /// A valid datagram from `from` was taken: lock onto it (or keep the lock fresh).
  void taken(const Endpoint& from, std::int64_t now_ns) noexcept {
    locked_to_ = from;
    locked_ = true;
    last_taken_ns_ = now_ns;
  }

  bool locked() const noexcept { return locked_; }
  const Endpoint& source() const noexcept { return locked_to_; }
  /// Datagrams dropped because they came from another sender, in total; the last one and when.
  std::uint64_t foreign() const noexcept { return foreign_; }
  const Endpoint& last_foreign() const noexcept { return last_foreign_; }
  /// Whether a foreign datagram was dropped within `window_ns` before `now_ns`.
  bool foreign_within(std::int64_t now_ns, std::int64_t window_ns) const noexcept {
    return foreign_ > 0 && now_ns - last_foreign_ns_ <= window_ns;
  }

 private:
  bool address_admitted(const Endpoint& from) const noexcept {
    if (!expected_) return true;
    return from.addr.sin_addr.s_addr == expected_->addr.sin_addr.s_addr &&
           (expected_->addr.sin_port == 0 || from.addr.sin_port == expected_->addr.sin_port);
  }

  std::optional<Endpoint> expected_;
  std::int64_t relock_after_ns_;
  bool locked_{false};
  Endpoint locked_to_{}, last_foreign_{};
  std::int64_t last_taken_ns_{0}, last_foreign_ns_{0};
  std::uint64_t foreign_{0};
};

}  // namespace duet::dev
