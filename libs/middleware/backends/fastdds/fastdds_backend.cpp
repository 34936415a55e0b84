// SPDX-License-Identifier: Apache-2.0
// Fast DDS 2.9 backend (DDS-PSM C++ API). The only file that includes Fast DDS headers.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "duet_msgs.h"  // fastddsgen output (build/idl/fastdds)
#include "duet_msgsPubSubTypes.h"
#include "duet/mw/participant.hpp"

namespace duet::mw::backends {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using RC = eprosima::fastrtps::types::ReturnCode_t;

// ---- value ↔ generated type (fastddsgen accessors return references) ----
inline void to_f(double v, double& f) { f = v; }
inline void to_f(std::int64_t v, int64_t& f) { f = v; }
inline void to_f(std::uint64_t v, uint64_t& f) { f = v; }
inline void to_f(std::uint32_t v, uint32_t& f) { f = v; }
inline void to_f(bool v, bool& f) { f = v; }
inline void to_f(const std::string& v, std::string& f) { f.assign(v); }
inline void to_f(const std::vector<double>& v, std::vector<double>& f) { f.assign(v.begin(), v.end()); }
inline void to_f(const std::vector<std::string>& v, std::vector<std::string>& f) {
  f.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) f[i].assign(v[i]);
}
template <typename F>
inline void from_f(const F& f, F& v) { v = f; }
inline void from_f(const int64_t& f, std::int64_t& v) { v = f; }
inline void from_f(const std::string& f, std::string& v) { v.assign(f); }
inline void from_f(const std::vector<double>& f, std::vector<double>& v) { v.assign(f.begin(), f.end()); }
inline void from_f(const std::vector<std::string>& f, std::vector<std::string>& v) {
  v.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) v[i].assign(f[i]);
}

#define DUET_TO_F(f) to_f(v.f, g.f());
#define DUET_FROM_F(f) from_f(g.f(), v.f);
#define DUET_CONVERT(T)                                                                                    \
  [[maybe_unused]] inline void to_f(const mw::T& v, duet::msg::T& g) { DUET_FIELDS_##T(DUET_TO_F) }      \
  [[maybe_unused]] inline void from_f(const duet::msg::T& g, mw::T& v) { DUET_FIELDS_##T(DUET_FROM_F) }

DUET_CONVERT(DualQuaternion)
DUET_CONVERT(Header)
DUET_CONVERT(PrimitiveError)

DUET_CONVERT(KinematicFrame)

template <typename V, typename G>
inline void struct_seq_to_f(const std::vector<V>& v, std::vector<G>& f) {
  f.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) to_f(v[i], f[i]);
}
template <typename G, typename V>
inline void struct_seq_from_f(const std::vector<G>& f, std::vector<V>& v) {
  v.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) from_f(f[i], v[i]);
}
inline void to_f(const std::vector<PrimitiveError>& v, std::vector<duet::msg::PrimitiveError>& f) { struct_seq_to_f(v, f); }
inline void from_f(const std::vector<duet::msg::PrimitiveError>& f, std::vector<PrimitiveError>& v) { struct_seq_from_f(f, v); }
inline void to_f(const std::vector<KinematicFrame>& v, std::vector<duet::msg::KinematicFrame>& f) { struct_seq_to_f(v, f); }
inline void from_f(const std::vector<duet::msg::KinematicFrame>& f, std::vector<KinematicFrame>& v) { struct_seq_from_f(f, v); }

DUET_CONVERT(KinematicState)
DUET_CONVERT(JointVelocityCommand)
DUET_CONVERT(BaseOdometry)
DUET_CONVERT(HumanState)
DUET_CONVERT(FesCommand)
DUET_CONVERT(TaskStatus)
DUET_CONVERT(ComponentHealth)
DUET_CONVERT(Wrench)
DUET_CONVERT(TaskEvent)

// A generated sample plus its converters, behind one small interface.
struct SampleSlot {
  virtual ~SampleSlot() = default;
  virtual void* data() = 0;
  virtual void from_value(const void* v) = 0;
  virtual void to_value(void* v) const = 0;
};
template <typename V, typename G>
struct Slot final : SampleSlot {
  G g;
  void* data() override { return &g; }
  void from_value(const void* v) override { to_f(*static_cast<const V*>(v), g); }
  void to_value(void* v) const override { from_f(g, *static_cast<V*>(v)); }
};

