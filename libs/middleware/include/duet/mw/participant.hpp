// SPDX-License-Identifier: Apache-2.0
#pragma once
// Vendor-neutral DDS: a participant on a domain with a backend chosen at run time (one binary holds both),
// typed publishers and subscribers, QoS, and the events the planner needs (matched counts, deadline missed,
// liveliness lost). No vendor header is visible here.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/mw/messages.hpp"
#include "duet/mw/qos.hpp"

namespace duet::mw {

enum class Backend { kFastDds, kCycloneDds };
const char* backend_name(Backend b);
/// Parses "fastdds" | "cyclonedds". Throws ConfigError naming the value.
Backend parse_backend(const std::string& s);
/// DUET_DDS if set (fastdds|cyclonedds), else `fallback`. Throws ConfigError on a bad value.
Backend backend_from_env(Backend fallback = Backend::kCycloneDds);

/// A backend call that failed: names the backend, the call and the vendor's code.
class MiddlewareError : public Error {
 public:
  using Error::Error;
};

struct ParticipantOptions {
  int domain{0};  ///< 0..230
  Backend backend{Backend::kCycloneDds};
  /// Network interface to use: a name ("lo" for loopback only, "eth0") or an IPv4 address of this host
  /// (Fast DDS whitelists by address: give an address for it). Empty = the vendor picks, which suits a LAN.
  std::string interface;
  /// Unicast peers (IP addresses) in addition to multicast discovery.
  std::vector<std::string> peers;
  /// UDP socket send/receive buffer size to ask the kernel for (0 = the vendor's default). A recorder of
  /// 100k+ samples/s needs megabytes; the kernel caps it at net.core.rmem_max / wmem_max.
  std::size_t socket_buffer_bytes{0};
  /// Cyclone DDS: pack several samples into one UDP datagram (Internal/WriteBatch) — for high-rate publishers of
  /// small samples, at the cost of a little latency. Fast DDS: no equivalent, ignored.
  bool write_batch{false};
  /// DDS-Security: a keystore enclave directory (cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
  /// governance.p7s, permissions.p7s — what `duet keys issue` writes). Empty = no security. The participant then
  /// authenticates (PKI-DH), is access-controlled by its permissions and encrypts (AES-GCM-GMAC) as the governance
  /// says; a participant of another vendor cannot join reliably (docs/dds-vendors.md §5).
  std::string security_enclave;
  /// Shared memory between the processes of one host, UDP between hosts (docs/dds.md, "Shared memory"): Cyclone DDS
  /// through iceoryx (its daemon RouDi must run on the host — `duet launch` starts it — and not with DDS-Security:
  /// refused), Fast DDS through its shared-memory transport beside UDP. Off = UDP only for both vendors.
  bool shared_memory{false};
};

/// The environment's part of the one rule every participant Duet makes follows (docs/dds-vendors.md, "Which network
/// interface"): a component's own file first, then the environment — DUET_DDS, DUET_DOMAIN, DUET_INTERFACE,
/// DUET_PEERS (comma-separated addresses), DUET_SECURITY, DUET_SHARED_MEMORY (1|0|true|false) — then a tool's flags. Fills in what `o` leaves unset
/// (domain 0, an empty interface, no peers, no enclave); the backend is DUET_DDS's only when `backend_too`.
/// Throws ConfigError naming the variable for a bad value.
void fill_from_environment(ParticipantOptions& o, bool backend_too = false);
/// A tool's starting point: everything from the environment (then its flags override).
inline ParticipantOptions options_from_environment() {
  ParticipantOptions o;
  fill_from_environment(o, true);
  return o;
}
/// "a,b,,c" → {a, b, c}.
std::vector<std::string> split_peers(const std::string& comma_separated);

/// The six files of an enclave as absolute paths. Throws ConfigError naming a missing file.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
};
SecurityFiles security_files(const std::string& enclave_dir);

struct WriterStatus {
  int matched_readers{0};
  std::uint64_t deadline_missed{0};  ///< offered deadline missed, total
  std::uint64_t liveliness_lost{0};  ///< total
};
struct ReaderStatus {
  int matched_writers{0};
  std::uint64_t deadline_missed{0};    ///< requested deadline missed, total
  int alive_writers{0};                ///< writers currently alive (liveliness)
  std::uint64_t liveliness_lost{0};    ///< times a matched writer went from alive to not alive
  std::uint64_t matched_total{0};      ///< writers matched since the reader was created (one that came and went counts)
};

