// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs a real executable for integration tests: feeds stdin, collects stdout/stderr and the exit status.
#include <string>
#include <vector>

namespace duet::testing {

struct ProcessResult {
  int exit_code{-1};  ///< exit status, or 128 + signal
  std::string out;
  std::string err;
};

/// Runs argv[0] (PATH lookup) with `input` on stdin; waits at most `timeout_s` seconds, then kills it
/// (exit_code = 128 + SIGKILL).
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& input = "", double timeout_s = 60);

}  // namespace duet::testing