std::unique_ptr<SampleSlot> make_slot(TypeId id) {
  switch (id) {
    case TypeId::kKinematicState: return std::make_unique<Slot<KinematicState, duet::msg::KinematicState>>();
    case TypeId::kJointVelocityCommand:
      return std::make_unique<Slot<JointVelocityCommand, duet::msg::JointVelocityCommand>>();
    case TypeId::kBaseOdometry: return std::make_unique<Slot<BaseOdometry, duet::msg::BaseOdometry>>();
    case TypeId::kHumanState: return std::make_unique<Slot<HumanState, duet::msg::HumanState>>();
    case TypeId::kFesCommand: return std::make_unique<Slot<FesCommand, duet::msg::FesCommand>>();
    case TypeId::kTaskStatus: return std::make_unique<Slot<TaskStatus, duet::msg::TaskStatus>>();
    case TypeId::kComponentHealth: return std::make_unique<Slot<ComponentHealth, duet::msg::ComponentHealth>>();
    case TypeId::kWrench: return std::make_unique<Slot<Wrench, duet::msg::Wrench>>();
    case TypeId::kTaskEvent: return std::make_unique<Slot<TaskEvent, duet::msg::TaskEvent>>();
  }
  throw MiddlewareError("fastdds: unknown type id");
}

// Serialized samples need no conversion: a write serializes the caller's sample itself (Fast DDS copies it into
// its payload during write()), and a take hands the received bytes over by swapping buffers.
struct SerializedSlot final : SampleSlot {
  mutable SerializedSample received;
  const SerializedSample* to_write{nullptr};
  void* data() override { return to_write ? const_cast<SerializedSample*>(to_write) : &received; }
  void from_value(const void* v) override { to_write = static_cast<const SerializedSample*>(v); }
  void to_value(void* v) const override { std::swap(static_cast<SerializedSample*>(v)->bytes, received.bytes); }
};