/// What a reader got besides the sample.
struct SampleInfo {
  std::int64_t source_timestamp_ns{0};
  std::uint64_t writer_id{0};  ///< identifies the sending writer on this reader (its instance handle, hashed)
};

/// A sample exactly as it is on the wire: the 4-byte encapsulation header (00 01 00 00 = CDR little endian)
/// followed by the XCDR1 body. What `duet record` stores and `duet replay` sends.
struct SerializedSample {
  std::vector<std::uint8_t> bytes;
};

/// A writer or reader seen through discovery (remote or local).
struct EndpointInfo {
  std::string topic;
  std::string type;   ///< registered type name, e.g. "duet::msg::KinematicState"
  bool is_writer{false};
  std::string guid;   ///< hex GUID of the endpoint
  Qos qos;            ///< as announced; history depth is not announced by RTPS (reported as 0)
};

/// Why a writer and a reader with these QoS would not match (empty when compatible). RxO rules of DDS.
std::string incompatibility(const Qos& writer, const Qos& reader);

namespace detail {
class WriterImpl {
 public:
  virtual ~WriterImpl() = default;
  virtual bool write(const void* sample) = 0;  ///< false on a vendor error (counted)
  virtual WriterStatus status() = 0;
  virtual void flush() {}  ///< sends what write batching still holds (Cyclone WriteBatch)
};
class ReaderImpl {
 public:
  virtual ~ReaderImpl() = default;
  virtual bool take(void* sample, SampleInfo* info) = 0;  ///< false when nothing was available
  virtual bool wait(std::int64_t timeout_ns) = 0;         ///< true when data is available
  virtual ReaderStatus status() = 0;
  /// `cb` runs on a middleware thread whenever data arrives.
  virtual void set_on_data(std::function<void()> cb) = 0;
  /// Whether Qos::ignore_own_participant was asked for and the vendor applies it.
  virtual bool ignores_own_participant() const { return false; }
};
}  // namespace detail

class Participant {
 public:
  /// Creates a participant. An empty interface or peer list is taken from DUET_INTERFACE / DUET_PEERS (see
  /// fill_from_environment). Throws MiddlewareError (with the vendor's code) or ConfigError.
  static std::unique_ptr<Participant> create(const ParticipantOptions& options);
  virtual ~Participant() = default;
  virtual Backend backend() const = 0;
  virtual int domain() const = 0;

  /// Endpoints discovered so far on the domain (discovery runs in the background from creation on).
  virtual std::vector<EndpointInfo> endpoints() = 0;

  /// DDS-Security: the participants discovered at least `older_than_ns` ago whose authentication handshake with
  /// this one has neither succeeded nor been refused — each as "participant <guid prefix>, N s" (no name: who a
  /// participant is, is not announced in clear text, and its endpoints are not known before it is authenticated). The sign of a stalled
  /// handshake (Fast DDS 2.9.1 leaves one now and then: docs/security.md); a diagnosis for a log line. Empty
  /// without security, and on a vendor that does not report handshakes (Cyclone DDS here).
  virtual std::vector<std::string> unfinished_handshakes(std::int64_t older_than_ns) {
    (void)older_than_ns;
    return {};
  }

  virtual std::unique_ptr<detail::WriterImpl> create_writer(TypeId type, const std::string& topic, const Qos& qos) = 0;
  virtual std::unique_ptr<detail::ReaderImpl> create_reader(TypeId type, const std::string& topic, const Qos& qos) = 0;
  /// Endpoints that carry SerializedSample (write/take take a SerializedSample*): they match the typed endpoints
  /// of `type` on other participants. On Fast DDS a participant uses a type either typed or serialized, not
  /// both (one registered type per name): use a participant of its own for serialized endpoints.
  virtual std::unique_ptr<detail::WriterImpl> create_serialized_writer(TypeId type, const std::string& topic, const Qos& qos) = 0;
  virtual std::unique_ptr<detail::ReaderImpl> create_serialized_reader(TypeId type, const std::string& topic, const Qos& qos) = 0;
};

