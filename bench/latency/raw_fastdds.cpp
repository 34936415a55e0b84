// SPDX-License-Identifier: Apache-2.0
// Baseline: the ping-pong written directly against Fast DDS's API (no Duet), same settings as Duet's backend.
#include "duet/mw/domain_log.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <thread>

#include "duet/testing/alloc_counter.hpp"
#include "duet_msgs.h"
#include "duet_msgsPubSubTypes.h"
#include "pingpong.hpp"
#include "sample.hpp"

namespace duet::bench {
namespace {

namespace f = eprosima::fastdds::dds;
using RC = eprosima::fastrtps::types::ReturnCode_t;

struct Raw {
  f::DomainParticipant* participant{nullptr};
  f::Topic *ping{nullptr}, *pong{nullptr};
  f::Publisher* pub{nullptr};
  f::Subscriber* sub{nullptr};
  explicit Raw(int domain) {
    f::DomainParticipantQos pq = f::PARTICIPANT_QOS_DEFAULT;
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    if (use_shared_memory())
      pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    pq.transport().user_transports.push_back(udp);
    duet::mw::note_domain_use(domain);
    participant = f::DomainParticipantFactory::get_instance()->create_participant(static_cast<f::DomainId_t>(domain), pq);
    f::TypeSupport ts(new duet::msg::KinematicStatePubSubType());
    ts.register_type(participant);
    ping = participant->create_topic("duet/bench/ping", ts.get_type_name(), f::TOPIC_QOS_DEFAULT);
    pong = participant->create_topic("duet/bench/pong", ts.get_type_name(), f::TOPIC_QOS_DEFAULT);
    pub = participant->create_publisher(f::PUBLISHER_QOS_DEFAULT);
    sub = participant->create_subscriber(f::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Raw() {
    participant->delete_contained_entities();
    f::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
  f::DataWriter* writer(f::Topic* t) {
    f::DataWriterQos q = f::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = f::RELIABLE_RELIABILITY_QOS;
    q.history().kind = f::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    q.data_sharing().off();
    return pub->create_datawriter(t, q);
  }
  f::DataReader* reader(f::Topic* t) {
    f::DataReaderQos q = f::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = f::RELIABLE_RELIABILITY_QOS;
    q.history().kind = f::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    q.data_sharing().off();
    return sub->create_datareader(t, q);
  }
};

duet::msg::KinematicState make_state() {
  duet::msg::KinematicState s;
  s.header().frame_id("world");
  s.subsystem("arm_left");
  s.jacobian(std::vector<double>(8 * kJoints, 0.25));
  s.q(std::vector<double>(kJoints, 0.1));
  s.qdot(std::vector<double>(kJoints, 0.0));
  std::vector<std::string> names;
  for (int i = 0; i < kJoints; ++i) names.push_back("a" + std::to_string(i + 1));
  s.joint_names(names);
  s.lower_limits(std::vector<double>(kJoints, -2.9));
  s.upper_limits(std::vector<double>(kJoints, 2.9));
  s.velocity_limits(std::vector<double>(kJoints, 1.9));
  return s;
}

bool wait_take(f::DataReader* r, duet::msg::KinematicState& in, const eprosima::fastrtps::Duration_t& timeout) {
  f::SampleInfo info;
  for (;;) {
    if (r->take_next_sample(&in, &info) == RC::RETCODE_OK) {
      if (info.valid_data) return true;
      continue;
    }
    if (!r->wait_for_unread_message(timeout)) return false;
  }
}

}  // namespace

PingResult raw_fastdds_ping(const PingOptions& o) {
  Raw raw(o.domain);
  f::DataWriter* w = raw.writer(raw.ping);
  f::DataReader* r = raw.reader(raw.pong);
  for (;;) {
    f::PublicationMatchedStatus pm;
    f::SubscriptionMatchedStatus sm;
    w->get_publication_matched_status(pm);
    r->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  duet::msg::KinematicState out = make_state(), in;
  PingResult res;
  const eprosima::fastrtps::Duration_t timeout(0, 100000000);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < o.warmup + o.count; ++i) {
    next += std::chrono::microseconds(o.period_us);
    std::this_thread::sleep_until(next);
    duet::testing::AllocationScope scope;
    out.header().seq(static_cast<uint64_t>(i));
    const std::int64_t t0 = now_ns();
    out.header().stamp_ns(t0);
    w->write(&out);
    bool got = false;
    while (!got && wait_take(r, in, timeout)) got = in.header().seq() == static_cast<uint64_t>(i);
    const std::int64_t t1 = now_ns();
    if (i < o.warmup) continue;
    res.ping_allocations += scope.allocations();
    if (got) res.rtt_us.push_back(static_cast<double>(t1 - t0) / 1e3);
    else ++res.timeouts;
  }
  return res;
}

void raw_fastdds_pong(int domain, const std::atomic<bool>& stop) {
  Raw raw(domain);
  f::DataReader* r = raw.reader(raw.ping);
  f::DataWriter* w = raw.writer(raw.pong);
  duet::msg::KinematicState in;
  const eprosima::fastrtps::Duration_t timeout(0, 100000000);
  while (!stop) {
    if (wait_take(r, in, timeout)) w->write(&in);
  }
}

}  // namespace duet::bench
