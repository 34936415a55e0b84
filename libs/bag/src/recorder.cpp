// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/recorder.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <regex>
#include <set>
#include <thread>

#include "duet/bag/channel_info.hpp"
#include "duet/bag/schema.hpp"
#include "duet/rt/clock.hpp"

namespace duet::bag {
namespace {

// Receive times are wall-clock (MCAP log_time: ns since the Unix epoch).
std::uint64_t wall_ns() { return static_cast<std::uint64_t>(rt::wall_ns()); }
double mono_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Item {
  std::uint16_t channel;
  std::uint64_t log_time, publish_time, writer;
  std::vector<std::uint8_t> bytes;
};

// What DDS threads hand to the writing thread.
class Queue {
 public:
  void push(Item&& i) {
    std::lock_guard<std::mutex> l(m_);
    items_.push_back(std::move(i));
  }
  void swap(std::vector<Item>& out) {
    out.clear();
    std::lock_guard<std::mutex> l(m_);
    items_.swap(out);
  }

 private:
  std::mutex m_;
  std::vector<Item> items_;
};

struct Subscription {
  Channel channel;
  std::unique_ptr<mw::SerializedSubscriber> sub;
  TopicRecord stats;
  std::map<std::uint64_t, std::uint64_t> last_seq;  // per writer
  bool matched{false};
};

std::string file_name(const RecordOptions& o, int index) {
  if (o.split_bytes == 0 && o.split_duration_s <= 0) return o.output;
  std::filesystem::path p(o.output);
  const std::string stem = p.extension() == ".mcap" ? p.stem().string() : p.filename().string();
  return (p.parent_path() / (stem + "_" + std::to_string(index) + ".mcap")).string();
}

std::string mb(std::uint64_t b) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f MB", static_cast<double>(b) / 1e6);
  return s;
}

}  // namespace

