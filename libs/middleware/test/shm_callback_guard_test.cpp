// SPDX-License-Identifier: Apache-2.0
// The Cyclone backend's shared-memory callback guard (backends/cyclonedds/shm_callback_guard.hpp): a callback whose
// reader's context is not yet set waits for it rather than dereference it, gives up (without calling) when it never
// comes, and goes straight through when it is set; libddsc's attach calls reach the guard in a program linking
// duet::mw, and readers created through it still hear their publishers. Runs beside a RouDi (duet_with_roudi),
// domain 144.
#include <dds/ddsi/ddsi_shm_transport.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "../backends/cyclonedds/shm_callback_guard.hpp"
#include "canonical_samples.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/eventually.hpp"

namespace duet::mw {
namespace {

using backends::shm_callback_guard_counts;
using backends::call_when_context_set;
using testing::eventually;

// Stands in for Cyclone's callback: notes that it ran and whether it saw a complete context.
std::atomic<int> g_calls{0};
std::atomic<bool> g_saw_complete{false};
void fake_cyclone(void*, void* context) {
  const auto* c = static_cast<const iox_sub_context_t*>(context);
  g_saw_complete = c->monitor != nullptr && c->parent_reader != nullptr;
  ++g_calls;
}

// A context as iox_sub_context_init leaves it: no monitor, no parent reader.
struct FakeContext {
  FakeContext() { iox_sub_context_init(&c); }
  ~FakeContext() { iox_sub_context_fini(&c); }
  void complete() {
    __atomic_store_n(&c.monitor, reinterpret_cast<shm_monitor*>(&dummy), __ATOMIC_RELEASE);
    __atomic_store_n(&c.parent_reader, reinterpret_cast<dds_reader*>(&dummy), __ATOMIC_RELEASE);
  }
  iox_sub_context_t c;
  int dummy{0};
};

TEST(ShmCallbackGuard, ACompleteContextGoesStraightThrough) {
  FakeContext f;
  f.complete();
  g_calls = 0;
  const auto before = shm_callback_guard_counts();
  EXPECT_TRUE(call_when_context_set(&fake_cyclone, nullptr, &f.c, 1'000'000'000));
  EXPECT_EQ(g_calls.load(), 1);
  EXPECT_TRUE(g_saw_complete.load());
  EXPECT_EQ(shm_callback_guard_counts().waited, before.waited);
}

TEST(ShmCallbackGuard, ACallbackBeforeItsReaderIsCompleteWaitsForIt) {
  FakeContext f;
  g_calls = 0;
  g_saw_complete = false;
  const auto before = shm_callback_guard_counts();
  std::atomic<bool> completed{false};
  std::thread creator([&] {  // the creating thread, preempted between the attach and the context (here: 20 ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    completed = true;
    f.complete();
  });
  EXPECT_TRUE(call_when_context_set(&fake_cyclone, nullptr, &f.c, 1'000'000'000));
  EXPECT_TRUE(completed.load()) << "the callback ran before the context was set";
  EXPECT_EQ(g_calls.load(), 1);
  EXPECT_TRUE(g_saw_complete.load());
  creator.join();
  EXPECT_EQ(shm_callback_guard_counts().waited, before.waited + 1);
  EXPECT_EQ(shm_callback_guard_counts().gave_up, before.gave_up);
}

TEST(ShmCallbackGuard, AContextThatNeverCompletesIsNotDereferenced) {
  FakeContext f;
  g_calls = 0;
  const auto before = shm_callback_guard_counts();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(call_when_context_set(&fake_cyclone, nullptr, &f.c, 50'000'000));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(50));
  EXPECT_EQ(g_calls.load(), 0);
  EXPECT_EQ(shm_callback_guard_counts().gave_up, before.gave_up + 1);
}

TEST(ShmCallbackGuard, LibddscsAttachCallsReachItAndItsReadersHearTheirPublishers) {
  ASSERT_TRUE(backends::shm_callback_guard_installed()) << "libddsc's iceoryx attach call does not resolve to the guard";
  ParticipantOptions o;
  o.domain = 144;
  o.backend = Backend::kCycloneDds;
  o.interface = "lo";
  o.shared_memory = true;
  auto writer_side = Participant::create(o), reader_side = Participant::create(o);
  Publisher<KinematicState> pub(*writer_side, "duet/test/guarded", command_qos());
  // The publisher runs throughout (10 kHz, its own thread), so chunks can be queued for a reader while it is created.
  std::atomic<bool> stop{false};
  std::thread stream([&] {
    for (std::uint64_t seq = 1; !stop; ++seq) {
      pub.publish(test::kinematic_state(seq));
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // the stream's rate
    }
  });
  const auto before = shm_callback_guard_counts();
  // DUET_GUARD_READERS=N for a longer run by hand (docs/dds.md gives 10 500 creations).
  const int n = std::getenv("DUET_GUARD_READERS") ? std::atoi(std::getenv("DUET_GUARD_READERS")) : 20;
  int deaf = -1;
  for (int i = 0; i < n && deaf < 0; ++i) {
    std::atomic<int> callbacks{0};  // before the reader: it outlives the reader's callbacks
    Subscriber<KinematicState> sub(*reader_side, "duet/test/guarded", command_qos());
    sub.on_data([&] { ++callbacks; });
    KinematicState got;
    if (!eventually([&] { return callbacks.load() > 0 && sub.take(got); })) deaf = i;
  }
  stop = true;
  stream.join();
  EXPECT_EQ(deaf, -1) << "reader " << deaf << " never heard its publisher through shared memory";
  const auto after = shm_callback_guard_counts();
  EXPECT_GE(after.attached, before.attached + n) << "the readers were not attached through the guard";
  EXPECT_EQ(after.gave_up, before.gave_up);
  std::printf("[ measured ] %d readers created beside their publisher: attached through the guard %llu, found their context "
              "unset and waited %llu, gave up %llu\n", n, static_cast<unsigned long long>(after.attached - before.attached),
              static_cast<unsigned long long>(after.waited - before.waited), static_cast<unsigned long long>(after.gave_up - before.gave_up));
}

}  // namespace
}  // namespace duet::mw
