// SPDX-License-Identifier: Apache-2.0
#include "duet/view/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <ostream>
#include <regex>
#include <set>
#include <cstring>
#include <sstream>

#include "duet/bag/schema.hpp"
#include "duet/error.hpp"
#include "duet/view/fair_queue.hpp"
#include "duet/view/protocol.hpp"
#include "duet/view/ws_server.hpp"

namespace duet::view {
namespace {

std::int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

struct Client {
  std::uint64_t id;
  FairQueue queue;
  std::map<std::uint32_t, std::uint32_t> sub_of_channel;  // channel → subscription id
  std::map<std::uint32_t, std::uint32_t> channel_of_sub;
  std::set<std::string> parameter_updates;
  std::uint64_t sent{0};
  Client(std::uint64_t i, std::size_t per_channel) : id(i), queue(per_channel) {}
};

struct Topic {
  Channel channel;
  mw::TypeId type{};
  std::unique_ptr<mw::SerializedSubscriber> sub;
  std::int64_t last_seen_ns{0};   // a writer was last listed by discovery then
  std::int64_t min_interval_ns{0}, last_forward_ns{0};
};

class Bridge {
 public:
  Bridge(const ViewOptions& o, std::ostream& log) : o_(o), log_(log) {
    if (!o.topics_regex.empty()) {
      try {
        regex_ = std::regex(o.topics_regex);
      } catch (const std::regex_error& e) {
        throw ConfigError("--topics: '" + o.topics_regex + "' is not a regular expression (" + e.what() + ")");
      }
    }
    participant_ = mw::Participant::create(o.dds);
    WsServer::Handlers h;
    h.on_open = [this](std::uint64_t c) { open(c); };
    h.on_close = [this](std::uint64_t c) { clients_.erase(c); };
    h.on_message = [this](std::uint64_t c, const std::string& payload, bool binary) { on_message(c, payload, binary); };
    h.on_http = [this](const std::string& path, std::string& body, std::string& type) { return http(path, body, type); };
    try {
      server_ = std::make_unique<WsServer>(o.bind, o.port, std::vector<std::string>{kSubprotocol, kSubprotocolSdk}, std::move(h));
    } catch (const std::runtime_error& e) {
      throw Error(std::string("duet view: ") + e.what());
    }
    session_ = std::to_string(wall_ns());
  }

  ViewSummary run(const std::atomic<bool>& stop) {
    log_ << "view: Foxglove WebSocket on ws://" << o_.bind << ":" << o_.port << " (" << mw::backend_name(participant_->backend())
         << " domain " << participant_->domain() << ")" << (o_.www_dir.empty() ? "" : ", page on http://" + o_.bind + ":" +
                                                                                       std::to_string(o_.port) + "/")
         << std::endl;
    const std::int64_t t0 = mono_ns();
    std::int64_t last_discovery = 0, last_time = 0, last_status = t0, last_ping = t0;
    std::uint64_t last_sent = 0;
    while (!stop && (o_.duration_s < 0 || static_cast<double>(mono_ns() - t0) * 1e-9 < o_.duration_s)) {
      server_->poll_for(std::chrono::milliseconds(2));
      const std::int64_t now = mono_ns();
      if (now - last_ping > 3000000000) {  // a client that does not answer within 10 s is closed (a dead peer)
        last_ping = now;
        server_->ping_all();
      }
      if (now - last_discovery > 100000000) {
        last_discovery = now;
        discover(now);
      }
      if (now - last_time > 100000000) {  // the `time` capability: the clock the receive stamps come from
        last_time = now;
        const std::string t = time_message(wall_ns());
        for (auto& [k, c] : clients_) send(*c, t, true);
      }
      for (auto& [k, c] : clients_) flush(*c);
      if (o_.status_period_s > 0 && static_cast<double>(now - last_status) * 1e-9 >= o_.status_period_s) {
        const double dt = static_cast<double>(now - last_status) * 1e-9;
        log_ << "view: " << clients_.size() << " client(s), " << topics_.size() << " channel(s), "
             << static_cast<std::uint64_t>(static_cast<double>(summary_.sent - last_sent) / dt) << " msg/s out, dropped "
             << dropped() << std::endl;
        last_sent = summary_.sent;
        last_status = now;
      }
    }
    for (auto& [t, topic] : topics_) topic.sub.reset();  // no callback after this point
    server_->shutdown("duet view stopping");
    {
      std::lock_guard<std::mutex> lock(m_);
      std::vector<double> v(latency_us_.begin(), latency_us_.begin() + static_cast<std::ptrdiff_t>(std::min(latency_n_, latency_us_.size())));
      std::sort(v.begin(), v.end());
      if (!v.empty()) {
        summary_.latency_p50_us = v[v.size() / 2];
        summary_.latency_p99_us = v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
        summary_.latency_max_us = v.back();
      }
      summary_.received = received_;
    }
    summary_.dropped = dropped();
    summary_.channels = topics_.size();
    return summary_;
  }

