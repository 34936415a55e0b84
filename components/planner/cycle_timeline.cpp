// SPDX-License-Identifier: Apache-2.0
#include "cycle_timeline.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "duet/rt/clock.hpp"

namespace duet::components {

namespace {
constexpr std::size_t kCycles = 16384;  // 16 s at 1 kHz
}

CycleTimeline::CycleTimeline(std::size_t subsystems, std::size_t capacity, std::string path)
    : n_(subsystems), width_(2 + 3 * subsystems), capacity_(std::max<std::size_t>(capacity, 1)), path_(std::move(path)),
      wall_minus_mono_(rt::wall_ns() - rt::mono_ns()), rows_((capacity_ + 1) * width_, 0),
      last_arrival_(new std::atomic<std::int64_t>[subsystems]) {
  for (std::size_t i = 0; i < n_; ++i) last_arrival_[i].store(0, std::memory_order_relaxed);
}

std::unique_ptr<CycleTimeline> CycleTimeline::from_environment(std::size_t subsystems) {
  const char* path = std::getenv("DUET_PLANNER_TIMELINE");
  if (!path || !*path) return nullptr;
  return std::make_unique<CycleTimeline>(subsystems, kCycles, path);
}

void CycleTimeline::arrived(std::size_t i) noexcept {
  if (i < n_) last_arrival_[i].store(rt::mono_ns(), std::memory_order_relaxed);
}

void CycleTimeline::taken(std::size_t i, std::int64_t stamp_wall_ns) noexcept {
  if (i >= n_) return;
  std::int64_t* r = row();
  r[2 + 3 * i] = stamp_wall_ns - wall_minus_mono_;
  r[2 + 3 * i + 1] = last_arrival_[i].load(std::memory_order_relaxed);
}

void CycleTimeline::commit() noexcept {
  const std::int64_t* done = row();
  ++next_;
  kept_ = std::min(kept_ + 1, capacity_);
  // The next cycle's row: no wake, step or writes yet; each subsystem's state the one last taken (a subsystem without
  // a new sample is computed from that one again).
  std::int64_t* r = row();
  r[0] = r[1] = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    r[2 + 3 * i] = done[2 + 3 * i];
    r[2 + 3 * i + 1] = done[2 + 3 * i + 1];
    r[2 + 3 * i + 2] = 0;
  }
}

void CycleTimeline::write(const std::vector<std::string>& names) const {
  std::ofstream out(path_);
  if (!out) throw std::runtime_error("DUET_PLANNER_TIMELINE: cannot write " + path_);
  out << "wake_ns,step_end_ns";
  for (std::size_t i = 0; i < n_; ++i) {
    const std::string& s = i < names.size() ? names[i] : "s" + std::to_string(i);
    out << ',' << s << "_stamp_ns," << s << "_arrival_ns," << s << "_written_ns";
  }
  out << '\n';
  for (std::size_t k = next_ - kept_; k < next_; ++k) {
    const std::int64_t* r = &rows_[(k % (capacity_ + 1)) * width_];
    for (std::size_t c = 0; c < width_; ++c) out << (c ? "," : "") << r[c];
    out << '\n';
  }
  if (!out) throw std::runtime_error("DUET_PLANNER_TIMELINE: writing " + path_ + " failed");
}

}  // namespace duet::components
