// SPDX-License-Identifier: Apache-2.0
#pragma once
// Waiting on a condition instead of sleeping: polls `cond` every millisecond until it holds or `timeout_s` passes.
#include <chrono>
#include <thread>

namespace duet::testing {

template <typename F>
bool eventually(F&& cond, double timeout_s = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!cond()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace duet::testing
