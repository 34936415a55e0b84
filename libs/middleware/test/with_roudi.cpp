// SPDX-License-Identifier: Apache-2.0
// duet_with_roudi CMD [ARGS...] — runs CMD beside iceoryx's RouDi, for the shared-memory tests: starts iox-roudi
// unless one already answers on this host, waits until it does, runs CMD, stops the RouDi it started (after CMD,
// whose processes RouDi would otherwise SIGTERM) and exits with CMD's status. The tests that use it share the
// ctest resource lock "iceoryx": one RouDi per host.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "duet/mw/shared_memory.hpp"

namespace {

pid_t run(char** argv) {
  const pid_t pid = fork();
  if (pid == 0) {
    execvp(argv[0], argv);
    std::fprintf(stderr, "duet_with_roudi: cannot run %s\n", argv[0]);
    _exit(127);
  }
  return pid;
}

int status_of(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: duet_with_roudi CMD [ARGS...]\n");
    return 2;
  }
  pid_t roudi = -1;
  if (!duet::mw::roudi_running()) {
    char* r[] = {const_cast<char*>("iox-roudi"), const_cast<char*>("--log-level"), const_cast<char*>("warning"), nullptr};
    roudi = run(r);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!duet::mw::roudi_running()) {
      int st = 0;
      if (waitpid(roudi, &st, WNOHANG) == roudi || std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "duet_with_roudi: iox-roudi did not come up (is the iceoryx package installed?)\n");
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } else {
    std::fprintf(stderr, "duet_with_roudi: using the RouDi already running on this host\n");
  }
  int st = 0;
  const pid_t cmd = run(argv + 1);
  waitpid(cmd, &st, 0);
  if (roudi > 0) {
    kill(roudi, SIGTERM);
    int rs = 0;
    waitpid(roudi, &rs, 0);
  }
  return status_of(st);
}