// A type registered under a Duet type's name whose data is the bytes on the wire (encapsulation included, as in
// Fast DDS's own payloads), so its endpoints match the typed ones of other participants.
class SerializedPubSubType final : public fdds::TopicDataType {
 public:
  SerializedPubSubType(const std::string& name, std::uint32_t max_size) {
    setName(name.c_str());
    m_typeSize = max_size;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& b = static_cast<SerializedSample*>(data)->bytes;
    if (b.size() < 4 || b.size() > payload->max_size) return false;
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = b[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    static_cast<SerializedSample*>(data)->bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<SerializedSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new SerializedSample(); }
  void deleteData(void* data) override { delete static_cast<SerializedSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

fdds::TypeSupport make_type(TypeId id);

fdds::TypeSupport make_serialized_type(TypeId id) {
  const fdds::TypeSupport typed = make_type(id);
  return fdds::TypeSupport(new SerializedPubSubType(typed.get_type_name(), typed->m_typeSize));
}

fdds::TypeSupport make_type(TypeId id) {
  switch (id) {
    case TypeId::kKinematicState: return fdds::TypeSupport(new duet::msg::KinematicStatePubSubType());
    case TypeId::kJointVelocityCommand: return fdds::TypeSupport(new duet::msg::JointVelocityCommandPubSubType());
    case TypeId::kBaseOdometry: return fdds::TypeSupport(new duet::msg::BaseOdometryPubSubType());
    case TypeId::kHumanState: return fdds::TypeSupport(new duet::msg::HumanStatePubSubType());
    case TypeId::kFesCommand: return fdds::TypeSupport(new duet::msg::FesCommandPubSubType());
    case TypeId::kTaskStatus: return fdds::TypeSupport(new duet::msg::TaskStatusPubSubType());
    case TypeId::kComponentHealth: return fdds::TypeSupport(new duet::msg::ComponentHealthPubSubType());
    case TypeId::kWrench: return fdds::TypeSupport(new duet::msg::WrenchPubSubType());
    case TypeId::kTaskEvent: return fdds::TypeSupport(new duet::msg::TaskEventPubSubType());
  }
  throw MiddlewareError("fastdds: unknown type id");
}

Duration_t duration(std::int64_t ns) {
  return Duration_t(static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000));
}

template <typename Q>
void apply(const Qos& q, Q& out) {
  out.reliability().kind = q.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                    : fdds::BEST_EFFORT_RELIABILITY_QOS;
  out.durability().kind = q.durability == Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                       : fdds::VOLATILE_DURABILITY_QOS;
  out.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  out.history().depth = q.depth;
  if (q.deadline_ns > 0) out.deadline().period = duration(q.deadline_ns);
  if (q.liveliness_lease_ns > 0) {
    out.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    out.liveliness().lease_duration = duration(q.liveliness_lease_ns);
    out.liveliness().announcement_period = duration(q.liveliness_lease_ns / 3);
  }
}

class FastParticipant;

std::unique_ptr<SampleSlot> slot_for(TypeId id, bool serialized) {
  if (serialized) return std::make_unique<SerializedSlot>();
  return make_slot(id);
}

std::uint64_t writer_id(const fdds::InstanceHandle_t& h) {
  std::uint64_t a = 0, b = 0;
  std::memcpy(&a, h.value, 8);
  std::memcpy(&b, h.value + 8, 8);
  return a ^ (b * 0x9E3779B97F4A7C15ULL);
}

// The DDS participant and its topics, owned jointly by the Participant and every endpoint made from it: whichever
// goes last deletes them, so an endpoint that outlives its Participant object still tears down safely (its
// publisher or subscriber first, then — if it was the last — the topics and the participant).
struct FastDomain {
  fdds::DomainParticipant* participant{nullptr};
  std::map<std::string, fdds::Topic*> topics;
  ~FastDomain() {
    if (!participant) return;
    for (auto& [name, t] : topics) participant->delete_topic(t);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

class FastWriter final : public detail::WriterImpl {
 public:
  FastWriter(std::shared_ptr<FastDomain> d, fdds::Topic* topic, TypeId id, const Qos& q, bool serialized)
      : slot_(slot_for(id, serialized)), domain_(std::move(d)) {
    publisher_ = domain_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (!publisher_) throw MiddlewareError("fastdds: create_publisher failed");
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    apply(q, wq);
    // Preallocated history and no data-sharing: the write path reuses its cache changes.
    wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    wq.data_sharing().off();
    writer_ = publisher_->create_datawriter(topic, wq);
    if (!writer_) {
      domain_->participant->delete_publisher(publisher_);
      throw MiddlewareError("fastdds: create_datawriter(" + topic->get_name() + ") failed");
    }
  }
  ~FastWriter() override {
    publisher_->delete_datawriter(writer_);
    domain_->participant->delete_publisher(publisher_);
  }
  bool write(const void* value) override {
    slot_->from_value(value);
    return writer_->write(slot_->data());
  }
  WriterStatus status() override {
    WriterStatus s;
    fdds::PublicationMatchedStatus m;
    if (writer_->get_publication_matched_status(m) == RC::RETCODE_OK) s.matched_readers = m.current_count;
    fdds::OfferedDeadlineMissedStatus d;
    if (writer_->get_offered_deadline_missed_status(d) == RC::RETCODE_OK) s.deadline_missed = static_cast<std::uint64_t>(d.total_count);
    fdds::LivelinessLostStatus l;
    if (writer_->get_liveliness_lost_status(l) == RC::RETCODE_OK) s.liveliness_lost = static_cast<std::uint64_t>(l.total_count);
    return s;
  }

 private:
  std::unique_ptr<SampleSlot> slot_;
  std::shared_ptr<FastDomain> domain_;
  fdds::Publisher* publisher_{nullptr};
  fdds::DataWriter* writer_{nullptr};
};

class FastReader final : public detail::ReaderImpl, public fdds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<FastDomain> d, fdds::Topic* topic, TypeId id, const Qos& q, bool serialized)
      : slot_(slot_for(id, serialized)), domain_(std::move(d)) {
    subscriber_ = domain_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!subscriber_) throw MiddlewareError("fastdds: create_subscriber failed");
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    apply(q, rq);
    rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    rq.data_sharing().off();
    // The listener is given at creation, never set on a live reader: Fast DDS may deliver on its threads from the
    // first match on, and on_data_ (below) is read under cb_mutex_ — a planner crashed (SIGSEGV at start-up, once
    // in a CI run) when the listener was installed on a reader already receiving 4 kHz of states.
    reader_ = subscriber_->create_datareader(topic, rq, this, fdds::StatusMask::data_available());
    if (!reader_) {
      domain_->participant->delete_subscriber(subscriber_);
      throw MiddlewareError("fastdds: create_datareader(" + topic->get_name() + ") failed");
    }
  }
  ~FastReader() override {
    {
      std::lock_guard<std::mutex> lock(cb_mutex_);
      on_data_ = nullptr;
    }
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    domain_->participant->delete_subscriber(subscriber_);
  }
  bool take(void* value, SampleInfo* info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::SampleInfo si;
    while (reader_->take_next_sample(slot_->data(), &si) == RC::RETCODE_OK) {
      if (!si.valid_data) continue;
      slot_->to_value(value);
      if (info) {
        info->source_timestamp_ns = static_cast<std::int64_t>(si.source_timestamp.seconds()) * 1000000000 +
                                    si.source_timestamp.nanosec();
        info->writer_id = writer_id(si.publication_handle);
      }
      return true;
    }
    return false;
  }
  bool wait(std::int64_t timeout_ns) override {
    if (reader_->get_unread_count() > 0) return true;
    return reader_->wait_for_unread_message(duration(timeout_ns));
  }
  ReaderStatus status() override {
    std::lock_guard<std::mutex> lock(status_mutex_);
    ReaderStatus s;
    fdds::SubscriptionMatchedStatus m;
    if (reader_->get_subscription_matched_status(m) == RC::RETCODE_OK) {
      s.matched_writers = m.current_count;
      s.matched_total = static_cast<std::uint64_t>(m.total_count);
    }
    fdds::RequestedDeadlineMissedStatus d;
    if (reader_->get_requested_deadline_missed_status(d) == RC::RETCODE_OK) s.deadline_missed = static_cast<std::uint64_t>(d.total_count);
    fdds::LivelinessChangedStatus l;
    if (reader_->get_liveliness_changed_status(l) == RC::RETCODE_OK) {
      s.alive_writers = l.alive_count;
      if (l.not_alive_count_change > 0) liveliness_lost_ += static_cast<std::uint64_t>(l.not_alive_count_change);
    }
    s.liveliness_lost = liveliness_lost_;
    return s;
  }
  void set_on_data(std::function<void()> cb) override {
    std::lock_guard<std::mutex> lock(cb_mutex_);
    on_data_ = std::move(cb);
  }
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard<std::mutex> lock(cb_mutex_);  // (callbacks are short: a wake-up, or taking into a queue)
    if (on_data_) on_data_();
  }

