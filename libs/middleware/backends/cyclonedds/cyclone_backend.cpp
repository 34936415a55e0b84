// SPDX-License-Identifier: Apache-2.0
// Cyclone DDS 0.10 backend (C API). With shm_callback_guard.cpp, the only files that include Cyclone headers.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>

#include "duet_msgs.h"  // idlc output (build/idl/cyclonedds)
#include "duet/mw/cdr.hpp"
#include "duet/mw/cdr_size.hpp"
#include "duet/mw/participant.hpp"
#include "shm_callback_guard.hpp"

namespace duet::mw::backends {
namespace {

[[noreturn]] void fail(const std::string& call, dds_return_t rc) {
  throw MiddlewareError(std::string("cyclonedds: ") + call + " failed: " + dds_strretcode(rc) + " (" +
                        std::to_string(rc) + ")");
}
dds_entity_t check(dds_entity_t e, const std::string& call) {
  if (e < 0) fail(call, e);
  return e;
}

// ---- value → C (borrowing the value's memory; strings and double sequences are not copied) ----
struct Scratch {
  std::vector<char*> strings;
  std::vector<duet_msg_PrimitiveError> errors;
  std::vector<duet_msg_KinematicFrame> frames;
};

inline void to_c(double v, double& c, Scratch&) { c = v; }
inline void to_c(std::int64_t v, int64_t& c, Scratch&) { c = v; }
inline void to_c(std::uint64_t v, uint64_t& c, Scratch&) { c = v; }
inline void to_c(std::uint32_t v, uint32_t& c, Scratch&) { c = v; }
inline void to_c(bool v, bool& c, Scratch&) { c = v; }
inline void to_c(const std::string& v, char*& c, Scratch&) { c = const_cast<char*>(v.c_str()); }
inline void to_c(const std::vector<double>& v, dds_sequence_double& c, Scratch&) {
  c._buffer = const_cast<double*>(v.data());
  c._length = c._maximum = static_cast<uint32_t>(v.size());
  c._release = false;
}
inline void to_c(const std::vector<std::string>& v, dds_sequence_string& c, Scratch& s) {
  if (s.strings.size() < v.size()) s.strings.resize(v.size());  // grows once per size increase
  for (std::size_t i = 0; i < v.size(); ++i) s.strings[i] = const_cast<char*>(v[i].c_str());
  c._buffer = s.strings.data();
  c._length = c._maximum = static_cast<uint32_t>(v.size());
  c._release = false;
}

inline void from_c(double c, double& v) { v = c; }
inline void from_c(int64_t c, std::int64_t& v) { v = c; }
inline void from_c(uint64_t c, std::uint64_t& v) { v = c; }
inline void from_c(uint32_t c, std::uint32_t& v) { v = c; }
inline void from_c(bool c, bool& v) { v = c; }
inline void from_c(const char* c, std::string& v) { v.assign(c ? c : ""); }
inline void from_c(const dds_sequence_double& c, std::vector<double>& v) { v.assign(c._buffer, c._buffer + c._length); }
inline void from_c(const dds_sequence_string& c, std::vector<std::string>& v) {
  v.resize(c._length);
  for (uint32_t i = 0; i < c._length; ++i) v[i].assign(c._buffer[i] ? c._buffer[i] : "");
}

#define DUET_TO_C(f) to_c(v.f, c.f, s);
#define DUET_FROM_C(f) from_c(c.f, v.f);
#define DUET_CONVERT(T)                                                                    \
  [[maybe_unused]] inline void to_c(const mw::T& v, duet_msg_##T& c, [[maybe_unused]] Scratch& s) { \
    DUET_FIELDS_##T(DUET_TO_C)                                                             \
  }                                                                                        \
  [[maybe_unused]] inline void from_c(const duet_msg_##T& c, mw::T& v) { DUET_FIELDS_##T(DUET_FROM_C) }

DUET_CONVERT(DualQuaternion)
DUET_CONVERT(Header)
DUET_CONVERT(PrimitiveError)

DUET_CONVERT(KinematicFrame)

// Sequences of structs: the elements converted into scratch (grows once per size increase), the sequence borrows it.
template <typename V, typename CSeq, typename CElem>
inline void struct_seq_to_c(const std::vector<V>& v, CSeq& c, std::vector<CElem>& elems, Scratch& s) {
  if (elems.size() < v.size()) elems.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) to_c(v[i], elems[i], s);
  c._buffer = elems.data();
  c._length = c._maximum = static_cast<uint32_t>(v.size());
  c._release = false;
}
template <typename CSeq, typename V>
inline void struct_seq_from_c(const CSeq& c, std::vector<V>& v) {
  v.resize(c._length);
  for (uint32_t i = 0; i < c._length; ++i) from_c(c._buffer[i], v[i]);
}
inline void to_c(const std::vector<PrimitiveError>& v, dds_sequence_duet_msg_PrimitiveError& c, Scratch& s) {
  struct_seq_to_c(v, c, s.errors, s);
}
inline void from_c(const dds_sequence_duet_msg_PrimitiveError& c, std::vector<PrimitiveError>& v) { struct_seq_from_c(c, v); }
inline void to_c(const std::vector<KinematicFrame>& v, dds_sequence_duet_msg_KinematicFrame& c, Scratch& s) {
  struct_seq_to_c(v, c, s.frames, s);
}
inline void from_c(const dds_sequence_duet_msg_KinematicFrame& c, std::vector<KinematicFrame>& v) { struct_seq_from_c(c, v); }

DUET_CONVERT(KinematicState)
DUET_CONVERT(JointVelocityCommand)
DUET_CONVERT(BaseOdometry)
DUET_CONVERT(HumanState)
DUET_CONVERT(FesCommand)
DUET_CONVERT(TaskStatus)
DUET_CONVERT(ComponentHealth)
DUET_CONVERT(Wrench)
DUET_CONVERT(TaskEvent)

// ---- per-type glue ----
struct TypeOps {
  const dds_topic_descriptor_t* desc;
  std::size_t c_size;
  void (*to)(const void* value, void* c, Scratch& s);
  void (*from)(const void* c, void* value);
};

template <typename V, typename C>
TypeOps ops(const dds_topic_descriptor_t* desc) {
  return {desc, sizeof(C), [](const void* v, void* c, Scratch& s) { to_c(*static_cast<const V*>(v), *static_cast<C*>(c), s); },
          [](const void* c, void* v) { from_c(*static_cast<const C*>(c), *static_cast<V*>(v)); }};
}

TypeOps type_ops(TypeId id) {
  switch (id) {
    case TypeId::kKinematicState: return ops<KinematicState, duet_msg_KinematicState>(&duet_msg_KinematicState_desc);
    case TypeId::kJointVelocityCommand:
      return ops<JointVelocityCommand, duet_msg_JointVelocityCommand>(&duet_msg_JointVelocityCommand_desc);
    case TypeId::kBaseOdometry: return ops<BaseOdometry, duet_msg_BaseOdometry>(&duet_msg_BaseOdometry_desc);
    case TypeId::kHumanState: return ops<HumanState, duet_msg_HumanState>(&duet_msg_HumanState_desc);
    case TypeId::kFesCommand: return ops<FesCommand, duet_msg_FesCommand>(&duet_msg_FesCommand_desc);
    case TypeId::kTaskStatus: return ops<TaskStatus, duet_msg_TaskStatus>(&duet_msg_TaskStatus_desc);
    case TypeId::kComponentHealth: return ops<ComponentHealth, duet_msg_ComponentHealth>(&duet_msg_ComponentHealth_desc);
    case TypeId::kWrench: return ops<Wrench, duet_msg_Wrench>(&duet_msg_Wrench_desc);
    case TypeId::kTaskEvent: return ops<TaskEvent, duet_msg_TaskEvent>(&duet_msg_TaskEvent_desc);
  }
  throw MiddlewareError("cyclonedds: unknown type id");
}

dds_qos_t* make_qos(const Qos& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, q.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                        : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  if (q.deadline_ns > 0) dds_qset_deadline(qos, q.deadline_ns);
  if (q.liveliness_lease_ns > 0) dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, q.liveliness_lease_ns);
  // Such a reader is also left out of iceoryx by Cyclone 0.10 (dds_reader_support_shm): it hears other
  // participants over UDP, and the participant's own writes no longer wake its shared-memory listener thread.
  if (q.ignore_own_participant) dds_qset_ignorelocal(qos, DDS_IGNORELOCAL_PARTICIPANT);
  // Pin XCDR1: what Fast DDS 2.9 speaks (docs/dds-vendors.md §1); already the default for @final types.
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

// Topic + QoS + writer or reader: what both endpoint kinds create first.
template <typename Create>
dds_entity_t create_endpoint(dds_entity_t participant, const TypeOps& ops, const std::string& topic, const Qos& q,
                             dds_entity_t& topic_out, Create create, const char* what) {
  topic_out = check(dds_create_topic(participant, ops.desc, topic.c_str(), nullptr, nullptr), "dds_create_topic(" + topic + ")");
  dds_qos_t* qos = make_qos(q);
  const dds_entity_t e = create(participant, topic_out, qos, nullptr);
  dds_delete_qos(qos);
  return check(e, std::string(what) + "(" + topic + ")");
}

// A value of a type chosen at run time and its CDR decoder.
struct ValueHolder {
  std::shared_ptr<void> value;
  std::string (*decode)(const std::vector<std::uint8_t>&, void*){nullptr};
};
ValueHolder holder_for(TypeId id) {
  return with_type(id, []<typename T>() {
    return ValueHolder{std::make_shared<T>(), [](const std::vector<std::uint8_t>& b, void* v) {
                         return cdr_decode(b.data(), b.size(), *static_cast<T*>(v));
                       }};
  });
}

class CycloneWriter final : public detail::WriterImpl {
 public:
  CycloneWriter(dds_entity_t participant, TypeId id, const std::string& topic, Qos q, bool serialized)
      : ops_(type_ops(id)), sample_(ops_.c_size, 0), serialized_(serialized) {
    q.ignore_own_participant = false;  // a reader's setting: on a writer it would also keep it out of iceoryx
    writer_ = create_endpoint(participant, ops_, topic, q, topic_, dds_create_writer, "dds_create_writer");
    if (serialized_) decoded_ = holder_for(id);
  }
  ~CycloneWriter() override { dds_delete(writer_); }
  void flush() override { dds_write_flush(writer_); }
  bool write(const void* value) override {
    if (serialized_) {
      // Cyclone 0.10 has no public call giving a writer's sertype (needed to wrap bytes in a serdata for
      // dds_writecdr): decode the bytes and write them typed. For Duet's @final types the bytes Cyclone then
      // sends equal the input (plain CDR has one encoding; the replay tests compare them).
      const auto& b = static_cast<const SerializedSample*>(value)->bytes;
      if (!decoded_.decode(b, decoded_.value.get()).empty()) return false;
      value = decoded_.value.get();
    }
    ops_.to(value, sample_.data(), scratch_);
    return dds_write(writer_, sample_.data()) == DDS_RETCODE_OK;
  }
  WriterStatus status() override {
    WriterStatus s;
    dds_publication_matched_status_t m;
    if (dds_get_publication_matched_status(writer_, &m) == DDS_RETCODE_OK) s.matched_readers = static_cast<int>(m.current_count);
    dds_offered_deadline_missed_status_t d;
    if (dds_get_offered_deadline_missed_status(writer_, &d) == DDS_RETCODE_OK) s.deadline_missed = d.total_count;
    dds_liveliness_lost_status_t l;
    if (dds_get_liveliness_lost_status(writer_, &l) == DDS_RETCODE_OK) s.liveliness_lost = l.total_count;
    return s;
  }

