// SPDX-License-Identifier: Apache-2.0
#include "message_prefetch.hpp"

#include <utility>

#include "duet/bag/mcap_reader.hpp"

namespace duet::bag {

MessagePrefetch::MessagePrefetch(std::string file, std::function<bool(std::uint16_t, std::uint64_t)> keep,
                                 std::size_t max_bytes)
    : file_(std::move(file)), keep_(std::move(keep)), max_bytes_(max_bytes), reader_([this] { read(); }) {}

MessagePrefetch::~MessagePrefetch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancelled_ = true;
  }
  changed_.notify_all();
  reader_.join();
}

void MessagePrefetch::read() {
  try {
    scan_mcap(file_, {nullptr, nullptr, [&](const Message& m) {
                        if (!keep_(m.channel_id, m.log_time)) return true;
                        PrefetchedMessage p{m.channel_id, m.log_time, std::vector<std::uint8_t>(m.data, m.data + m.size)};
                        std::unique_lock<std::mutex> lock(mutex_);
                        changed_.wait(lock, [&] { return cancelled_ || queue_.empty() || queued_bytes_ + m.size <= max_bytes_; });
                        if (cancelled_) return false;
                        queued_bytes_ += p.bytes.size();
                        queue_.push_back(std::move(p));
                        lock.unlock();
                        changed_.notify_all();
                        return true;
                      }});
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
}

bool MessagePrefetch::next(PrefetchedMessage& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return !queue_.empty() || done_; });
  if (queue_.empty()) {
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return false;
  }
  out = std::move(queue_.front());
  queue_.pop_front();
  queued_bytes_ -= out.bytes.size();
  lock.unlock();
  changed_.notify_all();
  return true;
}

}  // namespace duet::bag