 private:
  std::unique_ptr<SampleSlot> slot_;
  std::mutex mutex_, status_mutex_, cb_mutex_;
  std::uint64_t liveliness_lost_{0};
  std::function<void()> on_data_;
  std::shared_ptr<FastDomain> domain_;
  fdds::Subscriber* subscriber_{nullptr};
  fdds::DataReader* reader_{nullptr};
};

// Keeps what discovery reported, keyed by endpoint GUID.
class DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& i) override {
    update(i.info, true, i.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& i) override {
    update(i.info, false, i.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }
  // Handshakes: a participant discovered (before authentication, in 2.9.1's PDPListener) and not yet authorized
  // or refused is in `pending_`, with when it was discovered.
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& i) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string prefix = to_string(i.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    if (i.status == S::DISCOVERED_PARTICIPANT) {
      if (i.info.identity_token_.class_id().empty()) return;  // no identity: it never handshakes (refused unheard)
      if (!settled_.count(prefix)) pending_.emplace(prefix, mono_now());
    } else if (i.status == S::REMOVED_PARTICIPANT || i.status == S::DROPPED_PARTICIPANT) {
      pending_.erase(prefix);
      settled_.erase(prefix);
    }
  }
  void onParticipantAuthentication(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& i) override {
    const std::string prefix = to_string(i.guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    pending_.erase(prefix);
    settled_.insert(prefix);  // authorized or refused: an answer either way
  }
  std::vector<std::string> unfinished(std::int64_t older_than_ns) {
    const std::int64_t now = mono_now();
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> v;
    for (const auto& [prefix, since] : pending_)
      if (now - since >= older_than_ns) v.push_back("participant " + prefix + ", " + std::to_string((now - since) / 1000000000) + " s");
    return v;
  }
  std::vector<EndpointInfo> snapshot() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<EndpointInfo> v;
    for (const auto& [g, e] : endpoints_) v.push_back(e);
    return v;
  }

