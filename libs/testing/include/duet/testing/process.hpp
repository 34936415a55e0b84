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

namespace duet::testing {

/// A child process running alongside the test: its stdout is read line by line so the test can wait for a
/// condition ("MATCHED", "READY") instead of sleeping. Killed (SIGKILL) on destruction if still running.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int pid() const { return pid_; }
  /// Waits until a stdout line contains `text`; false on timeout or exit.
  bool wait_for_output(const std::string& text, double timeout_s);
  /// Waits for exit; returns the exit status (128 + signal), or -1 on timeout.
  int wait(double timeout_s);
  void send_signal(int sig);
  /// Everything read from stdout and stderr so far.
  const std::string& output();

 private:
  void pump(int timeout_ms);
  int pid_{-1};
  int out_fd_{-1};
  int status_{-1};
  bool exited_{false};
  std::string output_;
};

}  // namespace duet::testing
