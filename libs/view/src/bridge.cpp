// SPDX-License-Identifier: Apache-2.0
#include "duet/view/bridge.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <ostream>
#include <regex>
#include <set>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "duet/bag/schema.hpp"
#include "duet/error.hpp"
#include "duet/rt/clock.hpp"
#include "duet/view/fair_queue.hpp"
#include "duet/view/protocol.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/mw/topics.hpp"
#include "duet/view/robot_model.hpp"
#include "duet/view/ws_server.hpp"

namespace duet::view {
namespace {

using rt::mono_ns;
// Foxglove's timestamps and receive times are unsigned wall-clock nanoseconds.
std::uint64_t wall_ns() { return static_cast<std::uint64_t>(rt::wall_ns()); }

// The JSON schema of foxglove.FrameTransforms as Duet sends it (Foxglove's published schema, the fields used).
const char* const kFrameTransformsSchema = R"({"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}},"rotation":{"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}}}}}}})";

const char* const kTaskSummarySchema = R"({"title":"duet.TaskSummary","type":"object","properties":{"task":{"type":"string"},"phase":{"type":"string"},"phase_index":{"type":"integer"},"state":{"type":"string"},"reason":{"type":"string"},"errors":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"error_norm":{"type":"number"}}}}}})";

const char* const kSceneUpdateSchema = R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":{"type":"object","properties":{"timestamp":{"type":"object"},"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":{"type":"object"},"frame_locked":{"type":"boolean"},"arrows":{"type":"array"},"spheres":{"type":"array"}}}}}})";

nlohmann::json pose_json(const Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}}, {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}
nlohmann::json color_json(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
/// Three arrows (x red, y green, z blue; a foxglove arrow points along its pose's +x) for a frame at `x`.
nlohmann::json axis_arrows(const dq::DualQuaternion& x, double length) {
  const Vector3d p = dq::translation(x).vec3();
  const Eigen::Quaterniond r(x.p.w, x.p.x, x.p.y, x.p.z);
  const Eigen::Quaterniond to_y(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ())), to_z(Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitY()));
  nlohmann::json a = nlohmann::json::array();
  const std::pair<Eigen::Quaterniond, nlohmann::json> axes[] = {{r, color_json(0.9, 0.2, 0.2)}, {r * to_y, color_json(0.2, 0.8, 0.3)},
                                                                  {r * to_z, color_json(0.25, 0.45, 0.95)}};
  for (const auto& [q, c] : axes)
    a.push_back({{"pose", pose_json(p, q)}, {"shaft_length", 0.8 * length}, {"shaft_diameter", 0.012}, {"head_length", 0.2 * length},
                 {"head_diameter", 0.03}, {"color", c}});
  return a;
}
nlohmann::json stamp_json(std::uint64_t ns) { return {{"sec", ns / 1000000000}, {"nsec", ns % 1000000000}}; }

std::string frame_transforms_json(const std::vector<Transform>& ts, std::uint64_t stamp_ns) {
  nlohmann::json a = nlohmann::json::array();
  for (const Transform& t : ts) {
    const dq::Quaternion p = dq::translation(t.pose);
    a.push_back({{"timestamp", {{"sec", stamp_ns / 1000000000}, {"nsec", stamp_ns % 1000000000}}},
                 {"parent_frame_id", t.parent},
                 {"child_frame_id", t.child},
                 {"translation", {{"x", p.x}, {"y", p.y}, {"z", p.z}}},
                 {"rotation", {{"x", t.pose.p.x}, {"y", t.pose.p.y}, {"z", t.pose.p.z}, {"w", t.pose.p.w}}}});
  }
  return json_text(nlohmann::json{{"transforms", a}});
}