 private:
  // WriterProxyData and ReaderProxyData share these members.
  template <typename ProxyData>
  void update(const ProxyData& p, bool writer, bool removed) {
    const std::string guid = to_string(p.guid());
    std::lock_guard<std::mutex> lock(mutex_);
    if (removed) {
      endpoints_.erase(guid);
      return;
    }
    EndpointInfo e;
    e.topic = p.topicName().to_string();
    e.type = p.typeName().to_string();
    e.is_writer = writer;
    e.guid = guid;
    const auto& q = p.m_qos;
    e.qos.reliability = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? Reliability::kReliable : Reliability::kBestEffort;
    e.qos.durability = q.m_durability.kind == fdds::VOLATILE_DURABILITY_QOS ? Durability::kVolatile : Durability::kTransientLocal;
    e.qos.depth = 0;  // not announced
    e.qos.deadline_ns = to_ns(q.m_deadline.period);
    e.qos.liveliness_lease_ns = to_ns(q.m_liveliness.lease_duration);
    endpoints_[guid] = std::move(e);
  }
  static std::int64_t to_ns(const Duration_t& d) {
    if (d == eprosima::fastrtps::c_TimeInfinite) return 0;
    return static_cast<std::int64_t>(d.seconds) * 1000000000 + d.nanosec;
  }
  template <typename Id>
  static std::string to_string(const Id& g) {
    std::ostringstream s;
    s << g;
    return s.str();
  }
  static std::int64_t mono_now() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  std::mutex mutex_;
  std::map<std::string, EndpointInfo> endpoints_;
  std::map<std::string, std::int64_t> pending_;  // guid prefix → when discovered (no handshake answer yet)
  std::set<std::string> settled_;                // guid prefixes whose handshake ended (authorized or refused)
};

// DUET_FASTDDS_LOG=warning: Fast DDS's own warnings on standard output beside its errors (the default shows errors
// only), e.g. to see why a secure participant never matched another. Read once per process.
void apply_vendor_log_setting() {
  static const bool applied = [] {
    const char* v = std::getenv("DUET_FASTDDS_LOG");
    if (v && std::string(v) == "warning") fdds::Log::SetVerbosity(fdds::Log::Kind::Warning);
    return true;
  }();
  (void)applied;
}

