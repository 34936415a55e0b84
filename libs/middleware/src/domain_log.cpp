// SPDX-License-Identifier: Apache-2.0
#include "duet/mw/domain_log.hpp"

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <unistd.h>

namespace duet::mw {

void note_domain_use(int domain) noexcept {
  const char* path = std::getenv("DUET_DOMAIN_LOG");
  if (path == nullptr || *path == '\0') return;
  const char* test = std::getenv("DUET_TEST_NAME");
  // Two tests on one domain collide only inside one network namespace: its inode tells them apart.
  char ns[64] = "?";
  const ssize_t n = readlink("/proc/self/ns/net", ns, sizeof ns - 1);
  ns[n > 0 ? n : 1] = '\0';
  char line[256];
  const int len = std::snprintf(line, sizeof line, "%d %s %s %d\n", domain, ns, (test && *test) ? test : "-",
                                static_cast<int>(getpid()));
  if (len <= 0 || static_cast<std::size_t>(len) >= sizeof line) return;
  const int fd = open(path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;  // a diagnostic: never a reason to refuse a participant
  [[maybe_unused]] const ssize_t w = write(fd, line, static_cast<std::size_t>(len));
  close(fd);
}

}  // namespace duet::mw
