// SPDX-License-Identifier: Apache-2.0
#pragma once
// What is in flight between a publisher and one subscriber in the lockstep simulator: a FIFO of (delivery time,
// sample) whose slots keep their buffers, so a warm pipe copies samples without allocating.
#include <cstdint>
#include <vector>

namespace duet::lockstep {

template <typename T>
class Pipe {
 public:
  void push(std::int64_t deliver_at, const T& v) {
    if (count_ == slots_.size()) grow();
    Slot& s = slots_[(head_ + count_) % slots_.size()];
    s.at = deliver_at;
    s.value = v;
    ++count_;
  }
  /// The oldest sample due at `now`, or nullptr. Valid until the next push.
  const T* pop_due(std::int64_t now) {
    if (count_ == 0 || slots_[head_].at > now) return nullptr;
    const T* v = &slots_[head_].value;
    head_ = (head_ + 1) % slots_.size();
    --count_;
    return v;
  }

 private:
  struct Slot {
    std::int64_t at{0};
    T value{};
  };
  void grow() {
    std::vector<Slot> bigger(slots_.empty() ? 4 : 2 * slots_.size());
    for (std::size_t i = 0; i < count_; ++i) bigger[i] = std::move(slots_[(head_ + i) % slots_.size()]);
    slots_ = std::move(bigger);
    head_ = 0;
  }
  std::vector<Slot> slots_;
  std::size_t head_{0}, count_{0};
};

}  // namespace duet::lockstep
