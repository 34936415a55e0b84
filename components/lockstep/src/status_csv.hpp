// SPDX-License-Identifier: Apache-2.0
#pragma once
// A planner's TaskStatus stream as CSV, one row per published status: time, sequence, state, phase, the worst
// primitive error, each primitive's error as name=value, x_r and x_a, the reason. Numbers with 17 significant
// digits, so two runs compare byte for byte exactly when their doubles do.
#include <cstdio>
#include <string>

#include "duet/mw/messages.hpp"

namespace duet::lockstep {

class StatusCsv {
 public:
  /// Creates (truncates) `path` and writes the header. Throws Error naming the file.
  explicit StatusCsv(const std::string& path);
  ~StatusCsv();
  StatusCsv(const StatusCsv&) = delete;
  StatusCsv& operator=(const StatusCsv&) = delete;
  void write(double t_s, const mw::TaskStatus& s);
  /// Flushes and closes; throws Error when the file could not be written completely.
  void close();

 private:
  std::string path_;
  std::FILE* f_{nullptr};
};

}  // namespace duet::lockstep