 private:
  TypeOps ops_;
  std::vector<unsigned char> sample_;  // the C struct, pointing into the value being written
  Scratch scratch_;
  bool serialized_;
  ValueHolder decoded_;
  dds_entity_t topic_{0}, writer_{0};
};

class CycloneReader final : public detail::ReaderImpl {
 public:
  CycloneReader(dds_entity_t participant, TypeId id, const std::string& topic, const Qos& q, bool serialized)
      : ops_(type_ops(id)), sample_(ops_.c_size, 0), serialized_(serialized), ignores_own_(q.ignore_own_participant) {
    reader_ = create_endpoint(participant, ops_, topic, q, topic_, dds_create_reader, "dds_create_reader");
    condition_ = check(dds_create_readcondition(reader_, DDS_ANY_STATE), "dds_create_readcondition");
    waitset_ = check(dds_create_waitset(participant), "dds_create_waitset");
    check(dds_waitset_attach(waitset_, condition_, 0), "dds_waitset_attach");
  }
  ~CycloneReader() override {
    dds_delete(waitset_);
    dds_delete(reader_);
    // The deserializer allocated the sample's strings and sequences; free them, not the struct itself.
    dds_sample_free(sample_.data(), ops_.desc, DDS_FREE_CONTENTS);
  }
  bool take(void* value, SampleInfo* info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    dds_sample_info_t si;
    if (serialized_) {
      for (;;) {
        ddsi_serdata* sd = nullptr;
        const dds_return_t n = dds_takecdr(reader_, &sd, 1, &si, DDS_ANY_STATE);
        if (n <= 0) return false;
        if (!si.valid_data) {
          ddsi_serdata_unref(sd);
          continue;
        }
        auto& b = static_cast<SerializedSample*>(value)->bytes;
        b.resize(ddsi_serdata_size(sd));
        ddsi_serdata_to_ser(sd, 0, b.size(), b.data());
        ddsi_serdata_unref(sd);
        if (info) info->source_timestamp_ns = si.source_timestamp, info->writer_id = si.publication_handle;
        return true;
      }
    }
    void* samples[1] = {sample_.data()};
    for (;;) {
      const dds_return_t n = dds_take(reader_, samples, &si, 1, 1);
      if (n <= 0) return false;
      if (!si.valid_data) continue;  // instance state change only
      ops_.from(sample_.data(), value);
      if (info) info->source_timestamp_ns = si.source_timestamp, info->writer_id = si.publication_handle;
      return true;
    }
  }
  bool wait(std::int64_t timeout_ns) override {
    return dds_waitset_wait(waitset_, nullptr, 0, timeout_ns) > 0;
  }
  ReaderStatus status() override {
    std::lock_guard<std::mutex> lock(status_mutex_);
    ReaderStatus s;
    dds_subscription_matched_status_t m;
    if (dds_get_subscription_matched_status(reader_, &m) == DDS_RETCODE_OK) {
      s.matched_writers = static_cast<int>(m.current_count);
      s.matched_total = m.total_count;
    }
    dds_requested_deadline_missed_status_t d;
    if (dds_get_requested_deadline_missed_status(reader_, &d) == DDS_RETCODE_OK) s.deadline_missed = d.total_count;
    dds_liveliness_changed_status_t l;
    if (dds_get_liveliness_changed_status(reader_, &l) == DDS_RETCODE_OK) {
      s.alive_writers = static_cast<int>(l.alive_count);
      if (l.not_alive_count_change > 0) liveliness_lost_ += static_cast<std::uint64_t>(l.not_alive_count_change);
    }
    s.liveliness_lost = liveliness_lost_;
    return s;
  }
  void set_on_data(std::function<void()> cb) override {
    {
      std::lock_guard<std::mutex> lock(cb_mutex_);  // a second call replaces the callback while it may run
      on_data_ = std::move(cb);
    }
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t, void* self) {
      auto* r = static_cast<CycloneReader*>(self);
      std::lock_guard<std::mutex> lock(r->cb_mutex_);
      if (r->on_data_) r->on_data_();
    });
    dds_set_listener(reader_, l);
    dds_delete_listener(l);
  }
  bool ignores_own_participant() const override { return ignores_own_; }

