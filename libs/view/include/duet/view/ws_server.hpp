// SPDX-License-Identifier: Apache-2.0
#pragma once
// The WebSocket + HTTP transport of `duet view`, behind a plain interface: clients are numbers, messages strings.
// Its implementation is the only code that sees websocketpp and asio (they compile as C++17 only, Debian 12's
// websocketpp 0.8.2); this header is valid C++17 and C++20. Single-threaded: every handler runs inside poll_for(),
// and post() is how other threads hand work to it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace duet::view {

/// Bounds on what a client may cost before anything it sent is parsed.
struct WsLimits {
  std::size_t max_message_bytes{65536};  ///< a larger WebSocket message (or HTTP body) closes the connection
  std::size_t max_connections{64};       ///< TCP connections at once (handshakes included); at the limit the server
                                         ///< stops listening until one has gone
};

class WsServer {
 public:
  /// What a client asked for, before it is admitted (a WebSocket upgrade or an HTTP GET).
  struct Request {
    std::string resource;  ///< path and query, as sent
    std::string origin;    ///< the Origin header ("" when absent: not a browser)
    bool websocket{false};
  };
  using Limits = WsLimits;
  struct Handlers {
    std::function<void(std::uint64_t client)> on_open, on_close;
    std::function<void(std::uint64_t client, const std::string& payload, bool binary)> on_message;
    /// An HTTP GET of `path`: fill body and content type and return true, or false for 404.
    std::function<bool(const std::string& path, std::string& body, std::string& content_type)> on_http;
    /// Every request first: "" admits it, anything else refuses it with 403 and that text.
    std::function<std::string(const Request&)> admit;
  };
  /// Listens on bind:port for WebSocket connections that offer one of `subprotocols` (others are refused with 400)
  /// and for plain HTTP. A client that does not answer pings within `pong_timeout_ms` is closed (a dead peer).
  /// Throws std::runtime_error when the address is bad or the port is taken.
  WsServer(const std::string& bind, std::uint16_t port, std::vector<std::string> subprotocols, Handlers h,
           long pong_timeout_ms = 10000, Limits limits = {});
  /// TCP connections open now, and how many times the limit stopped the listening.
  std::size_t connections();
  std::uint64_t refused_connections() const;
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;
  /// Runs the I/O (accepting, reading, writing, handlers) for about `d`.
  void poll_for(std::chrono::milliseconds d);
  /// Queues a message to a client; false when the client is gone.
  bool send(std::uint64_t client, const std::string& payload, bool binary);
  /// Bytes queued to a client and not yet written to its socket (0 for an unknown client).
  std::size_t buffered(std::uint64_t client) const;
  /// Runs `f` inside the next poll_for (thread-safe).
  void post(std::function<void()> f);
  void ping_all();
  void close(std::uint64_t client, const std::string& reason);
  /// Stops listening and closes every connection.
  void shutdown(const std::string& reason);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace duet::view
