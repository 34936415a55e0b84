// SPDX-License-Identifier: Apache-2.0
// Compiled as C++17 (websocketpp 0.8.2 does not build as C++20); see ws_server.hpp.
#include "duet/view/ws_server.hpp"

#include <algorithm>
#include <map>
#include <vector>
#include <stdexcept>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace duet::view {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

struct WsServer::Impl {
  asio::io_context io;
  Server server;
  Handlers h;
  std::vector<std::string> subprotocols;
  std::map<std::uint64_t, Handle> clients;
  std::map<const void*, std::uint64_t> ids;
  std::uint64_t next{1};
  Limits limits;
  std::vector<Handle> connections;  // every accepted TCP connection (HTTP and handshakes included) until it is gone
  std::uint64_t refused{0};
  asio::ip::tcp::endpoint where;
  bool listening{false}, shut{false};

  // At the connection limit the listening socket is closed (new connections are refused by the kernel), and opened
  // again when a connection has gone: accept() never runs at the descriptor limit (where it failed in a loop and
  // spun a core), and an idle flood holds at most max_connections descriptors.
  void listen_again() {
    if (shut || listening || live() >= limits.max_connections) return;
    websocketpp::lib::error_code ec;
    server.listen(where, ec);
    if (!ec) server.start_accept(ec);
    listening = !ec;
  }
  void stop_listening() {
    websocketpp::lib::error_code ec;
    server.stop_listening(ec);
    listening = false;
  }

  std::size_t live() {
    connections.erase(std::remove_if(connections.begin(), connections.end(), [](const Handle& c) { return c.expired(); }),
                      connections.end());  // (C++17: no std::erase_if)
    return connections.size();
  }

  std::string refusal(const Server::connection_ptr& con, bool websocket) const {
    if (!h.admit) return "";
    return h.admit({con->get_resource(), con->get_request_header("Origin"), websocket});
  }

  std::uint64_t id_of(const Handle& hdl) const {
    const auto it = ids.find(hdl.lock().get());
    return it == ids.end() ? 0 : it->second;
  }
  void forget(const Handle& hdl) {
    const std::uint64_t id = id_of(hdl);
    if (id == 0) return;
    ids.erase(hdl.lock().get());
    clients.erase(id);
    if (h.on_close) h.on_close(id);
  }
};