 private:
  TypeOps ops_;
  std::vector<unsigned char> sample_;  // reused C sample: Cyclone keeps its buffers when large enough
  bool serialized_;
  bool ignores_own_;
  std::mutex mutex_, status_mutex_, cb_mutex_;
  std::uint64_t liveliness_lost_{0};
  std::function<void()> on_data_;
  dds_entity_t topic_{0}, reader_{0}, condition_{0}, waitset_{0};
};

std::string config_xml(const ParticipantOptions& o) {
  std::string x = "<CycloneDDS><Domain id=\"any\"><General><Interfaces>";
  if (o.interface.empty()) x += "<NetworkInterface autodetermine=\"true\"/>";
  else if (o.interface.find('.') != std::string::npos)  // an IPv4 address
    x += "<NetworkInterface address=\"" + o.interface + "\" multicast=\"true\"/>";
  else
    x += "<NetworkInterface name=\"" + o.interface + "\" multicast=\"true\"/>";
  // Multicast for discovery only (issue #11, class 1). With AllowMulticast=true every Cyclone reader also announces
  // the domain's multicast data locator; once two Cyclone readers of one topic (the arm and a recorder, or
  // `duet topic echo`) are matched to a Fast DDS 2.9.1 reliable writer, that writer sends to the shared multicast
  // locator, for which it never opened an output channel, and Debian's Fast DDS (built with FASTDDS_STATISTICS and
  // assertions) aborts in OutputTrafficManager.hpp:87 `it != collection_.end()` — reproduced 3 of 3 with a Cyclone
  // recorder on the kuka_setpoint deployment. The vendor bug is upstream's (later releases log instead of
  // asserting; eProsima/Fast-DDS#3169, #3285 are the same assertion from other paths); the workaround is ours: data
  // goes unicast, which for Duet's one writer → one or two readers per topic costs nothing measurable.
  x += "</Interfaces><AllowMulticast>spdp</AllowMulticast></General>";
  if (o.socket_buffer_bytes > 0 || o.write_batch) {
    x += "<Internal>";
    if (o.socket_buffer_bytes > 0) {
      const std::string n = std::to_string(o.socket_buffer_bytes) + "B";
      x += "<SocketReceiveBufferSize min=\"" + n + "\"/><SocketSendBufferSize min=\"" + n + "\"/>";
    }
    if (o.write_batch) x += "<WriteBatch>true</WriteBatch>";
    x += "</Internal>";
  }
  // ParticipantIndex=auto gives well-known unicast ports, so Fast DDS peers find Cyclone at once
  // (docs/dds-vendors.md §2); the peer list adds unicast discovery where multicast is filtered.
  x += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>100</MaxAutoParticipantIndex><Peers>";
  std::vector<std::string> peers = o.peers;
  if (o.interface == "lo" && peers.empty()) peers.push_back("127.0.0.1");
  for (const std::string& p : peers) x += "<Peer address=\"" + p + "\"/>";
  x += "</Peers></Discovery>";
  if (o.shared_memory) {
    // iceoryx between this host's processes (RouDi checked by Participant::create). Its service names carry no
    // domain, so the prefix does: two deployments on one host never share a queue.
    x += "<SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel><Prefix>duet_d" + std::to_string(o.domain) +
         "</Prefix></SharedMemory>";
  }
  x += "</Domain></CycloneDDS>";
  return x;
}

