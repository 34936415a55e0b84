// SPDX-License-Identifier: Apache-2.0
#pragma once
// A UDP socket for device protocols (FRI, NatNet): bind, send to an address, receive with a timeout and the
// sender's address. Setup errors throw duet::Error with the address and errno text; send/receive in the loop do
// not throw or allocate.
#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace duet::dev {

/// An IPv4 endpoint. parse("127.0.0.1:49938") / parse("10.0.0.2", 1510); throws ConfigError naming `what`.
struct Endpoint {
  sockaddr_in addr{};
  static Endpoint parse(const std::string& host_port, const std::string& what);
  static Endpoint parse(const std::string& host, std::uint16_t port, const std::string& what);
  std::string to_string() const;
  /// "a.b.c.d:port" into `out` without allocating (for health text in a loop); truncated to `n`.
  void format(char* out, std::size_t n) const noexcept;
  std::uint16_t port() const { return ntohs(addr.sin_port); }
  bool operator==(const Endpoint& o) const {
    return addr.sin_addr.s_addr == o.addr.sin_addr.s_addr && addr.sin_port == o.addr.sin_port;
  }
};

class UdpSocket {
 public:
  /// Binds to `local` (port 0: any free port). `reuse`: SO_REUSEADDR (several multicast listeners).
  explicit UdpSocket(const Endpoint& local, bool reuse = false);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  /// Joins an IPv4 multicast group on the interface with address `iface` ("" = any).
  void join_multicast(const std::string& group, const std::string& iface);
  /// The bound address (with the port the kernel chose).
  Endpoint local() const;
  /// Bytes received (the datagram's full size, even when larger than `cap`: then it is truncated and must be
  /// rejected), 0 on timeout, -1 on error. `from` gets the sender.
  long receive(std::uint8_t* buf, std::size_t cap, int timeout_ms, Endpoint* from = nullptr) noexcept;
  /// The same, waiting at most until `deadline_ns` on CLOCK_MONOTONIC (µs resolution, for 1 kHz protocols).
  long receive_until(std::uint8_t* buf, std::size_t cap, std::int64_t deadline_ns, Endpoint* from = nullptr) noexcept;
  bool send(const std::uint8_t* buf, std::size_t n, const Endpoint& to) noexcept;
  int fd() const { return fd_; }

 private:
  int fd_{-1};
};

}  // namespace duet::dev
