// SPDX-License-Identifier: Apache-2.0
// `duet topic list | echo | hz | bw | info` on either backend, like `ros2 topic`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <numbers>
#include <ostream>
#include <thread>

#include "duet/cli/commands.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"

namespace duet::cli {
namespace {

using Clock = std::chrono::steady_clock;
volatile std::sig_atomic_t g_interrupted = 0;

struct TopicOptions {
  std::string verb, topic;
  mw::ParticipantOptions participant;
  double wait_s = -1;        // discovery wait (list, info: 2 s) / how long to wait for the topic (echo, hz, bw: 5 s)
  long count = -1;           // echo: stop after N samples
  double duration_s = -1;    // hz, bw: stop after this long
  bool json = false;
};

TopicOptions parse(const std::vector<std::string>& args) {
  TopicOptions o;
  DUET_THROW_UNLESS(ConfigError, !args.empty(), "expected list | echo TOPIC | hz TOPIC | bw TOPIC | info TOPIC");
  o.verb = args[0];
  DUET_THROW_UNLESS(ConfigError, o.verb == "list" || o.verb == "echo" || o.verb == "hz" || o.verb == "bw" || o.verb == "info",
                    "unknown topic verb '", o.verb, "' (expected list, echo, hz, bw, info)");
  o.participant = mw::options_from_environment();
  if (const char* s = std::getenv("DUET_SECURITY")) o.participant.security_enclave = s;
  std::size_t i = 1;
  if (o.verb != "list") {
    DUET_THROW_UNLESS(ConfigError, args.size() > 1 && args[1].rfind("--", 0) != 0, "topic ", o.verb, ": missing TOPIC");
    o.topic = args[1];
    i = 2;
  }
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      o.json = true;
      continue;
    }
    DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
    const std::string& v = args[++i];
    try {
      if (a == "--backend") o.participant.backend = mw::parse_backend(v);
      else if (a == "--domain") o.participant.domain = std::stoi(v);
      else if (a == "--interface") o.participant.interface = v;
      else if (a == "--peer") o.participant.peers.push_back(v);
      else if (a == "--identity") o.participant.security_enclave = v;  // a keystore enclave (secure domains)
      else if (a == "--wait") o.wait_s = std::stod(v);
      else if (a == "--count") o.count = std::stol(v);
      else if (a == "--duration") o.duration_s = std::stod(v);
      else throw ConfigError("unknown option '" + a + "'");
    } catch (const std::invalid_argument&) {
      throw ConfigError(a + ": expected a number, got '" + v + "'");
    }
  }
  if (o.wait_s < 0) o.wait_s = (o.verb == "list" || o.verb == "info") ? 2.0 : 5.0;
  return o;
}

std::string qos_text(const mw::Qos& q) {
  char b[200];
  std::snprintf(b, sizeof b, "%s, %s, deadline %s, liveliness lease %s",
                q.reliability == mw::Reliability::kReliable ? "reliable" : "best effort",
                q.durability == mw::Durability::kVolatile ? "volatile" : "transient-local",
                q.deadline_ns ? (std::to_string(static_cast<double>(q.deadline_ns) / 1e6) + " ms").c_str() : "none",
                q.liveliness_lease_ns ? (std::to_string(static_cast<double>(q.liveliness_lease_ns) / 1e6) + " ms").c_str() : "infinite");
  return b;
}

// The endpoints of other participants, after waiting for discovery.
std::vector<mw::EndpointInfo> discover(mw::Participant& p, double wait_s, const std::string& topic = "") {
  const auto end = Clock::now() + std::chrono::duration<double>(wait_s);
  std::vector<mw::EndpointInfo> e;
  while (Clock::now() < end && !g_interrupted) {
    e = p.endpoints();
    // For one topic, stop as soon as a writer of it is known.
    if (!topic.empty() && std::any_of(e.begin(), e.end(), [&](const auto& x) { return x.topic == topic && x.is_writer; }))
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // discovery progresses on its own threads
  }
  return p.endpoints();
}

std::string dq_text(const mw::DualQuaternion& v) {
  const dq::DualQuaternion x = v.to_dq();
  const dq::Quaternion p = dq::translation(x);
  const dq::Quaternion n = dq::rotation_axis(x);
  char b[400];
  std::snprintf(b, sizeof b, "[%.6g %.6g %.6g %.6g | %.6g %.6g %.6g %.6g]  translation [%.4f %.4f %.4f] m, rotation %.3f deg about [%.4f %.4f %.4f]",
                v.w, v.x, v.y, v.z, v.dw, v.dx, v.dy, v.dz, p.x, p.y, p.z, dq::rotation_angle(x) * 180.0 / std::numbers::pi,
                n.x, n.y, n.z);
  return b;
}

template <typename T>
std::string text(const T& v) {
  std::string s;
  mw::for_each_field(v, [&](const char* name, const auto& f) {
    using F = std::decay_t<decltype(f)>;
    s += "  ";
    s += name;
    s += ": ";
    if constexpr (std::is_same_v<F, mw::DualQuaternion>) s += dq_text(f);
    else s += mw::to_json(f);
    s += '\n';
  });
  return s;
}

int echo(mw::Participant& p, const TopicOptions& o, mw::TypeId id, std::ostream& out) {
  return mw::with_type(id, [&]<typename T>() {
    // Best effort + volatile + no deadline/lease: compatible with every writer (RxO).
    mw::Qos q{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 100, 0, 0};
    mw::Subscriber<T> sub(p, o.topic, q);
    T s;
    long n = 0;
    while (!g_interrupted && (o.count < 0 || n < o.count)) {
      if (!sub.wait_for_data(200000000)) continue;
      while (sub.take(s) && (o.count < 0 || n < o.count)) {
        ++n;
        if (o.json) out << mw::to_json(s) << '\n';
        else out << "--- " << o.topic << " (" << mw::type_name(id) << ") #" << n << '\n' << text(s);
        out.flush();
      }
    }
    return 0;
  });
}