struct DomainUse {
  dds_entity_t handle{0};  ///< from dds_create_domain; 0 when the domain existed before (not ours to delete)
  int participants{0};
};
std::mutex& domains_mutex() {
  static std::mutex m;
  return m;
}
std::map<int, DomainUse>& domains() {
  static std::map<int, DomainUse> d;
  return d;
}

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantOptions& o) : domain_(o.domain), shared_memory_(o.shared_memory) {
    // One domain object per process and id: created by the first participant, shared by the others, deleted with
    // the last (below).
    std::lock_guard<std::mutex> lock(domains_mutex());
    if (o.shared_memory && !shm_callback_guard_installed()) {
      static std::once_flag warned;
      std::call_once(warned, [] {
        std::fprintf(stderr, "cyclonedds: the shared-memory callback guard is not in effect in this program (libddsc's iceoryx "
                             "attach call does not reach it): a reader created while its publisher runs can crash the process "
                             "(docs/dds.md, \"Shared memory\")\n");
      });
    }
    const std::string xml = config_xml(o);
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(o.domain), xml.c_str());
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) fail("dds_create_domain(" + std::to_string(o.domain) + ")", d);
    DomainUse& use = domains()[o.domain];
    if (d > 0) use.handle = d;
    ++use.participants;
    dds_qos_t* qos = nullptr;
    if (!o.security_enclave.empty()) {
      // DDS-Security builtin plugins (Debian's libddsc finds libdds_security_* by name: docs/dds-vendors.md §4).
      const SecurityFiles f = security_files(o.security_enclave);
      qos = dds_create_qos();
      const auto set = [&](const char* k, const std::string& v) { dds_qset_prop(qos, k, v.c_str()); };
      set("dds.sec.auth.library.path", "dds_security_auth");
      set("dds.sec.auth.library.init", "init_authentication");
      set("dds.sec.auth.library.finalize", "finalize_authentication");
      set("dds.sec.crypto.library.path", "dds_security_crypto");
      set("dds.sec.crypto.library.init", "init_crypto");
      set("dds.sec.crypto.library.finalize", "finalize_crypto");
      set("dds.sec.access.library.path", "dds_security_ac");
      set("dds.sec.access.library.init", "init_access_control");
      set("dds.sec.access.library.finalize", "finalize_access_control");
      set("dds.sec.auth.identity_ca", "file:" + f.identity_ca);
      set("dds.sec.auth.identity_certificate", "file:" + f.certificate);
      set("dds.sec.auth.private_key", "file:" + f.private_key);
      set("dds.sec.access.permissions_ca", "file:" + f.permissions_ca);
      set("dds.sec.access.governance", "file:" + f.governance);
      set("dds.sec.access.permissions", "file:" + f.permissions);
    }
    const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(o.domain), qos, nullptr);
    if (qos) dds_delete_qos(qos);
    participant_ = check(p, "dds_create_participant(domain " + std::to_string(o.domain) + ")" +
                                (o.security_enclave.empty() ? std::string()
                                                            : " with security enclave " + o.security_enclave));
    // Built-in topic readers from the start, so that endpoints() sees everything discovered since.
    publications_ = check(dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                          "dds_create_reader(DCPSPublication)");
    subscriptions_ = check(dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                           "dds_create_reader(DCPSSubscription)");
  }
  std::vector<EndpointInfo> endpoints() override {
    std::vector<EndpointInfo> out;
    for (const dds_entity_t r : {publications_, subscriptions_}) {
      constexpr int kMax = 256;
      void* samples[kMax] = {nullptr};
      dds_sample_info_t infos[kMax];
      const dds_return_t n = dds_read(r, samples, infos, kMax, kMax);
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        EndpointInfo info;
        info.topic = e->topic_name ? e->topic_name : "";
        info.type = e->type_name ? e->type_name : "";
        info.is_writer = r == publications_;
        char guid[64];
        std::snprintf(guid, sizeof guid, "%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x", e->key.v[0],
                      e->key.v[1], e->key.v[2], e->key.v[3], e->key.v[4], e->key.v[5], e->key.v[6], e->key.v[7], e->key.v[8],
                      e->key.v[9], e->key.v[10], e->key.v[11], e->key.v[12], e->key.v[13], e->key.v[14], e->key.v[15]);
        info.guid = guid;
        if (e->qos) {
          dds_reliability_kind_t rk;
          dds_duration_t blocking;
          if (dds_qget_reliability(e->qos, &rk, &blocking))
            info.qos.reliability = rk == DDS_RELIABILITY_RELIABLE ? Reliability::kReliable : Reliability::kBestEffort;
          dds_durability_kind_t dk;
          if (dds_qget_durability(e->qos, &dk))
            info.qos.durability = dk == DDS_DURABILITY_VOLATILE ? Durability::kVolatile : Durability::kTransientLocal;
          info.qos.depth = 0;
          dds_duration_t d;
          if (dds_qget_deadline(e->qos, &d) && d != DDS_INFINITY) info.qos.deadline_ns = d;
          dds_liveliness_kind_t lk;
          if (dds_qget_liveliness(e->qos, &lk, &d) && d != DDS_INFINITY) info.qos.liveliness_lease_ns = d;
        }
        out.push_back(std::move(info));
      }
      if (n > 0) dds_return_loan(r, samples, n);
    }
    return out;
  }
  ~CycloneParticipant() override {
    std::lock_guard<std::mutex> lock(domains_mutex());
    dds_delete(participant_);
    // The last participant of a domain deletes it, which joins its threads now. Left to the library's own exit
    // handler, a secure domain's handshake threads ran on after OpenSSL's atexit cleanup had freed its locks, and
    // segfaulted in 1 of ~5 exits (pthread_rwlock_rdlock on NULL, seen with DDS-Security on).
    auto it = domains().find(domain_);
    if (it != domains().end() && --it->second.participants == 0) {
      if (it->second.handle > 0) dds_delete(it->second.handle);
      domains().erase(it);
    }
  }
  Backend backend() const override { return Backend::kCycloneDds; }
  int domain() const override { return domain_; }
  std::unique_ptr<detail::WriterImpl> create_writer(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<CycloneWriter>(participant_, t, topic, on_transport(q), false);
  }
  std::unique_ptr<detail::ReaderImpl> create_reader(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<CycloneReader>(participant_, t, topic, on_transport(q), false);
  }
  std::unique_ptr<detail::WriterImpl> create_serialized_writer(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<CycloneWriter>(participant_, t, topic, on_transport(q), true);
  }
  std::unique_ptr<detail::ReaderImpl> create_serialized_reader(TypeId t, const std::string& topic, const Qos& q) override {
    return std::make_unique<CycloneReader>(participant_, t, topic, on_transport(q), true);
  }

 private:
  // Cyclone 0.10 uses iceoryx only for endpoints without a DDS deadline (dds_writer_support_shm): with shared
  // memory on, Duet's state topics go without one — nothing in Duet acts on the deadline event; freshness is
  // judged from the stamps (docs/dds.md, "Shared memory").
  Qos on_transport(Qos q) const {
    if (shared_memory_) q.deadline_ns = 0;
    return q;
  }
  int domain_;
  bool shared_memory_;
  dds_entity_t participant_{0}, publications_{0}, subscriptions_{0};
};

}  // namespace

std::unique_ptr<Participant> create_cyclonedds(const ParticipantOptions& o) {
  return std::make_unique<CycloneParticipant>(o);
}

}  // namespace duet::mw::backends
