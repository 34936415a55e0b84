// SPDX-License-Identifier: Apache-2.0
#pragma once
// Percentiles of a benchmark's samples (p50, p99, max), as every `duet bench` prints them.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace duet::bench {

struct Stats {
  double p50{0}, p99{0}, max{0};
  std::size_t n{0};
};

inline Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
  s.max = v.back();
  return s;
}

}  // namespace duet::bench