int rate(mw::Participant& p, const TopicOptions& o, mw::TypeId id, std::ostream& out, bool bandwidth) {
  return mw::with_type(id, [&]<typename T>() {
    mw::Qos q{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 100, 0, 0};
    mw::Subscriber<T> sub(p, o.topic, q);
    T s;
    std::vector<double> periods;  // s
    std::size_t bytes = 0, samples = 0;
    const auto start = Clock::now();
    auto last = Clock::time_point{}, report = start + std::chrono::seconds(1);
    const auto print = [&](double elapsed) {
      if (periods.empty()) {
        out << (bandwidth ? "bw" : "hz") << ": no samples yet\n";
        return;
      }
      double mean = 0, mn = 1e9, mx = 0;
      for (double d : periods) mean += d, mn = std::min(mn, d), mx = std::max(mx, d);
      mean /= static_cast<double>(periods.size());
      double var = 0;
      for (double d : periods) var += (d - mean) * (d - mean);
      const double sd = std::sqrt(var / static_cast<double>(periods.size()));
      char b[300];
      if (bandwidth)
        std::snprintf(b, sizeof b, "bw: %.1f kB/s  mean %.0f B/msg  %zu msgs in %.2f s\n", static_cast<double>(bytes) / elapsed / 1e3,
                      static_cast<double>(bytes) / static_cast<double>(samples), samples, elapsed);
      else
        std::snprintf(b, sizeof b, "hz: average rate %.2f Hz  min %.3f ms  max %.3f ms  std dev %.3f ms  window %zu\n",
                      1.0 / mean, 1e3 * mn, 1e3 * mx, 1e3 * sd, periods.size() + 1);
      out << b;
      out.flush();
    };
    while (!g_interrupted) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      if (o.duration_s > 0 && elapsed >= o.duration_s) break;
      if (sub.wait_for_data(50000000)) {
        while (sub.take(s)) {
          const auto now = Clock::now();
          if (last != Clock::time_point{}) periods.push_back(std::chrono::duration<double>(now - last).count());
          last = now;
          bytes += mw::cdr_size(s);
          ++samples;
        }
      }
      if (Clock::now() >= report && o.duration_s <= 0) {
        print(std::chrono::duration<double>(Clock::now() - start).count());
        report += std::chrono::seconds(1);
      }
    }
    print(std::chrono::duration<double>(Clock::now() - start).count());
    return periods.empty() ? 1 : 0;
  });
}

}  // namespace

int topic_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    const TopicOptions o = parse(args);
    std::signal(SIGINT, [](int) { g_interrupted = 1; });
    std::signal(SIGTERM, [](int) { g_interrupted = 1; });
    auto p = mw::Participant::create(o.participant);
    if (o.verb == "list") {
      std::map<std::string, std::tuple<std::string, int, int>> topics;
      for (const mw::EndpointInfo& e : discover(*p, o.wait_s)) {
        if (e.topic.rfind("DCPS", 0) == 0) continue;  // the vendors' own built-in topics
        auto& [type, writers, readers] = topics[e.topic];
        type = e.type;
        ++(e.is_writer ? writers : readers);
      }
      for (const auto& [name, t] : topics) {
        char b[512];
        std::snprintf(b, sizeof b, "%-40s %-34s writers %d  readers %d\n", name.c_str(), std::get<0>(t).c_str(),
                      std::get<1>(t), std::get<2>(t));
        out << b;
      }
      return 0;
    }
    const auto endpoints = discover(*p, o.wait_s, o.verb == "info" ? "" : o.topic);
    std::vector<mw::EndpointInfo> mine;
    for (const auto& e : endpoints)
      if (e.topic == o.topic) mine.push_back(e);
    if (o.verb == "info") {
      out << "topic " << o.topic << (mine.empty() ? " (no endpoints)" : " type " + mine[0].type) << '\n';
      for (const auto& e : mine) out << "  " << (e.is_writer ? "writer " : "reader ") << e.guid << "  " << qos_text(e.qos) << '\n';
      int bad = 0;
      for (const auto& w : mine)
        for (const auto& r : mine)
          if (w.is_writer && !r.is_writer) {
            const std::string why = mw::incompatibility(w.qos, r.qos);
            if (!why.empty()) {
              out << "  INCOMPATIBLE writer " << w.guid << " / reader " << r.guid << ": " << why << '\n';
              ++bad;
            }
          }
      return 0;
    }
    const auto w = std::find_if(mine.begin(), mine.end(), [](const auto& e) { return e.is_writer; });
    if (w == mine.end()) {
      err << "duet topic " << o.verb << ": no writer of '" << o.topic << "' found on domain " << o.participant.domain << " ("
          << mw::backend_name(o.participant.backend) << ") within " << o.wait_s << " s\n";
      return 1;
    }
    mw::TypeId id;
    if (!mw::type_from_name(w->type, id)) {
      err << "duet topic " << o.verb << ": type '" << w->type << "' of '" << o.topic << "' is not a Duet type\n";
      return 1;
    }
    if (o.verb == "echo") return echo(*p, o, id, out);
    return rate(*p, o, id, out, o.verb == "bw");
  } catch (const ConfigError& e) {
    err << "duet topic: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet topic: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::cli