constexpr std::uint32_t kShmHealthCheckMs = 10'000;  // shared-memory port watchdog period (FastParticipant)

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const ParticipantOptions& o) : domain_(o.domain), security_(!o.security_enclave.empty()) {
    apply_vendor_log_setting();
    fdds::DomainParticipantQos pq = fdds::PARTICIPANT_QOS_DEFAULT;
    // Not the identity's name: discovery travels in clear text even with DDS-Security, and secure_test asserts that
    // no component's name does (a first version of unfinished_handshakes named peers so, and the test caught it).
    pq.name("duet");
    // UDP, restricted to the interface when one is named; shared memory beside it only when asked for (the
    // builtin set would add it silently: docs/dds-vendors.md §3).
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    if (!o.interface.empty()) udp->interfaceWhiteList.push_back(o.interface == "lo" ? "127.0.0.1" : o.interface);
    if (o.shared_memory) {
      // Fast DDS 2.9.1's port watchdog calls a listener blocked when its waiting thread has not woken within one
      // health-check period (default 1 s; it wakes every third of it) and then marks the port not ok; the port is
      // regenerated, but a writer can keep pushing into the old one (fixed upstream in 2.9.2, #3700 and #3712), so a
      // pair of participants on one host may never hear each other again. A starved thread on a loaded host is not
      // a dead process: 10 s (a real crash is still found, 10–20 s later). See docs/dds.md.
      auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
      shm->healthy_check_timeout_ms(kShmHealthCheckMs);
      pq.transport().user_transports.push_back(shm);
    }
    pq.transport().user_transports.push_back(udp);
    if (!o.peers.empty()) {
      // Unicast peers, and keep the multicast locator: unicast-only SPDP slows Cyclone discovery (docs/dds-vendors.md §2).
      for (const std::string& ip : o.peers) {
        eprosima::fastrtps::rtps::Locator_t loc;
        eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, ip);
        pq.wire_protocol().builtin.initialPeersList.push_back(loc);
      }
      eprosima::fastrtps::rtps::Locator_t mc;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(mc, "239.255.0.1");
      mc.port = static_cast<uint32_t>(7400 + 250 * o.domain);
      pq.wire_protocol().builtin.initialPeersList.push_back(mc);
    }
    if (o.socket_buffer_bytes > 0) {
      pq.transport().listen_socket_buffer_size = static_cast<uint32_t>(o.socket_buffer_bytes);
      pq.transport().send_socket_buffer_size = static_cast<uint32_t>(o.socket_buffer_bytes);
      udp->receiveBufferSize = udp->sendBufferSize = static_cast<uint32_t>(o.socket_buffer_bytes);
    }
    if (!o.security_enclave.empty()) {
      // DDS-Security builtin plugins (the Debian build has them: docs/dds-vendors.md §4), files as file:// URIs.
      const SecurityFiles f = security_files(o.security_enclave);
      auto& props = pq.properties().properties();
      const auto set = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
      set("dds.sec.auth.plugin", "builtin.PKI-DH");
      set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
      set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
      set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
      set("dds.sec.access.plugin", "builtin.Access-Permissions");
      set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
      set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
      set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
      set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    }
    dds_->participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(o.domain), pq, &discovery_, fdds::StatusMask::none());
    participant_ = dds_->participant;
    if (!participant_)
      throw MiddlewareError("fastdds: create_participant(domain " + std::to_string(o.domain) + ") failed" +
                            (o.security_enclave.empty() ? std::string()
                                                        : " (security enclave " + o.security_enclave +
                                                              ": a certificate, key or signed document the plugins refused)"));
  }
  // The discovery listener is this object's: detached here; the participant itself goes with its last endpoint.
  ~FastParticipant() override { participant_->set_listener(nullptr); }
  Backend backend() const override { return Backend::kFastDds; }
  int domain() const override { return domain_; }
  std::vector<EndpointInfo> endpoints() override { return discovery_.snapshot(); }
  std::vector<std::string> unfinished_handshakes(std::int64_t older_than_ns) override {
    return security_ ? discovery_.unfinished(older_than_ns) : std::vector<std::string>{};
  }
  std::unique_ptr<detail::WriterImpl> create_writer(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<FastWriter>(dds_, topic_for(t, topic, false), t, q, false);
  }
  std::unique_ptr<detail::ReaderImpl> create_reader(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<FastReader>(dds_, topic_for(t, topic, false), t, q, false);
  }
  std::unique_ptr<detail::WriterImpl> create_serialized_writer(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<FastWriter>(dds_, topic_for(t, topic, true), t, q, true);
  }
  std::unique_ptr<detail::ReaderImpl> create_serialized_reader(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<FastReader>(dds_, topic_for(t, topic, true), t, q, true);
  }

 private:
  fdds::Topic* topic_for(TypeId t, const std::string& name, bool serialized) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto kind = serialized_types_.find(type_name(t));
    if (kind != serialized_types_.end() && kind->second != serialized)
      throw MiddlewareError(std::string("fastdds: type ") + type_name(t) + " is used both typed and serialized in one participant; "
                            "give the serialized endpoints a participant of their own");
    if (auto it = dds_->topics.find(name); it != dds_->topics.end()) return it->second;
    fdds::TypeSupport ts = serialized ? make_serialized_type(t) : make_type(t);
    if (participant_->find_type(ts.get_type_name()).empty()) ts.register_type(participant_);
    serialized_types_[type_name(t)] = serialized;
    fdds::Topic* topic = participant_->create_topic(name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!topic) throw MiddlewareError("fastdds: create_topic(" + name + ", " + ts.get_type_name() + ") failed");
    dds_->topics[name] = topic;
    return topic;
  }
  int domain_;
  bool security_;
  DiscoveryListener discovery_;
  std::mutex mutex_;
  std::map<std::string, bool> serialized_types_;  // type name → registered serialized
  std::shared_ptr<FastDomain> dds_ = std::make_shared<FastDomain>();
  fdds::DomainParticipant* participant_{nullptr};  // dds_->participant, for this object's own calls
};

}  // namespace

std::unique_ptr<Participant> create_fastdds(const ParticipantOptions& o) { return std::make_unique<FastParticipant>(o); }

}  // namespace duet::mw::backends
