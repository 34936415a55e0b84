// SPDX-License-Identifier: Apache-2.0
// Baseline: the ping-pong written directly against Cyclone DDS's C API (no Duet), same settings as Duet's backend.
#include "duet/mw/domain_log.hpp"

#include <dds/dds.h>

#include <string>
#include <thread>

#include "duet/testing/alloc_counter.hpp"
#include "duet_msgs.h"
#include "pingpong.hpp"
#include "sample.hpp"

namespace duet::bench {
namespace {

struct Raw {
  dds_entity_t participant, ping_topic, pong_topic;
  double jac[8 * kJoints], q[kJoints], qd[kJoints], lo[kJoints], hi[kJoints], vel[kJoints];
  char* names[kJoints];
  std::string name_storage[kJoints];

  explicit Raw(int domain) {
    const std::string xml =
        std::string("<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/>"
        "</Interfaces><AllowMulticast>true</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
        "<MaxAutoParticipantIndex>100</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>") +
        (use_shared_memory() ? "<SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>" : "") +
        "</Domain></CycloneDDS>";
    duet::mw::note_domain_use(domain);
    dds_create_domain(static_cast<dds_domainid_t>(domain), xml.c_str());
    participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    ping_topic = dds_create_topic(participant, &duet_msg_KinematicState_desc, "duet/bench/ping", nullptr, nullptr);
    pong_topic = dds_create_topic(participant, &duet_msg_KinematicState_desc, "duet/bench/pong", nullptr, nullptr);
    for (int i = 0; i < 8 * kJoints; ++i) jac[i] = 0.25;
    for (int i = 0; i < kJoints; ++i) {
      q[i] = 0.1, qd[i] = 0, lo[i] = -2.9, hi[i] = 2.9, vel[i] = 1.9;
      name_storage[i] = "a" + std::to_string(i + 1);
      names[i] = name_storage[i].data();
    }
  }
  ~Raw() { dds_delete(participant); }
  static dds_qos_t* qos() {
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_data_representation_id_t x = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q, 1, &x);
    return q;
  }
  duet_msg_KinematicState sample() {
    duet_msg_KinematicState s{};
    s.header.frame_id = const_cast<char*>("world");
    s.subsystem = const_cast<char*>("arm_left");
    s.pose.w = 1;
    const auto seq = [](double* b, uint32_t n) { return dds_sequence_double{n, n, b, false}; };
    s.jacobian = seq(jac, 8 * kJoints);
    s.q = seq(q, kJoints);
    s.qdot = seq(qd, kJoints);
    s.joint_names = dds_sequence_string{kJoints, kJoints, names, false};
    s.lower_limits = seq(lo, kJoints);
    s.upper_limits = seq(hi, kJoints);
    s.velocity_limits = seq(vel, kJoints);
    return s;
  }
};

bool wait_take(dds_entity_t ws, dds_entity_t reader, duet_msg_KinematicState& in, dds_duration_t timeout) {
  void* samples[1] = {&in};
  dds_sample_info_t info;
  for (;;) {
    if (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (info.valid_data) return true;
      continue;
    }
    if (dds_waitset_wait(ws, nullptr, 0, timeout) <= 0) return false;
  }
}

}  // namespace

PingResult raw_cyclonedds_ping(const PingOptions& o) {
  Raw raw(o.domain);
  dds_qos_t* q = Raw::qos();
  const dds_entity_t w = dds_create_writer(raw.participant, raw.ping_topic, q, nullptr);
  const dds_entity_t r = dds_create_reader(raw.participant, raw.pong_topic, q, nullptr);
  dds_delete_qos(q);
  const dds_entity_t ws = dds_create_waitset(raw.participant);
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  for (;;) {
    dds_publication_matched_status_t pm;
    dds_subscription_matched_status_t sm;
    dds_get_publication_matched_status(w, &pm);
    dds_get_subscription_matched_status(r, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  duet_msg_KinematicState out = raw.sample(), in{};
  PingResult res;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < o.warmup + o.count; ++i) {
    next += std::chrono::microseconds(o.period_us);
    std::this_thread::sleep_until(next);
    duet::testing::AllocationScope scope;
    out.header.seq = static_cast<uint64_t>(i);
    const std::int64_t t0 = now_ns();
    out.header.stamp_ns = t0;
    dds_write(w, &out);
    bool got = false;
    while (!got && wait_take(ws, r, in, DDS_MSECS(100))) got = in.header.seq == static_cast<uint64_t>(i);
    const std::int64_t t1 = now_ns();
    if (i < o.warmup) continue;
    res.ping_allocations += scope.allocations();
    if (got) res.rtt_us.push_back(static_cast<double>(t1 - t0) / 1e3);
    else ++res.timeouts;
  }
  dds_sample_free(&in, &duet_msg_KinematicState_desc, DDS_FREE_CONTENTS);
  return res;
}

void raw_cyclonedds_pong(int domain, const std::atomic<bool>& stop) {
  Raw raw(domain);
  dds_qos_t* q = Raw::qos();
  const dds_entity_t r = dds_create_reader(raw.participant, raw.ping_topic, q, nullptr);
  const dds_entity_t w = dds_create_writer(raw.participant, raw.pong_topic, q, nullptr);
  dds_delete_qos(q);
  const dds_entity_t ws = dds_create_waitset(raw.participant);
  dds_waitset_attach(ws, dds_create_readcondition(r, DDS_ANY_STATE), 0);
  duet_msg_KinematicState in{};
  while (!stop) {
    if (wait_take(ws, r, in, DDS_MSECS(100))) dds_write(w, &in);
  }
  dds_sample_free(&in, &duet_msg_KinematicState_desc, DDS_FREE_CONTENTS);
}

}  // namespace duet::bench