WsServer::WsServer(const std::string& bind, std::uint16_t port, std::vector<std::string> subprotocols, Handlers h,
                   long pong_timeout_ms, Limits limits)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.h = std::move(h);
  m.limits = limits;
  m.subprotocols = std::move(subprotocols);
  m.server.clear_access_channels(websocketpp::log::alevel::all);
  m.server.clear_error_channels(websocketpp::log::elevel::all);
  m.server.init_asio(&m.io);
  m.server.set_reuse_addr(true);
  m.server.set_pong_timeout(pong_timeout_ms);
  // A message is refused by its header's length, before a byte of it is buffered or parsed (websocketpp's default,
  // 32 MB, let 16 clients push the view to 863 MB).
  m.server.set_max_message_size(limits.max_message_bytes);
  m.server.set_max_http_body_size(limits.max_message_bytes);
  m.server.set_open_handshake_timeout(5000);  // an idle connection that never finishes its handshake is closed
  // The connection limit at accept: an idle flood cannot take the descriptors the view and its DDS need (at the
  // descriptor limit, accept() failing in a loop spun a core).
  m.server.set_tcp_post_init_handler([&m](Handle hdl) {
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = m.server.get_con_from_hdl(hdl, ec);
    if (ec || !con) return;
    m.connections.push_back(hdl);
    if (m.live() >= m.limits.max_connections) {
      ++m.refused;
      m.stop_listening();
    }
  });
  m.server.set_validate_handler([&m](Handle hdl) {
    Server::connection_ptr con = m.server.get_con_from_hdl(hdl);
    if (const std::string why = m.refusal(con, true); !why.empty()) {
      con->set_status(websocketpp::http::status_code::forbidden, why);
      return false;
    }
    for (const std::string& p : con->get_requested_subprotocols())
      for (const std::string& ours : m.subprotocols)
        if (p == ours) {
          con->select_subprotocol(p);
          return true;
        }
    con->set_status(websocketpp::http::status_code::bad_request);
    return false;
  });
  m.server.set_open_handler([&m](Handle hdl) {
    const std::uint64_t id = m.next++;
    m.clients[id] = hdl;
    m.ids[hdl.lock().get()] = id;
    if (m.h.on_open) m.h.on_open(id);
  });
  m.server.set_close_handler([&m](Handle hdl) { m.forget(hdl); });
  m.server.set_fail_handler([&m](Handle hdl) { m.forget(hdl); });
  m.server.set_pong_timeout_handler([&m](Handle hdl, std::string) {
    websocketpp::lib::error_code ec;
    m.server.close(hdl, websocketpp::close::status::policy_violation, "no pong: the client is not reading", ec);
  });
  m.server.set_message_handler([&m](Handle hdl, Server::message_ptr msg) {
    const std::uint64_t id = m.id_of(hdl);
    if (id && m.h.on_message) m.h.on_message(id, msg->get_payload(), msg->get_opcode() == websocketpp::frame::opcode::binary);
  });
  m.server.set_http_handler([&m](Handle hdl) {
    Server::connection_ptr con = m.server.get_con_from_hdl(hdl);
    if (const std::string why = m.refusal(con, false); !why.empty()) {
      con->set_status(websocketpp::http::status_code::forbidden);
      con->set_body(why + "\n");
      return;
    }
    std::string path = con->get_resource(), body, type;
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (m.h.on_http && m.h.on_http(path, body, type)) {
      con->replace_header("Content-Type", type);
      con->set_status(websocketpp::http::status_code::ok);
      con->set_body(body);
    } else {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found\n");
    }
  });
  asio::error_code ec;
  const asio::ip::address addr = asio::ip::make_address(bind, ec);
  if (ec) throw std::runtime_error("'" + bind + "' is not an IP address");
  websocketpp::lib::error_code wec;
  m.where = asio::ip::tcp::endpoint(addr, port);
  m.server.listen(m.where, wec);
  if (wec) throw std::runtime_error("cannot listen on " + bind + ":" + std::to_string(port) + ": " + wec.message());
  m.server.start_accept(wec);
  if (wec) throw std::runtime_error("cannot accept on " + bind + ":" + std::to_string(port) + ": " + wec.message());
  m.listening = true;
}

WsServer::~WsServer() {
  if (!impl_) return;
  impl_->h = {};
  shutdown("stopping");
}

void WsServer::poll_for(std::chrono::milliseconds d) {
  impl_->io.restart();
  impl_->io.run_for(d);
  impl_->listen_again();
}

bool WsServer::send(std::uint64_t client, const std::string& payload, bool binary) {
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return false;
  websocketpp::lib::error_code ec;
  impl_->server.send(it->second, payload, binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text, ec);
  return !ec;
}

std::size_t WsServer::buffered(std::uint64_t client) const {
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return 0;
  websocketpp::lib::error_code ec;
  Server::connection_ptr con = impl_->server.get_con_from_hdl(it->second, ec);
  return ec || !con ? 0 : con->get_buffered_amount();
}

std::size_t WsServer::connections() { return impl_->live(); }
std::uint64_t WsServer::refused_connections() const { return impl_->refused; }

void WsServer::post(std::function<void()> f) { asio::post(impl_->io, std::move(f)); }

void WsServer::ping_all() {
  for (const auto& [id, hdl] : impl_->clients) {
    websocketpp::lib::error_code ec;
    impl_->server.ping(hdl, "duet", ec);
  }
}

void WsServer::close(std::uint64_t client, const std::string& reason) {
  const auto it = impl_->clients.find(client);
  if (it == impl_->clients.end()) return;
  websocketpp::lib::error_code ec;
  impl_->server.close(it->second, websocketpp::close::status::going_away, reason, ec);
}

void WsServer::shutdown(const std::string& reason) {
  impl_->shut = true;
  websocketpp::lib::error_code ec;
  impl_->server.stop_listening(ec);
  for (const auto& [id, hdl] : impl_->clients) impl_->server.close(hdl, websocketpp::close::status::going_away, reason, ec);
  impl_->io.restart();
  impl_->io.run_for(std::chrono::milliseconds(100));
}

}  // namespace duet::view
