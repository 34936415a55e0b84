// SPDX-License-Identifier: Apache-2.0
// Serialized endpoints, for each backend pair inside one process: a typed writer's sample arrives at a serialized
// reader as exactly the bytes of cdr_encode (so Duet's codec is the vendors' wire format), and bytes written on a
// serialized writer arrive at a typed reader as the value they encode. Also the codec's own checks. Domains 63-66.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "backend_pair.hpp"
#include "canonical_samples.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/eventually.hpp"

namespace duet::mw {
namespace {


using testing::eventually;

class Serialized : public test::BackendPairTest {};

Qos every_sample() {
  Qos q = command_qos();
  q.depth = 100;
  return q;
}

template <typename T, typename Make>
void typed_to_serialized(Participant& pp, Participant& sp, const std::string& topic, Make make) {
  Publisher<T> pub(pp, topic, every_sample());
  SerializedSubscriber sub(sp, TypeTraits<T>::id, topic, every_sample());
  ASSERT_TRUE(eventually([&] { return pub.status().matched_readers == 1 && sub.status().matched_writers == 1; }));
  for (std::uint64_t s = 1; s <= 8; ++s) ASSERT_TRUE(pub.publish(make(s)));
  for (std::uint64_t s = 1; s <= 8; ++s) {
    SerializedSample got;
    SampleInfo info;
    ASSERT_TRUE(eventually([&] { return sub.take(got, &info); })) << topic << " sample " << s;
    std::vector<std::uint8_t> expected;
    cdr_encode(make(s), expected);
    // Cyclone DDS zeroes CDR padding, so its bytes are exactly cdr_encode's. Fast DDS 2.9 leaves padding bytes
    // uninitialised (leftovers of earlier samples): equal sizes, and equal once re-encoded.
    EXPECT_EQ(got.bytes.size(), expected.size()) << topic << " sample " << s;
    if (pp.backend() == Backend::kCycloneDds) {
      EXPECT_EQ(got.bytes, expected) << topic << " sample " << s;
    }
    EXPECT_GT(info.source_timestamp_ns, 0);
    T back;
    EXPECT_EQ(cdr_decode(got.bytes.data(), got.bytes.size(), back), "");
    EXPECT_EQ(dump(back), dump(make(s))) << topic << " sample " << s;
  }
}

template <typename T, typename Make>
void serialized_to_typed(Participant& pp, Participant& sp, const std::string& topic, Make make) {
  SerializedPublisher pub(pp, TypeTraits<T>::id, topic, every_sample());
  Subscriber<T> sub(sp, topic, every_sample());
  ASSERT_TRUE(eventually([&] { return pub.status().matched_readers == 1 && sub.status().matched_writers == 1; }));
  for (std::uint64_t s = 1; s <= 8; ++s) {
    SerializedSample bytes;
    cdr_encode(make(s), bytes.bytes);
    ASSERT_TRUE(pub.publish(bytes));
  }
  for (std::uint64_t s = 1; s <= 8; ++s) {
    T got;
    ASSERT_TRUE(eventually([&] { return sub.take(got); })) << topic << " sample " << s;
    EXPECT_EQ(dump(got), dump(make(s))) << topic << " sample " << s;
  }
}

TEST_P(Serialized, TypedWriterReachesSerializedReaderAsCdrEncodeBytes) {
  auto pp = make(GetParam().pub), sp = make(GetParam().sub);
  typed_to_serialized<KinematicState>(*pp, *sp, "duet/test/ser_state", test::kinematic_state);
  typed_to_serialized<TaskStatus>(*pp, *sp, "duet/test/ser_status", test::task_status);
  typed_to_serialized<HumanState>(*pp, *sp, "duet/test/ser_human", test::human_state);
}

TEST_P(Serialized, SerializedWriterReachesTypedReaderAsTheEncodedValue) {
  auto pp = make(GetParam().pub), sp = make(GetParam().sub);
  serialized_to_typed<KinematicState>(*pp, *sp, "duet/test/ser2_state", test::kinematic_state);
  serialized_to_typed<ComponentHealth>(*pp, *sp, "duet/test/ser2_health", test::component_health);
}

TEST_P(Serialized, FastDdsRefusesTypedAndSerializedUseOfOneTypeInOneParticipant) {
  if (GetParam().pub != Backend::kFastDds) GTEST_SKIP() << "Cyclone DDS allows both";
  auto pp = make(GetParam().pub);
  Publisher<KinematicState> typed(*pp, "duet/test/mixed_a", command_qos());
  EXPECT_THROW(SerializedSubscriber(*pp, TypeId::kKinematicState, "duet/test/mixed_b", command_qos()), MiddlewareError);
}

INSTANTIATE_TEST_SUITE_P(Pairs, Serialized, test::all_pairs(63), test::pair_name);

TEST(Cdr, RejectsMalformedBytesWithTheFieldPath) {
  std::vector<std::uint8_t> b;
  cdr_encode(test::kinematic_state(3), b);
  KinematicState v;
  EXPECT_EQ(cdr_decode(b.data(), b.size(), v), "");
  EXPECT_NE(cdr_decode(b.data(), 2, v).find("shorter than the encapsulation header"), std::string::npos);
  auto be = b;
  be[1] = 0;
  EXPECT_NE(cdr_decode(be.data(), be.size(), v).find("expected 0 1"), std::string::npos);
  EXPECT_NE(cdr_decode(b.data(), b.size() - 9, v).find("truncated"), std::string::npos);
  auto huge = b;
  // header.frame_id's length field sits at body offset 8 (after stamp_ns).
  huge[4 + 8] = 0xff, huge[4 + 9] = 0xff, huge[4 + 10] = 0xff, huge[4 + 11] = 0x7f;
  EXPECT_NE(cdr_decode(huge.data(), huge.size(), v).find("header.frame_id: string length"), std::string::npos);
  auto longer = b;
  longer.resize(b.size() + 8, 0);
  EXPECT_NE(cdr_decode(longer.data(), longer.size(), v).find("bytes left after the sample"), std::string::npos);
}

}  // namespace
}  // namespace duet::mw
