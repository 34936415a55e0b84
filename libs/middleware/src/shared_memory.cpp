// SPDX-License-Identifier: Apache-2.0
#include "duet/mw/shared_memory.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>

namespace duet::mw {

bool roudi_running() {
  // A datagram socket connects only to a bound socket: a stale socket file left by a killed RouDi refuses.
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, kRoudiSocket, sizeof a.sun_path - 1);
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  close(fd);
  return ok;
}

std::string shared_memory_problem(const ParticipantOptions& o) {
  if (!o.shared_memory || o.backend != Backend::kCycloneDds) return "";
  if (!o.security_enclave.empty())
    return "shared memory with Cyclone DDS and DDS-Security cannot be combined: iceoryx hands samples from process to "
           "process outside the security plugins (no access control, no encryption); use Fast DDS, or UDP";
  if (!roudi_running())
    return std::string("shared memory with Cyclone DDS needs iceoryx's RouDi on this host, and none is running (no "
                       "listener at ") + kRoudiSocket + "): `duet launch` starts it for a deployment with dds.shared_memory, "
                       "or run iox-roudi";
  return "";
}

}  // namespace duet::mw
