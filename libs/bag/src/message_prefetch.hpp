// SPDX-License-Identifier: Apache-2.0
#pragma once
// One pass over a recording's messages, read ahead on a thread of its own. The player's timing loop only waits
// and publishes: opening the file and decompressing a chunk (a 4 MiB zstd chunk costs milliseconds) happen
// here, not between two messages that are due 0.5 ms apart. (Inline, they made every message after a chunk
// boundary late and then sent a burst to catch up — the replay-timing test's median error of 0.8 ms.)
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace duet::bag {

struct PrefetchedMessage {
  std::uint16_t channel_id{0};
  std::uint64_t log_time{0};
  std::vector<std::uint8_t> bytes;
};

class MessagePrefetch {
 public:
  /// Reads `file` from its start, keeping the messages `keep` accepts, at most `max_bytes` of payload ahead
  /// (and at least one message, whatever its size).
  MessagePrefetch(std::string file, std::function<bool(std::uint16_t channel, std::uint64_t log_time)> keep,
                  std::size_t max_bytes = 64u << 20);
  ~MessagePrefetch();
  MessagePrefetch(const MessagePrefetch&) = delete;
  MessagePrefetch& operator=(const MessagePrefetch&) = delete;

  /// The next message, waiting for the reader when it is behind; false at the end of the pass. Rethrows what
  /// the reader threw (an unreadable file).
  bool next(PrefetchedMessage& out);

 private:
  void read();

  const std::string file_;
  const std::function<bool(std::uint16_t, std::uint64_t)> keep_;
  const std::size_t max_bytes_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<PrefetchedMessage> queue_;
  std::size_t queued_bytes_{0};
  bool done_{false}, cancelled_{false};
  std::exception_ptr error_;
  std::thread reader_;  // last: started once everything it uses exists
};

}  // namespace duet::bag