 private:
  std::uint64_t dropped() const {
    std::uint64_t d = 0;
    for (const auto& [k, c] : clients_) d += c->queue.dropped();
    return d;
  }

  void open(std::uint64_t id) {
    auto c = std::make_unique<Client>(id, o_.queue_per_channel);
    std::vector<std::string> caps = {"time", "parameters", "parametersSubscribe", "assets"};
    send(*c, server_info("duet view", caps, session_), false);
    std::vector<Channel> chans;
    for (const auto& [t, topic] : topics_) chans.push_back(topic.channel);
    send(*c, advertise(chans), false);
    clients_[id] = std::move(c);
    summary_.clients_max = std::max(summary_.clients_max, clients_.size());
  }

  // Control messages too respect the client's budget (twice the data budget): a client that stopped reading
  // cannot grow the server's memory with time messages either.
  void send(Client& c, const std::string& payload, bool binary) {
    if (server_->buffered(c.id) < 2 * o_.send_buffer_bytes) server_->send(c.id, payload, binary);
  }

  void on_message(std::uint64_t id, const std::string& payload, bool binary) {
    const auto it = clients_.find(id);
    if (it == clients_.end()) return;
    Client& c = *it->second;
    if (binary) {
      send(c, status(2, "binary client messages (clientPublish, services) are not supported"), false);
      return;
    }
    const ClientOp op = parse_client(payload);
    switch (op.kind) {
      case ClientOp::Kind::kSubscribe:
        for (const auto& [sub, channel] : op.subscriptions) {
          const bool known = std::any_of(topics_.begin(), topics_.end(), [&](const auto& t) { return t.second.channel.id == channel; });
          if (!known || c.channel_of_sub.count(sub) || c.sub_of_channel.count(channel)) {
            send(c, status(1, "subscription " + std::to_string(sub) + " to channel " + std::to_string(channel) +
                                  (known ? ": id or channel already subscribed" : ": no such channel")),
                 false);
            continue;
          }
          c.channel_of_sub[sub] = channel;
          c.sub_of_channel[channel] = sub;
        }
        break;
      case ClientOp::Kind::kUnsubscribe:
        for (const std::uint32_t sub : op.subscription_ids) {
          const auto s = c.channel_of_sub.find(sub);
          if (s == c.channel_of_sub.end()) continue;
          c.queue.erase(s->second);
          c.sub_of_channel.erase(s->second);
          c.channel_of_sub.erase(s);
        }
        break;
      case ClientOp::Kind::kGetParameters:
        send(c, parameter_values(parameters(op.parameter_names), op.request_id), false);
        break;
      case ClientOp::Kind::kSubscribeParameters:
        for (const auto& n : op.parameter_names) c.parameter_updates.insert(n);
        break;
      case ClientOp::Kind::kUnsubscribeParameters:
        for (const auto& n : op.parameter_names) c.parameter_updates.erase(n);
        if (op.parameter_names.empty()) c.parameter_updates.clear();
        break;
      case ClientOp::Kind::kUnknown:
        send(c, status(1, "operation '" + op.op + "' is not supported by duet view"), false);
        break;
      case ClientOp::Kind::kInvalid:
        send(c, status(2, "malformed message: " + op.error), false);
        break;
    }
  }

  std::vector<std::pair<std::string, std::string>> parameters(const std::vector<std::string>& names) const {
    std::vector<std::pair<std::string, std::string>> out;
    const bool all = names.empty();
    const bool want = all || std::find(names.begin(), names.end(), "/robot_description") != names.end();
    if (want && !o_.robot_description.empty()) out.emplace_back("/robot_description", nlohmann_quote(o_.robot_description));
    return out;
  }
  static std::string nlohmann_quote(const std::string& s) {
    std::string out = "\"";
    for (const unsigned char ch : s) {
      if (ch == '"') out += "\\\"";
      else if (ch == '\\') out += "\\\\";
      else if (ch == '\n') out += "\\n";
      else if (ch == '\r') out += "\\r";
      else if (ch == '\t') out += "\\t";
      else if (ch < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", ch);
        out += b;
      } else out += static_cast<char>(ch);
    }
    return out + "\"";
  }

  bool http(std::string path, std::string& body, std::string& type) const {
    if (o_.www_dir.empty()) return false;
    if (path == "/") path = "/index.html";
    if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos) return false;  // nothing outside the page
    std::ifstream in(o_.www_dir + path, std::ios::binary);
    if (!in) return false;
    std::ostringstream b;
    b << in.rdbuf();
    body = b.str();
    const auto ends = [&](const char* e) {
      return path.size() >= std::strlen(e) && path.compare(path.size() - std::strlen(e), std::string::npos, e) == 0;
    };
    type = ends(".html") ? "text/html; charset=utf-8" : ends(".js") ? "text/javascript" : ends(".css") ? "text/css"
         : ends(".json") ? "application/json" : "application/octet-stream";
    return true;
  }

  bool wanted(const std::string& topic) const { return o_.topics_regex.empty() || std::regex_search(topic, regex_); }

