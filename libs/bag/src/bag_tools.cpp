// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/bag_tools.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "duet/bag/channel_info.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/introspection.hpp"

namespace duet::bag {

BagInfo bag_info(const std::string& path) {
  BagInfo info;
  info.path = path;
  std::map<std::uint16_t, ChannelInfo> ch;
  std::map<std::uint16_t, std::uint64_t> last_seq;
  info.first_ns = UINT64_MAX;
  info.scan = scan_mcap(path, {nullptr,
                               [&](const Channel& c) {
                                 ChannelInfo& i = ch[c.id];
                                 i.id = c.id;
                                 i.topic = c.topic;
                                 const auto t = c.metadata.find("duet.type");
                                 i.type = t == c.metadata.end() ? "?" : t->second;
                                 const auto r = c.metadata.find("duet.reliability");
                                 i.reliability = r == c.metadata.end() ? "?" : r->second;
                               },
                               [&](const Message& m) {
                                 ChannelInfo& i = ch[m.channel_id];
                                 if (i.messages == 0) i.first_ns = m.log_time;
                                 i.last_ns = std::max(i.last_ns, m.log_time);
                                 ++i.messages;
                                 i.bytes += m.size;
                                 std::uint64_t seq = 0;
                                 if (header_seq(m.data, m.size, seq)) {
                                   auto [it, fresh] = last_seq.emplace(m.channel_id, seq);
                                   if (!fresh) {
                                     if (seq > it->second + 1) ++i.gaps, i.lost += seq - it->second - 1;
                                     it->second = seq;
                                   }
                                 }
                                 info.first_ns = std::min(info.first_ns, m.log_time);
                                 info.last_ns = std::max(info.last_ns, m.log_time);
                                 ++info.messages;
                                 return true;
                               }});
  if (info.messages == 0) info.first_ns = 0;
  info.file_bytes = info.scan.file_size;
  for (auto& [id, c] : ch) info.channels.push_back(c);
  return info;
}

void print_info(const BagInfo& i, std::ostream& out) {
  char line[512];
  const double dur = static_cast<double>(i.last_ns - i.first_ns) * 1e-9;
  out << "file:      " << i.path << " (" << i.file_bytes << " bytes)\n";
  out << "state:     " << (i.scan.complete ? "complete, indexed" : "INCOMPLETE — " + i.scan.stopped + " (run `duet bag recover`)") << '\n';
  for (const std::string& d : i.scan.damaged) out << "damaged:   chunk " << d << " — skipped, its messages are not counted\n";
  std::snprintf(line, sizeof line, "duration:  %.3f s\nmessages:  %llu in %llu chunks\n", dur,
                static_cast<unsigned long long>(i.messages), static_cast<unsigned long long>(i.scan.chunks));
  out << line;
  std::snprintf(line, sizeof line, "%-40s %-30s %-11s %9s %10s %11s %9s %6s %6s\n", "topic", "type", "reliability", "messages",
                "rate [Hz]", "bytes", "avg [B]", "gaps", "lost");
  out << line;
  for (const ChannelInfo& c : i.channels) {
    const double d = static_cast<double>(c.last_ns - c.first_ns) * 1e-9;
    std::snprintf(line, sizeof line, "%-40s %-30s %-11s %9llu %10.1f %11llu %9.1f %6llu %6llu\n", c.topic.c_str(), c.type.c_str(),
                  c.reliability.c_str(), static_cast<unsigned long long>(c.messages),
                  d > 0 && c.messages > 1 ? static_cast<double>(c.messages - 1) / d : 0.0, static_cast<unsigned long long>(c.bytes),
                  c.messages ? static_cast<double>(c.bytes) / static_cast<double>(c.messages) : 0.0,
                  static_cast<unsigned long long>(c.gaps), static_cast<unsigned long long>(c.lost));
    out << line;
  }
}

std::uint64_t export_jsonl(const std::string& path, const std::vector<std::string>& topics, std::ostream& out) {
  std::map<std::uint16_t, std::pair<std::string, std::string>> ch;  // id → topic, type
  const std::set<std::string> only(topics.begin(), topics.end());
  std::uint64_t n = 0;
  std::string line;
  const ScanResult r = scan_mcap(path, {nullptr,
                                        [&](const Channel& c) {
                                          const auto t = c.metadata.find("duet.type");
                                          ch[c.id] = {c.topic, t == c.metadata.end() ? "" : t->second};
                                        },
                                        [&](const Message& m) {
                                          const auto& [topic, type] = ch[m.channel_id];
                                          if (!only.empty() && !only.count(topic)) return true;
                                          line = "{\"topic\":";
                                          mw::detail::json_string(line, topic);
                                          line += ",\"type\":";
                                          mw::detail::json_string(line, type);
                                          line += ",\"log_time\":" + std::to_string(m.log_time) +
                                                  ",\"publish_time\":" + std::to_string(m.publish_time) +
                                                  ",\"sequence\":" + std::to_string(m.sequence);
                                          mw::TypeId id;
                                          if (!mw::type_from_name(type, id)) {
                                            line += ",\"error\":\"not a Duet type\"}";
                                          } else {
                                            mw::with_type(id, [&]<typename T>() {
                                              T v;
                                              const std::string err = mw::cdr_decode(m.data, m.size, v);
                                              if (err.empty()) {
                                                line += ",\"message\":";
                                                mw::append_json(line, v);
                                              } else {
                                                line += ",\"error\":";
                                                mw::detail::json_string(line, err);
                                              }
                                            });
                                            line += '}';
                                          }
                                          out << line << '\n';
                                          ++n;
                                          return true;
                                        }});
  if (!r.complete) throw BagError(path + ": read " + std::to_string(n) + " messages, then stopped " + r.stopped);
  if (!r.damaged.empty())
    throw BagError(path + ": exported " + std::to_string(n) + " messages; skipped " + std::to_string(r.damaged.size()) +
                   " damaged chunk(s), the first " + r.damaged.front());
  return n;
}

RecoverResult recover(const std::string& in, const std::string& out, const WriterOptions& options) {
  DUET_THROW_UNLESS(ConfigError, std::filesystem::weakly_canonical(in) != std::filesystem::weakly_canonical(out),
                    "recover: the output must be another file than the input ", in);
  RecoverResult res;
  res.output = out;
  McapWriter w(out, options);
  std::set<std::uint16_t> schemas, channels;
  res.input = scan_mcap(in, {[&](const Schema& s) {
                               if (schemas.insert(s.id).second) w.add_schema(s);
                             },
                             [&](const Channel& c) {
                               if (channels.insert(c.id).second) w.add_channel(c);
                             },
                             [&](const Message& m) {
                               w.write(m);
                               ++res.messages;
                               return true;
                             }});
  w.close();
  return res;
}

}  // namespace duet::bag
