// SPDX-License-Identifier: Apache-2.0
#include "duet/view/fair_queue.hpp"

namespace duet::view {

void FairQueue::push(std::shared_ptr<const Message> m) {
  auto& q = queues_[m->channel];
  if (q.size() >= per_channel_) {
    q.pop_front();  // keep the newest: a viewer wants the present, not a backlog
    ++dropped_;
    --size_;
  }
  q.push_back(std::move(m));
  ++size_;
}

std::shared_ptr<const Message> FairQueue::pop() {
  if (size_ == 0) return nullptr;
  auto it = queues_.upper_bound(next_);
  for (std::size_t tries = 0; tries <= queues_.size(); ++tries) {
    if (it == queues_.end()) it = queues_.begin();
    if (!it->second.empty()) {
      auto f = std::move(it->second.front());
      it->second.pop_front();
      --size_;
      next_ = it->first;
      return f;
    }
    ++it;
  }
  return nullptr;
}

void FairQueue::erase(std::uint32_t channel) {
  const auto it = queues_.find(channel);
  if (it == queues_.end()) return;
  size_ -= it->second.size();
  queues_.erase(it);
}

}  // namespace duet::view