  void discover(std::int64_t now) {
    std::vector<Channel> added;
    for (const mw::EndpointInfo& e : participant_->endpoints()) {
      if (!e.is_writer || !wanted(e.topic)) continue;
      mw::TypeId type;
      if (!mw::type_from_name(e.type, type)) continue;
      auto it = topics_.find(e.topic);
      if (it != topics_.end()) {
        it->second.last_seen_ns = now;
        continue;
      }
      Topic& t = topics_[e.topic];
      t.type = type;
      t.last_seen_ns = now;
      t.channel = {next_channel_++, e.topic, bag::kMessageEncoding, mw::type_name(type), bag::duet_idl_text(), bag::kSchemaEncoding};
      if (const auto th = o_.throttle_hz.find(e.topic); th != o_.throttle_hz.end())
        t.min_interval_ns = static_cast<std::int64_t>(1e9 / th->second);
      // Best effort, keep-last: a viewer wants the newest samples; nothing here may push back on a publisher.
      const mw::Qos q{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 16, 0, 0};
      t.sub = std::make_unique<mw::SerializedSubscriber>(*participant_, type, e.topic, q);
      mw::SerializedSubscriber* raw = t.sub.get();
      const std::uint32_t id = t.channel.id;
      Topic* tp = &t;
      t.sub->on_data([this, raw, id, tp] {
        mw::SerializedSample s;
        while (raw->take(s)) {
          const std::int64_t m = mono_ns();
          if (tp->min_interval_ns > 0 && m - tp->last_forward_ns < tp->min_interval_ns) continue;  // throttled
          tp->last_forward_ns = m;
          auto msg = std::make_shared<Message>();
          msg->channel = id;
          msg->receive_wall_ns = wall_ns();
          msg->receive_mono_ns = m;
          msg->bytes.assign(reinterpret_cast<const char*>(s.bytes.data()), s.bytes.size());
          {
            std::lock_guard<std::mutex> lock(m_);
            ++received_;
          }
          server_->post([this, msg] { dispatch(msg); });
        }
      });
      added.push_back(t.channel);
      log_ << "view: + " << e.topic << " (" << e.type << ") as channel " << id << std::endl;
    }
    if (!added.empty())
      for (auto& [k, c] : clients_) send(*c, advertise(added), false);
    // Topics whose writers are gone for 2 s: unadvertised (a topic that comes back gets a new channel id).
    std::vector<std::uint32_t> gone;
    for (auto it = topics_.begin(); it != topics_.end();) {
      if (now - it->second.last_seen_ns > 2000000000) {
        gone.push_back(it->second.channel.id);
        log_ << "view: - " << it->first << std::endl;
        it->second.sub.reset();
        it = topics_.erase(it);
      } else {
        ++it;
      }
    }
    if (!gone.empty())
      for (auto& [k, c] : clients_) {
        for (const std::uint32_t ch : gone) {
          c->queue.erase(ch);
          if (const auto s = c->sub_of_channel.find(ch); s != c->sub_of_channel.end()) {
            c->channel_of_sub.erase(s->second);
            c->sub_of_channel.erase(s);
          }
        }
        send(*c, unadvertise(gone), false);
      }
  }

  // On the I/O thread as soon as DDS hands a sample over: queued per client, and sent at once when the client's
  // budget allows (the periodic flush only catches up with clients that were over it).
  void dispatch(const std::shared_ptr<const Message>& m) {
    for (auto& [k, c] : clients_)
      if (c->sub_of_channel.count(m->channel)) {
        c->queue.push(m);
        flush(*c);
      }
  }

  void flush(Client& c) {
    std::string frame;
    while (!c.queue.empty() && server_->buffered(c.id) < o_.send_buffer_bytes) {
      const auto m = c.queue.pop();
      const auto s = c.sub_of_channel.find(m->channel);
      if (s == c.sub_of_channel.end()) continue;
      message_data(s->second, m->receive_wall_ns, reinterpret_cast<const std::uint8_t*>(m->bytes.data()), m->bytes.size(), frame);
      server_->send(c.id, frame, true);
      ++c.sent;
      ++summary_.sent;
      latency_us_[latency_n_++ % latency_us_.size()] = static_cast<double>(mono_ns() - m->receive_mono_ns) * 1e-3;
    }
  }

  const ViewOptions& o_;
  std::ostream& log_;
  std::regex regex_;
  std::unique_ptr<mw::Participant> participant_;
  std::unique_ptr<WsServer> server_;
  std::string session_;
  std::map<std::uint64_t, std::unique_ptr<Client>> clients_;
  std::map<std::string, Topic> topics_;
  std::uint32_t next_channel_{1};
  std::mutex m_;
  std::uint64_t received_{0};
  std::vector<double> latency_us_ = std::vector<double>(65536, 0.0);  // written and read on the I/O thread only
  std::size_t latency_n_{0};
  ViewSummary summary_;
};

}  // namespace

ViewSummary run_view(const ViewOptions& o, const std::atomic<bool>& stop, std::ostream& log) {
  Bridge b(o, log);
  return b.run(stop);
}

}  // namespace duet::view
