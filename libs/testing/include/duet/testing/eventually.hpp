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

/// Takes samples from a Duet subscriber (anything with wait_for_data(ns) and take(T&)) until one satisfies `done`
/// or `timeout_s` passes; returns that sample, or a default-constructed one on timeout (test it with a field the
/// predicate sets, e.g. a health `state`).
template <typename T, typename Subscriber, typename F>
T wait_for_sample(Subscriber& sub, F&& done, double timeout_s) {
  T s{};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end)
    while (sub.wait_for_data(20000000) && sub.take(s))
      if (done(s)) return s;
  return T{};
}

}  // namespace duet::testing