/// Typed publisher. publish() is allocation-free once the vendor sample buffers have grown to the sample size.
/// Lifetime: destroy it before its Participant (declare the participant first, or hold both in one owner that orders
/// them). One kept longer stays safe — the vendor participant lives until its last endpoint goes — but is cut
/// off from discovery's bookkeeping (Participant::endpoints) once the Participant object has gone.
template <typename T>
class Publisher {
 public:
  Publisher(Participant& p, const std::string& topic, const Qos& qos)
      : impl_(p.create_writer(TypeTraits<T>::id, topic, qos)), topic_(topic) {}
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;
  bool publish(const T& sample) { return impl_->write(&sample); }
  WriterStatus status() { return impl_->status(); }
  /// With write batching (ParticipantOptions::write_batch): send the samples still held back.
  void flush() { impl_->flush(); }
  const std::string& topic() const { return topic_; }

 private:
  std::unique_ptr<detail::WriterImpl> impl_;
  std::string topic_;
};

/// Typed subscriber: take one, take the latest, wait with a timeout, or a callback per sample. Destroy it before its
/// Participant (as Publisher). Neither copyable nor movable: an on_sample callback refers to this object, so a
/// moved-from one would be called on the middleware's thread after it has gone.
template <typename T>
class Subscriber {
 public:
  Subscriber(Participant& p, const std::string& topic, const Qos& qos)
      : impl_(p.create_reader(TypeTraits<T>::id, topic, qos)), topic_(topic) {}
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;
  Subscriber(Subscriber&&) = delete;
  Subscriber& operator=(Subscriber&&) = delete;
  /// Takes the oldest available sample into `out`; false when none.
  bool take(T& out, SampleInfo* info = nullptr) { return impl_->take(&out, info); }
  /// Takes everything available and keeps the newest in `out`; false when none.
  bool take_latest(T& out, SampleInfo* info = nullptr) {
    bool any = false;
    while (impl_->take(&out, info)) any = true;
    return any;
  }
  /// Waits until data is available or the timeout passes.
  bool wait_for_data(std::int64_t timeout_ns) { return impl_->wait(timeout_ns); }
  ReaderStatus status() { return impl_->status(); }
  /// True when this reader matches no writer of its own participant (Qos::ignore_own_participant, applied by the
  /// vendor): its counts and samples are the other participants' only.
  bool ignores_own_participant() const { return impl_->ignores_own_participant(); }
  /// Calls `cb` for every sample, on a middleware thread (keep it short; copy out what you need).
  void on_sample(std::function<void(const T&)> cb) {
    impl_->set_on_data([this, cb = std::move(cb)] {
      while (impl_->take(&scratch_, nullptr)) cb(scratch_);
    });
  }
  /// Calls `cb` (on a middleware thread) when data arrives, without taking it: a wake-up for a loop that takes
  /// the samples itself (event-driven cycles). Replaces an on_sample callback.
  void on_data(std::function<void()> cb) { impl_->set_on_data(std::move(cb)); }
  const std::string& topic() const { return topic_; }

 private:
  std::unique_ptr<detail::ReaderImpl> impl_;
  std::string topic_;
  T scratch_{};
};

/// Publishes serialized samples of a Duet type, unchanged.
class SerializedPublisher {
 public:
  SerializedPublisher(Participant& p, TypeId type, const std::string& topic, const Qos& qos)
      : impl_(p.create_serialized_writer(type, topic, qos)), topic_(topic) {}
  bool publish(const SerializedSample& s) { return impl_->write(&s); }
  WriterStatus status() { return impl_->status(); }
  const std::string& topic() const { return topic_; }

 private:
  std::unique_ptr<detail::WriterImpl> impl_;
  std::string topic_;
};

/// Receives the samples of a Duet type as the bytes on the wire.
class SerializedSubscriber {
 public:
  SerializedSubscriber(Participant& p, TypeId type, const std::string& topic, const Qos& qos)
      : impl_(p.create_serialized_reader(type, topic, qos)), topic_(topic) {}
  bool take(SerializedSample& out, SampleInfo* info = nullptr) { return impl_->take(&out, info); }
  bool wait_for_data(std::int64_t timeout_ns) { return impl_->wait(timeout_ns); }
  ReaderStatus status() { return impl_->status(); }
  /// `cb` runs on a middleware thread when data arrives (take everything there).
  void on_data(std::function<void()> cb) { impl_->set_on_data(std::move(cb)); }
  const std::string& topic() const { return topic_; }

 private:
  std::unique_ptr<detail::ReaderImpl> impl_;
  std::string topic_;
};

}  // namespace duet::mw