RecordSummary record(const RecordOptions& o, const std::atomic<bool>& stop, std::ostream& status) {
  DUET_THROW_UNLESS(ConfigError, !o.output.empty(), "record: -o FILE.mcap is required");
  DUET_THROW_UNLESS(ConfigError, o.all || !o.topics.empty() || !o.regex.empty(),
                    "record: give -a (all topics), topic names, or --regex");
  DUET_THROW_UNLESS(ConfigError, o.flush_period_s > 0 && o.flush_period_s <= 1.0, "record: --flush-period ", o.flush_period_s,
                    " s, expected (0, 1]: a kill -9 may lose at most the last second");
  std::regex re;
  if (!o.regex.empty()) {
    try {
      re = std::regex(o.regex);
    } catch (const std::regex_error& e) {
      throw ConfigError("record: --regex '" + o.regex + "': " + e.what());
    }
  }
  const std::set<std::string> named(o.topics.begin(), o.topics.end());
  const auto wanted = [&](const std::string& t) {
    return o.all || named.count(t) || (!o.regex.empty() && std::regex_search(t, re));
  };

  auto participant = mw::Participant::create(o.dds);
  Queue queue;
  std::vector<std::unique_ptr<Subscription>> subs;
  std::map<std::string, std::size_t> by_topic;
  std::map<mw::TypeId, std::uint16_t> schema_ids;
  std::set<std::string> skipped;
  RecordSummary summary;
  int file_index = 0;
  auto writer = std::make_unique<McapWriter>(file_name(o, file_index), o.writer);
  summary.files.push_back(writer->path());
  double file_start = mono_s();
  const auto add_schema = [&](McapWriter& w, mw::TypeId t, std::uint16_t id) {
    w.add_schema({id, mw::type_name(t), kSchemaEncoding, duet_idl_text()});
  };

  const double t0 = mono_s();
  double last_flush = t0, last_status = t0, last_discovery = 0;
  std::uint64_t status_messages = 0;
  std::vector<Item> batch;
  batch.reserve(65536);
  const auto drain = [&] {
    queue.swap(batch);
    for (Item& it : batch) {
      Subscription& s = *subs[it.channel - 1];
      std::uint64_t seq = 0;
      const bool has_seq = header_seq(it.bytes.data(), it.bytes.size(), seq);
      if (has_seq) {
        auto [pos, fresh] = s.last_seq.emplace(it.writer, seq);
        if (!fresh) {
          if (seq > pos->second + 1) s.stats.lost += seq - pos->second - 1;
          pos->second = seq;  // a restarted publisher counts from 0 again: not a loss
        }
      }
      writer->write({it.channel, static_cast<std::uint32_t>(seq), it.log_time, it.publish_time, it.bytes.data(), it.bytes.size()});
      ++s.stats.messages;
      s.stats.bytes += it.bytes.size();
    }
  };
  for (;;) {
    const double now = mono_s();
    const bool ending = stop || (o.duration_s >= 0 && now - t0 >= o.duration_s);
    if (!ending && now - last_discovery >= 0.1) {
      last_discovery = now;
      for (const mw::EndpointInfo& e : participant->endpoints()) {
        if (!e.is_writer || by_topic.count(e.topic) || !wanted(e.topic)) continue;
        mw::TypeId type;
        if (!mw::type_from_name(e.type, type)) {
          if (skipped.insert(e.topic).second)
            status << "record: skipping " << e.topic << ": type '" << e.type << "' is not a Duet type (no schema)\n" << std::flush;
          continue;
        }
        auto s = std::make_unique<Subscription>();
        const auto id = static_cast<std::uint16_t>(subs.size() + 1);
        auto [sid, fresh] = schema_ids.emplace(type, static_cast<std::uint16_t>(schema_ids.size() + 1));
        if (fresh) add_schema(*writer, type, sid->second);
        mw::Qos writer_qos = e.qos;
        s->channel = {id, sid->second, e.topic, kMessageEncoding, qos_metadata(writer_qos)};
        s->channel.metadata["duet.type"] = e.type;
        s->channel.metadata["duet.writer_guid"] = e.guid;
        writer->add_channel(s->channel);
        s->stats.topic = e.topic;
        s->stats.type = e.type;
        // Match the writer: reliable and transient-local when it offers them (so nothing it keeps is missed),
        // a deep history so a burst is not overwritten before the listener takes it; no deadline or lease.
        mw::Qos rq{e.qos.reliability, e.qos.durability, 1000, 0, 0};
        s->sub = std::make_unique<mw::SerializedSubscriber>(*participant, type, e.topic, rq);
        mw::SerializedSubscriber* raw = s->sub.get();
        s->sub->on_data([raw, id, &queue] {
          mw::SerializedSample sample;
          mw::SampleInfo info;
          while (raw->take(sample, &info)) {
            queue.push({id, wall_ns(), static_cast<std::uint64_t>(info.source_timestamp_ns), info.writer_id, std::move(sample.bytes)});
            sample.bytes = {};
          }
        });
        by_topic[e.topic] = subs.size();
        subs.push_back(std::move(s));
        status << "record: + " << e.topic << " (" << e.type << ", "
               << (e.qos.reliability == mw::Reliability::kReliable ? "reliable" : "best effort") << ")\n" << std::flush;
      }
    }
    for (auto& s : subs) {  // tell the user (and tests) when a subscription has matched its writer
      if (s->matched || !s->sub) continue;
      if (s->sub->status().matched_writers > 0) {
        s->matched = true;
        status << "record: matched " << s->channel.topic << '\n' << std::flush;
      }
    }
    drain();
    if (ending) {
      // Stop the DDS threads first, then write what they queued last.
      for (auto& s : subs) s->sub.reset();
      drain();
      break;
    }
    if (now - last_flush >= o.flush_period_s) {
      writer->flush_chunk();
      last_flush = now;
    }
    const bool split = (o.split_bytes > 0 && writer->stats().bytes_written + writer->open_chunk_bytes() >= o.split_bytes) ||
                       (o.split_duration_s > 0 && now - file_start >= o.split_duration_s);
    if (split) {
      writer->close();
      writer = std::make_unique<McapWriter>(file_name(o, ++file_index), o.writer);
      summary.files.push_back(writer->path());
      for (const auto& [t, sid] : schema_ids) add_schema(*writer, t, sid);
      for (const auto& s : subs) writer->add_channel(s->channel);
      file_start = now;
    }
    if (o.status_period_s > 0 && now - last_status >= o.status_period_s) {
      std::uint64_t total = 0, bytes = 0, lost = 0;
      std::string per;
      for (const auto& s : subs) {
        total += s->stats.messages, bytes += s->stats.bytes, lost += s->stats.lost;
        per += " | " + s->stats.topic + " " + std::to_string(s->stats.messages) + " msgs " + mb(s->stats.bytes) + " lost " +
               std::to_string(s->stats.lost);
      }
      char head[160];
      std::snprintf(head, sizeof head, "record: %.1f s, %zu topics, %llu msgs (%.0f/s), %s, lost %llu", now - t0, subs.size(),
                    static_cast<unsigned long long>(total), static_cast<double>(total - status_messages) / (now - last_status),
                    mb(bytes).c_str(), static_cast<unsigned long long>(lost));
      status << head << per << '\n' << std::flush;
      status_messages = total;
      last_status = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  writer->close();
  summary.seconds = mono_s() - t0;
  for (const auto& s : subs) {
    summary.topics.push_back(s->stats);
    summary.messages += s->stats.messages;
    summary.bytes += s->stats.bytes;
    summary.lost += s->stats.lost;
  }
  return summary;
}

}  // namespace duet::bag
