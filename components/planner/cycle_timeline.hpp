// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where a planner cycle's state → command time goes, cycle by cycle (DUET_PLANNER_TIMELINE=FILE): for every
// subsystem, its state's stamp, when that sample reached this process (the middleware's listener thread) and when
// the command computed from it was written; for the cycle, when the loop woke and when the step ended. All on
// CLOCK_MONOTONIC (a stamp is wall time: converted with the offset read at start — one host, one clock). Kept in
// memory preallocated (the newest `capacity` cycles, no allocation per cycle) and written as CSV when the planner
// stops; `duet bench components --timeline 1` reads it and prints the median of each segment. A diagnosis, off by
// default: without the variable nothing is recorded.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace duet::components {

class CycleTimeline {
 public:
  CycleTimeline(std::size_t subsystems, std::size_t capacity, std::string path);
  /// From DUET_PLANNER_TIMELINE (empty or unset: none).
  static std::unique_ptr<CycleTimeline> from_environment(std::size_t subsystems);

  /// A sample of subsystem `i` reached this process (called from the vendor's thread).
  void arrived(std::size_t i) noexcept;
  /// The loop took subsystem `i`'s sample stamped `stamp_wall_ns` for this cycle.
  void taken(std::size_t i, std::int64_t stamp_wall_ns) noexcept;
  void woke(std::int64_t mono_ns) noexcept { row()[0] = mono_ns; }
  void stepped(std::int64_t mono_ns) noexcept { row()[1] = mono_ns; }
  /// Subsystem `i`'s command of this cycle was written.
  void wrote(std::size_t i, std::int64_t mono_ns) noexcept { row()[2 + 3 * i + 2] = mono_ns; }
  /// The cycle ran the step (a settling or refused cycle is not kept).
  void commit() noexcept;
  /// Writes the kept cycles, oldest first, with a header naming each subsystem's columns. Throws on an I/O error.
  void write(const std::vector<std::string>& names) const;
  const std::string& path() const { return path_; }

 private:
  // One slot more than the cycles kept: the cycle being recorded never overwrites the oldest kept one.
  std::int64_t* row() noexcept { return &rows_[(next_ % (capacity_ + 1)) * width_]; }
  std::size_t n_, width_, capacity_;
  std::string path_;
  std::int64_t wall_minus_mono_;
  std::vector<std::int64_t> rows_;
  std::unique_ptr<std::atomic<std::int64_t>[]> last_arrival_;
  std::size_t next_{0}, kept_{0};
};

}  // namespace duet::components
