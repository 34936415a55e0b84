// SPDX-License-Identifier: Apache-2.0
#pragma once
// One client's outgoing messages, one bounded queue per channel, drained round-robin: a big or fast topic can fill
// only its own queue (the oldest of it is dropped and counted), never delay the others — the 1 kHz state topics
// keep flowing beside a heavy one. No locking: the server's I/O thread owns it.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>

namespace duet::view {

/// A sample as it came from DDS: the bytes on the wire, the time it was received (wall ns, for the client) and
/// (monotonic ns, for the bridge's latency statistics).
struct Message {
  std::uint32_t channel{0};
  std::uint64_t receive_wall_ns{0};
  std::int64_t receive_mono_ns{0};
  std::string bytes;
};

class FairQueue {
 public:
  /// At most `per_channel` messages wait per channel.
  explicit FairQueue(std::size_t per_channel = 64) : per_channel_(per_channel) {}
  void push(std::shared_ptr<const Message> m);
  /// The next message in round-robin order over the channels that have one; null when all are empty.
  std::shared_ptr<const Message> pop();
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  std::uint64_t dropped() const { return dropped_; }
  void erase(std::uint32_t channel);

 private:
  std::size_t per_channel_, size_{0};
  std::uint64_t dropped_{0};
  std::map<std::uint32_t, std::deque<std::shared_ptr<const Message>>> queues_;
  std::uint32_t next_{0};  // the channel after which the round continues
};

}  // namespace duet::view
