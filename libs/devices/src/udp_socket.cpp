// SPDX-License-Identifier: Apache-2.0
#include "duet/dev/udp_socket.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "duet/error.hpp"

namespace duet::dev {

Endpoint Endpoint::parse(const std::string& host, std::uint16_t port, const std::string& what) {
  Endpoint e;
  e.addr.sin_family = AF_INET;
  e.addr.sin_port = htons(port);
  const std::string h = host.empty() ? "0.0.0.0" : host;
  DUET_THROW_UNLESS(ConfigError, inet_pton(AF_INET, h.c_str(), &e.addr.sin_addr) == 1, what, ": '", host,
                    "' is not an IPv4 address");
  return e;
}

Endpoint Endpoint::parse(const std::string& host_port, const std::string& what) {
  const auto colon = host_port.rfind(':');
  DUET_THROW_UNLESS(ConfigError, colon != std::string::npos, what, ": '", host_port, "', expected ADDRESS:PORT");
  const std::string port = host_port.substr(colon + 1);
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  DUET_THROW_UNLESS(ConfigError, !port.empty() && *end == 0 && p > 0 && p <= 65535, what, ": port '", port,
                    "', expected 1..65535");
  return parse(host_port.substr(0, colon), static_cast<std::uint16_t>(p), what);
}

std::string Endpoint::to_string() const {
  char b[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, b, sizeof b);
  return std::string(b) + ":" + std::to_string(port());
}

void Endpoint::format(char* out, std::size_t n) const noexcept {
  char b[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, b, sizeof b);
  std::snprintf(out, n, "%s:%u", b, static_cast<unsigned>(port()));
}

UdpSocket::UdpSocket(const Endpoint& local, bool reuse) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  DUET_THROW_UNLESS(Error, fd_ >= 0, "socket: ", std::strerror(errno));
  const int one = 1;
  if (reuse) setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.addr), sizeof local.addr) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw Error("cannot bind UDP " + local.to_string() + ": " + std::strerror(e));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpSocket::join_multicast(const std::string& group, const std::string& iface) {
  ip_mreq m{};
  DUET_THROW_UNLESS(ConfigError, inet_pton(AF_INET, group.c_str(), &m.imr_multiaddr) == 1, "multicast group '", group,
                    "' is not an IPv4 address");
  m.imr_interface.s_addr = htonl(INADDR_ANY);
  if (!iface.empty())
    DUET_THROW_UNLESS(ConfigError, inet_pton(AF_INET, iface.c_str(), &m.imr_interface) == 1, "interface '", iface,
                      "' is not an IPv4 address");
  DUET_THROW_UNLESS(Error, setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) == 0, "cannot join ", group, ": ",
                    std::strerror(errno));
}

Endpoint UdpSocket::local() const {
  Endpoint e;
  socklen_t len = sizeof e.addr;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&e.addr), &len);
  return e;
}

namespace {
long receive_ready(int fd, std::uint8_t* buf, std::size_t cap, Endpoint* from) noexcept {
  sockaddr_in src{};
  socklen_t len = sizeof src;
  // MSG_TRUNC: the return value is the datagram's real length, so an oversize datagram is seen as such.
  const ssize_t n = ::recvfrom(fd, buf, cap, MSG_TRUNC | MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&src), &len);
  if (n < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  if (from) from->addr = src;
  return static_cast<long>(n);
}
}  // namespace

long UdpSocket::receive(std::uint8_t* buf, std::size_t cap, int timeout_ms, Endpoint* from) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  return receive_ready(fd_, buf, cap, from);
}

long UdpSocket::receive_until(std::uint8_t* buf, std::size_t cap, std::int64_t deadline_ns, Endpoint* from) noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const std::int64_t left = deadline_ns - (static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec);
  if (left <= 0) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return 0;
    return receive_ready(fd_, buf, cap, from);
  }
  const timespec ts{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
  pollfd p{fd_, POLLIN, 0};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r == 0) return 0;
  if (r < 0) return errno == EINTR ? 0 : -1;
  return receive_ready(fd_, buf, cap, from);
}

bool UdpSocket::send(const std::uint8_t* buf, std::size_t n, const Endpoint& to) noexcept {
  return ::sendto(fd_, buf, n, 0, reinterpret_cast<const sockaddr*>(&to.addr), sizeof to.addr) == static_cast<ssize_t>(n);
}

}  // namespace duet::dev
