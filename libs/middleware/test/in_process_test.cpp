// SPDX-License-Identifier: Apache-2.0
// In-process middleware checks, for each backend pair inside one process (one binary holds both vendors):
// keep-last-1 state semantics, configuration errors, a zero-allocation publish/take path, and what the one-writer
// guards count on.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "backend_pair.hpp"
#include "canonical_samples.hpp"
#include "duet/mw/introspection.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/sole_writer_guard.hpp"
#include "duet/testing/alloc_counter.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/eventually.hpp"

namespace duet::mw {
namespace {


using testing::eventually;

class InProcess : public test::BackendPairTest {};

TEST_P(InProcess, KeepLastOneStateHoldsOnlyTheNewestSample) {
  auto pp = make(GetParam().pub), sp = make(GetParam().sub);
  Qos reliable_last1 = command_qos();  // reliable, keep-last 1
  Qos reliable_all = command_qos();
  reliable_all.depth = 100;
  Publisher<KinematicState> pub(*pp, "duet/test/keep_last", reliable_last1);
  Subscriber<KinematicState> latest(*sp, "duet/test/keep_last", reliable_last1);
  Subscriber<KinematicState> witness(*sp, "duet/test/keep_last", reliable_all);  // sees every sample
  ASSERT_TRUE(eventually([&] {
    return pub.status().matched_readers == 2 && latest.status().matched_writers == 1 && witness.status().matched_writers == 1;
  }));
  for (std::uint64_t s = 1; s <= 10; ++s) ASSERT_TRUE(pub.publish(test::kinematic_state(s)));
  // Wait until the witness has all ten: by then the depth-1 reader has been offered all ten too.
  KinematicState got;
  std::uint64_t last = 0;
  int count = 0;
  ASSERT_TRUE(eventually([&] {
    while (witness.take(got)) {
      last = got.header.seq;
      ++count;
    }
    return last == 10;
  }));
  EXPECT_EQ(count, 10);
  ASSERT_TRUE(latest.take(got));
  EXPECT_EQ(got.header.seq, 10u);  // only the newest is kept
  EXPECT_EQ(dump(got), dump(test::kinematic_state(10)));
  EXPECT_FALSE(latest.take(got));
}

TEST_P(InProcess, EndpointsThatOutliveTheirParticipantStaySafe) {
  // The vendor participant is owned jointly by the Participant object and its endpoints (Fast DDS: a shared
  // FastDomain; Cyclone DDS: handles, which a deleted parent invalidates): an endpoint kept past its Participant
  // publishes, takes and tears down without touching freed memory.
  auto pp = make(GetParam().pub);
  auto pub = std::make_unique<Publisher<KinematicState>>(*pp, "duet/test/outlive", command_qos());
  auto sub = std::make_unique<Subscriber<KinematicState>>(*pp, "duet/test/outlive", command_qos());
  pp.reset();
  (void)pub->publish(test::kinematic_state(1));
  KinematicState got;
  (void)sub->take(got);
  (void)pub->status();
  (void)sub->status();
  sub.reset();
  pub.reset();
  // The domain is usable afterwards: a new pair on the same topic matches and delivers.
  auto p2 = make(GetParam().pub);
  Publisher<KinematicState> pub2(*p2, "duet/test/outlive", command_qos());
  Subscriber<KinematicState> sub2(*p2, "duet/test/outlive", command_qos());
  ASSERT_TRUE(eventually([&] { return pub2.status().matched_readers == 1; }));
  ASSERT_TRUE(pub2.publish(test::kinematic_state(2)));
  ASSERT_TRUE(eventually([&] { return sub2.take(got); }));
  EXPECT_EQ(got.header.seq, 2u);
}

TEST_P(InProcess, PublishAndTakeAllocateNothingInSteadyState) {
  auto pp = make(GetParam().pub), sp = make(GetParam().sub);
  const bool reliable = std::getenv("DUET_ALLOC_RELIABLE") != nullptr;
  Qos q = state_qos(1000000);  // the 1 kHz state stream: best effort, keep-last 1
  if (reliable) q.reliability = Reliability::kReliable;
  Publisher<KinematicState> pub(*pp, "duet/test/alloc", q);
  Subscriber<KinematicState> sub(*sp, "duet/test/alloc", q);
  ASSERT_TRUE(eventually([&] { return pub.status().matched_readers == 1 && sub.status().matched_writers == 1; }));
  KinematicState out = test::kinematic_state(4);  // 7 joints, the state of one LWR 4
  KinematicState in;
  // Warm up: vectors, strings and vendor buffers grow to the sample's size.
  for (int i = 0; i < 50; ++i) {
    out.header.seq = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(pub.publish(out));
    ASSERT_TRUE(eventually([&] { return sub.take(in); }));
  }
  std::size_t pub_allocs = 0, take_allocs = 0;
  for (int i = 50; i < 250; ++i) {
    out.header.seq = static_cast<std::uint64_t>(i);
    {
      duet::testing::AllocationScope scope;
      const bool trace = i == 100 && std::getenv("DUET_TRACE_ALLOCATIONS") != nullptr;
      if (trace) duet::testing::trace_allocations(true);
      pub.publish(out);
      if (trace) duet::testing::trace_allocations(false);
      pub_allocs += scope.allocations();
    }
    ASSERT_TRUE(sub.wait_for_data(5000000000));
    duet::testing::AllocationScope scope;
    const bool ok = sub.take(in);
    take_allocs += scope.allocations();
    ASSERT_TRUE(ok);
  }
  EXPECT_EQ(dump(in).size(), dump(out).size());
  // Only the calling thread's allocations count: the vendors' receive threads are theirs to manage.
  RecordProperty("publish_allocations_per_200", static_cast<int>(pub_allocs));
  RecordProperty("take_allocations_per_200", static_cast<int>(take_allocs));
  // Duet's conversions reuse the vendor samples' buffers: take allocates nothing on either vendor.
  EXPECT_EQ(take_allocs, 0u) << "take path allocated";
  // Publish: what remains is inside the vendors' write calls, measured and pinned here so that any
  // allocation added by Duet's layer fails the test —
  //  * Fast DDS writer, reader in another vendor (no intra-process shortcut), best effort: 0;
  //  * Fast DDS writer, Fast DDS reader in the same process: 1 per sample (its intra-process delivery);
  //  * Cyclone DDS writer: 2 per sample (dds_write builds a serdata per sample; 0.10 has no pool for it).
  const std::size_t per_sample = GetParam().pub == Backend::kCycloneDds ? 2 : (GetParam().sub == Backend::kFastDds ? 1 : 0);
  if (!reliable) {
    // +5: the vendors occasionally grow an internal buffer; an allocation added by Duet would add 200.
    EXPECT_LE(pub_allocs, 200 * per_sample + 5) << "publish path allocated more than the vendor baseline";
  }
}

INSTANTIATE_TEST_SUITE_P(Pairs, InProcess, test::all_pairs(140), test::pair_name);

TEST(Middleware, BadConfigurationIsAClearError) {
  ParticipantOptions o;
  o.domain = 999;
  DUET_EXPECT_THROWS_MESSAGE(Participant::create(o), ConfigError, "DDS domain 999", "0..230");
  DUET_EXPECT_THROWS_MESSAGE(parse_backend("opendds"), ConfigError, "'opendds'", "fastdds or cyclonedds");
  setenv("DUET_DDS", "rti", 1);
  DUET_EXPECT_THROWS_MESSAGE(backend_from_env(), ConfigError, "DUET_DDS", "'rti'");
  setenv("DUET_DDS", "fastdds", 1);
  EXPECT_EQ(backend_from_env(), Backend::kFastDds);
  unsetenv("DUET_DDS");
  EXPECT_EQ(backend_from_env(Backend::kCycloneDds), Backend::kCycloneDds);
}

TEST(Introspection, JsonUsesIdlFieldNamesAndQuotesNonFinite) {
  JointVelocityCommand c;
  c.header.frame_id = "a\"b";
  c.header.seq = 3;
  c.target = "arm_left";
  c.qdot = {1.5, std::nan(""), -std::numeric_limits<double>::infinity()};
  const std::string j = to_json(c);
  EXPECT_NE(j.find("\"header\":{\"stamp_ns\":0,\"frame_id\":\"a\\\"b\",\"seq\":3}"), std::string::npos) << j;
  EXPECT_NE(j.find("\"qdot\":[1.5,\"NaN\",\"-Infinity\"]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"valid_until_ns\":0"), std::string::npos) << j;
}

}  // namespace
}  // namespace duet::mw