/// (kind, instance) of every component of a deployment.
std::vector<std::pair<std::string, std::string>> launch_components(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& c : launch::load_deployment(path).components) v.emplace_back(c.kind, c.instance);
  return v;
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
    check_exposure(log);
    if (!o.topics_regex.empty()) {
      try {
        regex_ = std::regex(o.topics_regex);
      } catch (const std::regex_error& e) {
        throw ConfigError("--topics: '" + o.topics_regex + "' is not a regular expression (" + e.what() + ")");
      }
    }
    participant_ = mw::Participant::create(o.dds);
    if (!o.deployment.empty()) {
      model_ = load_robot_model(o.deployment);
      urdf_ = o.robot_description.empty() ? urdf_of(model_) : o.robot_description;
      typed_ = mw::Participant::create(o.dds);  // typed readers need their own participant (Fast DDS: typed or serialized)
      const std::string& robot = model_.robot_name;
      for (const SubsystemModel& sm : model_.subsystems) {
        auto& st = states_[sm.instance];
        st.model = &sm;
        st.sub = std::make_unique<mw::Subscriber<mw::KinematicState>>(*typed_, mw::topic(robot, sm.instance, "state"), mw::state_qos(1000000000));
      }
      for (const auto& c : launch_components(o.deployment)) {
        if (c.first == "human_perception")
          humans_.push_back({c.second, std::make_unique<mw::Subscriber<mw::HumanState>>(*typed_, mw::topic(robot, c.second, "state"),
                                                                                        mw::state_qos(1000000000))});
        if (c.first == "planner")
          status_ = std::make_unique<mw::Subscriber<mw::TaskStatus>>(*typed_, mw::topic(robot, c.second, "status"), mw::command_qos());
      }
      tf_channel_ = {next_channel_++, "/tf", "json", "foxglove.FrameTransforms", kFrameTransformsSchema, "jsonschema"};
      task_channel_ = {next_channel_++, "/task", "json", "duet.TaskSummary", kTaskSummarySchema, "jsonschema"};
      scene_channel_ = {next_channel_++, "/scene", "json", "foxglove.SceneUpdate", kSceneUpdateSchema, "jsonschema"};
    } else {
      urdf_ = o.robot_description;
    }
    WsServer::Handlers h;
    h.admit = [this](const WsServer::Request& r) { return admit(r); };
    h.on_open = [this](std::uint64_t c) { open(c); };
    h.on_close = [this](std::uint64_t c) { clients_.erase(c); };
    h.on_message = [this](std::uint64_t c, const std::string& payload, bool binary) { on_message(c, payload, binary); };
    h.on_http = [this](const std::string& path, std::string& body, std::string& type) { return http(path, body, type); };
    try {
      WsServer::Limits limits;
      limits.max_connections = o.max_clients;
      limits.max_message_bytes = o.max_message_bytes;
      server_ = std::make_unique<WsServer>(o.bind, o.port, std::vector<std::string>{kSubprotocol, kSubprotocolSdk}, std::move(h), 10000,
                                           limits);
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
    std::int64_t last_discovery = 0, last_time = 0, last_status = t0, last_ping = t0, last_tf = 0;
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
      if (tf_channel_.id && now - last_tf > static_cast<std::int64_t>(1e9 / o_.tf_hz)) {
        last_tf = now;
        publish_tf();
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
    if (tf_channel_.id) chans.push_back(tf_channel_), chans.push_back(task_channel_), chans.push_back(scene_channel_);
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
          const bool known = (tf_channel_.id && (channel == tf_channel_.id || channel == task_channel_.id || channel == scene_channel_.id)) ||
                             std::any_of(topics_.begin(), topics_.end(), [&](const auto& t) { return t.second.channel.id == channel; });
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
      case ClientOp::Kind::kFetchAsset:
        // The one asset Duet has: the robot description (its URDF uses primitive shapes, no mesh files).
        if ((op.uri == "package://duet/robot.urdf" || op.uri == "/robot_description") && !urdf_.empty())
          send(c, fetch_asset_response(op.asset_request, true, "", urdf_), true);
        else
          send(c, fetch_asset_response(op.asset_request, false, "no such asset: " + op.uri, ""), true);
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
    if (want && !urdf_.empty()) out.emplace_back("/robot_description", json_text(nlohmann::json(urdf_)));  // a JSON string, as the protocol wants
    return out;
  }
  static bool loopback(const std::string& bind) { return bind.rfind("127.", 0) == 0 || bind == "::1" || bind == "localhost"; }

  // Beyond loopback anyone who reaches the port reads the domain: said once, and refused for a secure domain
  // (decrypted data) unless a token guards it.
  void check_exposure(std::ostream& log) const {
    if (loopback(o_.bind)) return;
    const bool secure = !o_.dds.security_enclave.empty();
    DUET_THROW_UNLESS(ConfigError, !secure || !o_.token.empty(), "--bind ", o_.bind, " with --identity: the view would serve the secure ",
                      "domain's decrypted data to anyone who reaches port ", o_.port, "; give --token (and reach it through a TLS ",
                      "tunnel), or keep the default loopback bind");
    log << "view: WARNING: listening on " << o_.bind << ":" << o_.port << (secure ? ": the secure domain's data, decrypted, " : ": the domain's data ")
        << "goes to whoever reaches this port" << (o_.token.empty() ? " (no --token)" : " and presents the token") << std::endl;
  }

  // A WebSocket upgrade from a web page of another origin is refused (a page open in an operator's browser could
  // read the stream), and with a token every upgrade must carry it. Static page files are public.
  std::string admit(const WsServer::Request& r) const {
    if (!r.websocket) return "";
    if (!r.origin.empty() && !origin_allowed(r.origin)) return "origin " + r.origin + " is not allowed (duet view --allow-origin)";
    if (!o_.token.empty() && !same_secret(query_value(r.resource, "token"), o_.token)) return "a valid ?token= is required";
    return "";
  }
  bool origin_allowed(const std::string& origin) const {
    const std::string port = ":" + std::to_string(o_.port);
    for (const std::string& own : {"http://localhost" + port, "http://127.0.0.1" + port, "http://" + o_.bind + port})
      if (origin == own) return true;
    return std::find(o_.allowed_origins.begin(), o_.allowed_origins.end(), origin) != o_.allowed_origins.end();
  }
  static std::string query_value(const std::string& resource, const std::string& key) {
    const auto q = resource.find('?');
    if (q == std::string::npos) return "";
    std::string query = resource.substr(q + 1);
    for (std::size_t at = 0; at <= query.size();) {
      const std::size_t amp = std::min(query.find('&', at), query.size());
      const std::string kv = query.substr(at, amp - at);
      if (kv.rfind(key + "=", 0) == 0) return kv.substr(key.size() + 1);
      at = amp + 1;
    }
    return "";
  }
  static bool same_secret(const std::string& a, const std::string& b) {  // time independent of where they differ
    unsigned char d = a.size() == b.size() ? 0 : 1;
    for (std::size_t i = 0; i < b.size(); ++i) d |= static_cast<unsigned char>((i < a.size() ? a[i] : 0) ^ b[i]);
    return d == 0;
  }

  bool http(std::string path, std::string& body, std::string& type) const {
    if (o_.www_dir.empty()) return false;
    if (path == "/") path = "/index.html";
    // Only regular files inside the page directory, resolved (symbolic links and "..") before the check: a path
    // without its leading '/' ("-secret.txt") named a file beside the directory, a link inside it led anywhere.
    namespace fs = std::filesystem;
    std::error_code ec;
    if (path.empty() || path[0] != '/' || path.find('\\') != std::string::npos) return false;
    const fs::path root = fs::canonical(o_.www_dir, ec);
    if (ec) return false;
    const fs::path file = fs::weakly_canonical(root / path.substr(1), ec);
    if (ec || !fs::is_regular_file(file, ec)) return false;
    if (std::mismatch(root.begin(), root.end(), file.begin(), file.end()).first != root.end()) return false;  // outside
    std::ifstream in(file, std::ios::binary);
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

  // The derived /tf: every frame of the robot from the newest state of each subsystem, the person's tracked
  // frames, the task's x_a (world) and x_r (in the second arm's tool frame, x_r = x_2* x_1).
  void publish_tf() {
    std::vector<Transform> ts;
    mw::KinematicState k;
    for (auto& [name, st] : states_) {
      while (st.sub->take(k)) {
        st.last = k;
        st.have = true;
      }
      if (st.have) {
        Eigen::VectorXd q(static_cast<Eigen::Index>(st.last.q.size()));
        for (std::size_t i = 0; i < st.last.q.size(); ++i) q[static_cast<Eigen::Index>(i)] = st.last.q[i];
        frames_of(*st.model, q, ts);
      }
    }
    mw::HumanState h;
    for (auto& hu : humans_)
      if (hu.sub->take_latest(h)) hu.last = h, hu.have = true;
    for (auto& hu : humans_)
      if (hu.have) {
        const std::string parent = hu.last.header.frame_id.empty() ? "world" : hu.last.header.frame_id;
        ts.push_back({parent, hu.instance + "/hand", hu.last.hand.to_dq()});
        if (hu.last.has_wrist) ts.push_back({parent, hu.instance + "/wrist", hu.last.wrist.to_dq()});
        if (hu.last.has_elbow) ts.push_back({parent, hu.instance + "/elbow", hu.last.elbow.to_dq()});
      }
    mw::TaskStatus t;
    if (status_ && status_->take_latest(t)) task_ = t, have_task_ = true;
    if (have_task_ && !model_.left_arm.empty()) {
      const auto valid = [](const mw::DualQuaternion& x) { return std::abs(x.w) + std::abs(x.x) + std::abs(x.y) + std::abs(x.z) > 0.5; };
      if (valid(task_.x_a)) ts.push_back({"world", "task/absolute", task_.x_a.to_dq()});
      if (valid(task_.x_r)) ts.push_back({model_.right_arm + "/tool", "task/relative", task_.x_r.to_dq()});
    }
    if (have_task_) {  // the phase and its errors as plain numbers (plots, the page's overlay)
      nlohmann::json e = nlohmann::json::array();
      for (const auto& pe : task_.errors) e.push_back({{"name", pe.name}, {"error_norm", pe.error_norm}});
      auto tm = std::make_shared<Message>();
      tm->channel = task_channel_.id;
      tm->receive_wall_ns = wall_ns();
      tm->receive_mono_ns = mono_ns();
      tm->bytes = json_text(nlohmann::json{{"task", task_.task}, {"phase", task_.phase}, {"phase_index", task_.phase_index},
                                           {"state", task_.state}, {"reason", task_.reason}, {"errors", e}});
      dispatch(tm);
    }
    if (ts.empty()) return;
    publish_scene(ts);
    auto msg = std::make_shared<Message>();
    msg->channel = tf_channel_.id;
    msg->receive_wall_ns = wall_ns();
    msg->receive_mono_ns = mono_ns();
    msg->bytes = frame_transforms_json(ts, msg->receive_wall_ns);
    dispatch(msg);
  }

  // The derived /scene (foxglove.SceneUpdate): axis arrows on every subsystem's tool frame and on x_a / x_r, a
  // sphere on the person's hand, and the reference of each primitive of the active phase (a dual position as axis
  // arrows, a position as a sphere) in the frame its variable lives in. Entities live 0.5 s: what the task no
  // longer asks for disappears.
  void publish_scene(const std::vector<Transform>& ts) {
    const std::uint64_t now = wall_ns();
    nlohmann::json entities = nlohmann::json::array();
    const auto entity = [&](const std::string& id, const std::string& frame, bool locked) {
      return nlohmann::json{{"timestamp", stamp_json(now)}, {"frame_id", frame}, {"id", id}, {"lifetime", {{"sec", 0}, {"nsec", 500000000}}},
                            {"frame_locked", locked}, {"arrows", nlohmann::json::array()}, {"spheres", nlohmann::json::array()}};
    };
    for (const Transform& t : ts) {
      const bool tool = t.child.size() > 5 && t.child.compare(t.child.size() - 5, 5, "/tool") == 0;
      if (tool || t.child.rfind("task/", 0) == 0) {
        nlohmann::json e = entity("frame/" + t.child, t.child, true);
        e["arrows"] = axis_arrows(dq::DualQuaternion::identity(), t.child.rfind("task/", 0) == 0 ? 0.2 : 0.12);
        entities.push_back(e);
      } else if (t.child.size() > 5 && t.child.compare(t.child.size() - 5, 5, "/hand") == 0) {
        nlohmann::json e = entity("person/" + t.child, t.child, true);
        e["spheres"].push_back({{"pose", pose_json(Vector3d::Zero(), Eigen::Quaterniond::Identity())},
                                {"size", {{"x", 0.08}, {"y", 0.08}, {"z", 0.08}}}, {"color", color_json(0.3, 0.6, 1.0, 0.9)}});
        entities.push_back(e);
      }
    }
    if (have_task_)
      for (const mw::PrimitiveError& pe : task_.errors) {
        const auto colon = pe.name.find(':');
        const std::string variable = pe.name.substr(0, colon), kind = colon == std::string::npos ? "" : pe.name.substr(colon + 1);
        const std::string frame = variable == "relative" ? model_.right_arm + "/tool" : "world";
        nlohmann::json e = entity("reference/" + pe.name, frame, false);
        if (kind == "dual_position" && pe.reference.size() == 8) {
          const dq::DualQuaternion x{{pe.reference[0], pe.reference[1], pe.reference[2], pe.reference[3]},
                                     {pe.reference[4], pe.reference[5], pe.reference[6], pe.reference[7]}};
          e["arrows"] = axis_arrows(x, 0.15);
        } else if (kind == "position" && (pe.reference.size() == 3 || pe.reference.size() == 4)) {
          const std::size_t o = pe.reference.size() - 3;
          e["spheres"].push_back({{"pose", pose_json(Vector3d(pe.reference[o], pe.reference[o + 1], pe.reference[o + 2]),
                                                     Eigen::Quaterniond::Identity())},
                                  {"size", {{"x", 0.05}, {"y", 0.05}, {"z", 0.05}}}, {"color", color_json(1.0, 0.8, 0.1, 0.9)}});
        } else {
          continue;
        }
        entities.push_back(e);
      }
    auto msg = std::make_shared<Message>();
    msg->channel = scene_channel_.id;
    msg->receive_wall_ns = now;
    msg->receive_mono_ns = mono_ns();
    msg->bytes = json_text(nlohmann::json{{"deletions", nlohmann::json::array()}, {"entities", entities}});
    dispatch(msg);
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
  std::unique_ptr<mw::Participant> participant_, typed_;
  RobotModel model_;
  std::string urdf_;
  Channel tf_channel_, task_channel_, scene_channel_;
  struct State {
    const SubsystemModel* model{nullptr};
    std::unique_ptr<mw::Subscriber<mw::KinematicState>> sub;
    mw::KinematicState last;
    bool have{false};
  };
  std::map<std::string, State> states_;
  struct Human {
    std::string instance;
    std::unique_ptr<mw::Subscriber<mw::HumanState>> sub;
    mw::HumanState last{};
    bool have{false};
  };
  std::vector<Human> humans_;
  std::unique_ptr<mw::Subscriber<mw::TaskStatus>> status_;
  mw::TaskStatus task_;
  bool have_task_{false};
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
