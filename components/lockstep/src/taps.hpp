// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the lockstep simulator's samples go besides its own subscribers: an MCAP recording (every topic, a normal
// Duet recording: omgidl schema, cdr messages, the QoS in the channel metadata) and, with --realtime, DDS.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "duet/bag/channel_info.hpp"
#include "duet/bag/mcap_writer.hpp"
#include "duet/bag/schema.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/mw/participant.hpp"

namespace duet::lockstep {

class Taps {
 public:
  /// `record` empty: no file; `dds` null: no DDS.
  Taps(const std::string& record, std::unique_ptr<mw::Participant> dds) : dds_(std::move(dds)) {
    if (!record.empty()) mcap_ = std::make_unique<bag::McapWriter>(record, bag::WriterOptions{});
  }
  bool active() const { return mcap_ || dds_; }

  /// A topic of type T with the QoS its real publisher offers; returns its handle.
  template <typename T>
  int topic(const std::string& name, const mw::Qos& qos) {
    const int h = static_cast<int>(topics_.size());
    Topic& t = topics_.emplace_back();
    if (mcap_) {
      const mw::TypeId id = mw::TypeTraits<T>::id;
      auto [it, fresh] = schemas_.emplace(id, static_cast<std::uint16_t>(schemas_.size() + 1));
      if (fresh) mcap_->add_schema({it->second, mw::type_name(id), bag::kSchemaEncoding, bag::duet_idl_text()});
      t.channel = static_cast<std::uint16_t>(h + 1);
      bag::Channel c{t.channel, it->second, name, bag::kMessageEncoding, bag::qos_metadata(qos)};
      c.metadata["duet.type"] = mw::type_name(id);
      mcap_->add_channel(c);
    }
    if (dds_) t.writer = std::make_shared<mw::Publisher<T>>(*dds_, name, qos);
    return h;
  }
  template <typename T>
  void publish(int handle, const T& v, std::int64_t log_time_ns) {
    Topic& t = topics_[static_cast<std::size_t>(handle)];
    if (mcap_) {
      mw::cdr_encode(v, bytes_);
      bag::Message m;
      m.channel_id = t.channel;
      m.sequence = ++t.sequence;
      m.log_time = m.publish_time = static_cast<std::uint64_t>(log_time_ns);
      m.data = bytes_.data();
      m.size = bytes_.size();
      mcap_->write(m);
    }
    if (dds_) static_cast<mw::Publisher<T>*>(t.writer.get())->publish(v);
  }
  /// Completes the recording (summary, footer). Throws BagError.
  void close() {
    if (mcap_) mcap_->close();
  }

 private:
  struct Topic {
    std::uint16_t channel{0};
    std::uint32_t sequence{0};
    std::shared_ptr<void> writer;
  };
  std::unique_ptr<bag::McapWriter> mcap_;
  std::unique_ptr<mw::Participant> dds_;
  std::map<mw::TypeId, std::uint16_t> schemas_;
  std::vector<Topic> topics_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace duet::lockstep