#include "duet/mw/cdr_size.hpp"
namespace duet::mw {
namespace {
TEST(CdrSize, MatchesAHandComputedXcdr1Layout) {
  JointVelocityCommand c;
  c.header.frame_id = "w";  // stamp 8, frame (4 + 2 → 14, align 8) , seq 8
  c.target = "a";
  c.qdot = {1.0, 2.0};
  // header: stamp [0,8) frame len [8,12) "w\0" [12,14) pad→16 seq [16,24); target len [24,28) "a\0" [28,30);
  // qdot len align4 [32,36) align8 → 40 + 16 = 56; valid_until align8 56 + 8 = 64; cycle [64,72); apply_at [72,80);
  // + 4 encapsulation.
  EXPECT_EQ(cdr_size(c), 84u);
}
}  // namespace
}  // namespace duet::mw

namespace duet::mw {
namespace {

// A commander's writer as the planner makes it: reliable, with a 1 s liveliness lease.
Qos leased_command_qos() {
  Qos q = command_qos();
  q.liveliness_lease_ns = rt::kCommandLeaseNs;
  return q;
}
// A watch as rt::SoleWriterGuard makes it: best effort, requesting a long lease.
Qos watch_qos(int depth, bool ignore_own) {
  return Qos{Reliability::kBestEffort, Durability::kVolatile, depth, 0, rt::kWatchLeaseNs, ignore_own};
}

// What the one-writer guards (rt::SoleWriterGuard) count on: a reader requesting a long liveliness lease counts a
// writer with a 1 s automatic lease as alive the whole time it publishes, for every vendor pair.
TEST_P(InProcess, AWriterWithALeaseStaysAliveWhileItPublishes) {
  auto pp = make(GetParam().pub), sp = make(GetParam().sub);
  Publisher<JointVelocityCommand> pub(*pp, "duet/test/alive", leased_command_qos());
  Subscriber<JointVelocityCommand> watch(*sp, "duet/test/alive", watch_qos(1, false));
  ASSERT_TRUE(eventually([&] { return pub.status().matched_readers == 1 && watch.status().matched_writers == 1; }));
  JointVelocityCommand c;
  c.target = "arm";
  c.qdot.assign(7, 0.0);
  int alive = 0, dead = 0;
  for (int i = 0; i < 80; ++i) {  // 4 s at 20 Hz
    c.header.seq = static_cast<std::uint64_t>(i + 1);
    pub.publish(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the publishing rate, not a synchronisation
    (watch.status().alive_writers == 1 ? alive : dead)++;
  }
  std::printf("[ measured ] %s -> %s: alive in %d of %d samples\n", backend_name(GetParam().pub), backend_name(GetParam().sub), alive, alive + dead);
  EXPECT_EQ(dead, 0);
}

JointVelocityCommand tagged(const std::string& who, std::uint64_t seq) {
  JointVelocityCommand c;
  c.target = who;
  c.header.seq = seq;
  c.qdot.assign(7, 0.0);
  return c;
}

// A watch of a topic its own participant writes (what rt::SoleWriterGuard builds) asks to ignore its own
// participant: Cyclone DDS applies it — the process's own samples never reach the watch (with shared memory each
// one woke the listener thread), another participant's still do; Fast DDS 2.9 has no such QoS and says so.
TEST_P(InProcess, AWatchThatIgnoresItsOwnParticipantHearsOnlyTheOthers) {
  auto own = make(GetParam().pub), other = make(GetParam().sub);
  Publisher<JointVelocityCommand> mine(*own, "duet/test/own_watch", leased_command_qos());
  Publisher<JointVelocityCommand> theirs(*other, "duet/test/own_watch", leased_command_qos());
  Subscriber<JointVelocityCommand> watch(*own, "duet/test/own_watch", watch_qos(16, true));
  const bool ignores = GetParam().pub == Backend::kCycloneDds;
  EXPECT_EQ(watch.ignores_own_participant(), ignores);
  const int expected_writers = ignores ? 1 : 2;
  ASSERT_TRUE(eventually([&] { return watch.status().matched_writers == expected_writers && watch.status().alive_writers == expected_writers; }));
  int heard_own = 0, heard_other = 0;
  JointVelocityCommand got;
  std::uint64_t seq = 0;
  ASSERT_TRUE(eventually([&] {
    ++seq;
    mine.publish(tagged("own", seq));
    theirs.publish(tagged("other", seq));
    while (watch.take(got)) (got.target == "own" ? heard_own : heard_other)++;
    return heard_other >= 20 && (ignores || heard_own >= 20);
  }));
  std::printf("[ measured ] %s watch beside %s: own samples heard %d, the other participant's %d (of %llu each)\n",
              backend_name(GetParam().pub), backend_name(GetParam().sub), heard_own, heard_other, static_cast<unsigned long long>(seq));
  if (ignores) {
    EXPECT_EQ(heard_own, 0);
  }
  EXPECT_EQ(watch.status().matched_writers, expected_writers);
}

// A newcomer that sees a running component's state writer refuses and leaves — possibly before the running one's
// next poll (every 50 cycles). The running one still reports it, once, from the watch's cumulative match count.
TEST_P(InProcess, AComponentsGuardReportsAWriterThatCameAndWentBetweenTwoPolls) {
  const std::string topic = "duet/test/came_and_went";
  auto own = make(GetParam().pub);
  Publisher<KinematicState> mine(*own, topic, state_qos(1000000));
  rt::SoleWriterGuard<KinematicState> guard(*own, topic, rt::mono_ns() - 2 * rt::SoleWriterGuard<KinematicState>::kStartupNs);
  std::uint64_t seq = 0;
  mine.publish(test::kinematic_state(++seq));
  EXPECT_EQ(guard.component_poll(0, rt::mono_ns(), "me", GetParam().domain), "");
  {  // the newcomer's process, participant and all (a Fast DDS watch counts a Cyclone writer deleted alone as alive)
    auto other = make(GetParam().sub);
    Publisher<KinematicState> newcomer(*other, topic, state_qos(1000000));
    ASSERT_TRUE(eventually([&] {
      mine.publish(test::kinematic_state(++seq));
      newcomer.publish(test::kinematic_state(seq));
      return guard.writers() == 2;
    })) << "the newcomer's writer never counted";
  }
  ASSERT_TRUE(eventually([&] {
    mine.publish(test::kinematic_state(++seq));
    return guard.writers() == 1;
  })) << "the newcomer's writer never went";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(guard.component_poll(50, rt::mono_ns(), "me", GetParam().domain), "");
  const std::string first = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(first.find("another process publishes " + topic + ": 1 writer(s) matched since the last check"), std::string::npos)
      << first;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(guard.component_poll(100, rt::mono_ns(), "me", GetParam().domain), "");
  const std::string second = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(second.find("another process"), std::string::npos) << "reported twice: " << second;
}

// The guard counts the process's own writer once, whether its vendor ignores its own participant or not: alone it
// says 1 while it writes; another participant's writer makes 2 (and, past the start-up window, an intrusion).
TEST_P(InProcess, TheOneWriterGuardCountsItsOwnWriterOnceAndAnotherParticipantsToo) {
  auto own = make(GetParam().pub), other = make(GetParam().sub);
  Publisher<JointVelocityCommand> mine(*own, "duet/test/guard", leased_command_qos());
  const std::int64_t start = rt::mono_ns();
  rt::SoleWriterGuard<JointVelocityCommand> guard(*own, "duet/test/guard", start, rt::kCommandLeaseNs);
  std::uint64_t seq = 0;
  int samples = 0, alone = 0;
  for (; samples < 40; ++samples) {  // 2 s at 20 Hz: the own writer is counted once throughout
    mine.publish(tagged("own", ++seq));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the publishing rate, not a synchronisation
    if (guard.writers() == 1) ++alone;
  }
  EXPECT_EQ(alone, samples);
  Publisher<JointVelocityCommand> theirs(*other, "duet/test/guard", leased_command_qos());
  ASSERT_TRUE(eventually([&] {
    mine.publish(tagged("own", ++seq));
    theirs.publish(tagged("other", seq));
    return guard.writers() == 2;
  }));
  EXPECT_EQ(guard.check(start + 10 * rt::SoleWriterGuard<JointVelocityCommand>::kStartupNs), rt::WriterVerdict::kIntruded);
  EXPECT_EQ(guard.check(start), rt::WriterVerdict::kNewcomer);
}

}  // namespace
}  // namespace duet::mw
