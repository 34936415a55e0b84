// SPDX-License-Identifier: Apache-2.0
#pragma once
// One writer per stream (issue #11, class 4): a subsystem's state has one publisher (its component) and its
// command stream one commander (the planner). A SoleWriterGuard watches a topic the process itself writes through a
// reader of its own and counts the writers that are *alive* — liveliness, not matching, so a killed predecessor
// stops counting after its lease (10 periods for a state, kCommandLeaseNs for a command) and a restart is not
// refused. The reader requests a long lease (kWatchLeaseNs): Fast DDS 2.9 tracks no liveliness for a reader that
// requests none (alive count 0 for every writer, measured), and with it both vendors count every writer with a
// finite lease — all of Duet's state and command writers. A writer offering no lease does not match the watch; the
// consumers stop that one (the command gate's owner, the planner's state check).
//
// Who gives way: a process that finds another live writer within kStartupNs of its own start is the newcomer and
// must refuse to run; one that has been running longer keeps running and reports the intruder (the newcomer, if it
// is a Duet component, will leave; the consumers protect against the rest). Two processes started within kStartupNs
// of each other both refuse: for a robot, no commander beats two.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/log.hpp"

namespace duet::rt {

/// Liveliness lease of command writers: a dead commander stops counting after this long.
inline constexpr std::int64_t kCommandLeaseNs = 1000000000;
/// Lease the watch reader requests (any finite lease of a writer is shorter, so it matches).
inline constexpr std::int64_t kWatchLeaseNs = 3600LL * 1000000000LL;

enum class WriterVerdict { kAlone, kNewcomer, kIntruded };

template <typename T>
class SoleWriterGuard {
 public:
  static constexpr std::int64_t kStartupNs = 3000000000;
  /// `data_window_ns` > 0: a writer whose samples the watch received within that long counts as live too (a
  /// commander's guard: kCommandLeaseNs). Liveliness alone missed a writer whose commands reached the subsystem at
  /// once — a running Fast DDS planner, in three clean-clone suite runs, never saw a newcomer's writer alive within
  /// 20–30 s (docs/faults.md); its data reaches the watch by the same path as the subsystem's. The watch then keeps
  /// 16 samples so that the newest ones of a slower writer survive between polls.
  SoleWriterGuard(mw::Participant& p, const std::string& topic, std::int64_t start_mono_ns, std::int64_t data_window_ns = 0)
      : watch_(p, topic, mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, data_window_ns > 0 ? 16 : 1, 0, kWatchLeaseNs, true}),
        own_(watch_.ignores_own_participant() ? 1 : 0), start_(start_mono_ns), window_(data_window_ns) {}

  /// Live writers of the topic, this process's own included: alive by liveliness, or (with a data window) heard
  /// from within it. Where the vendor can, the watch does not match its own participant (Cyclone DDS): every state
  /// or command the process wrote reached its own watch — through shared memory, a wake-up of the listener thread
  /// per sample (four per planner cycle, one per component cycle: measured, docs/performance.md). The process's own
  /// writer is then counted here, not heard.
  int writers() { return own_ + std::max(watch_.status().alive_writers, heard_writers()); }
  /// kAlone with at most one live writer; otherwise kNewcomer within kStartupNs of the start, kIntruded after.
  WriterVerdict check(std::int64_t now_mono_ns) {
    last_count_ = writers();
    if (last_count_ <= 1) return WriterVerdict::kAlone;
    return now_mono_ns - start_ < kStartupNs ? WriterVerdict::kNewcomer : WriterVerdict::kIntruded;
  }
  /// For a commander (the planner), decided by how long it has been commanding rather than how long it has run:
  /// kNewcomer when another live writer is seen before the process has commanded (`commanding_since` 0) or within
  /// kEstablishNs of its first command, kIntruded after. A planner started beside a running one thus refuses before
  /// its first command, and the running one goes on; two started together both refuse.
  WriterVerdict check_commander(std::int64_t now_mono_ns, std::int64_t commanding_since_mono_ns) {
    last_count_ = writers();
    if (last_count_ <= 1) return WriterVerdict::kAlone;
    return commanding_since_mono_ns == 0 || now_mono_ns - commanding_since_mono_ns < kEstablishNs ? WriterVerdict::kNewcomer
                                                                                                   : WriterVerdict::kIntruded;
  }
  static constexpr std::int64_t kEstablishNs = 500000000;
  int last_count() const { return last_count_; }
  /// A matched writer that is not alive (its liveliness not asserted, or lost) is invisible to check(): said once
  /// per change of the (matched, alive) pair, "" otherwise — the data to tell "never discovered" from "discovered,
  /// liveliness not seen" when an intruder goes unreported.
  std::string liveliness_anomaly() {
    const mw::ReaderStatus s = watch_.status();
    if (s.matched_writers == matched_seen_ && s.alive_writers == alive_seen_) return {};
    matched_seen_ = s.matched_writers, alive_seen_ = s.alive_writers;
    if (s.matched_writers <= s.alive_writers) return {};
    return std::to_string(own_ + s.matched_writers) + " writers of " + topic() + " matched, " + std::to_string(own_ + s.alive_writers) +
           " alive (liveliness lost " + std::to_string(s.liveliness_lost) + " times)";
  }
  /// What a component does every 50th cycle about its own state topic: "" to go on (an intruder is logged once
  /// per change of the count), or the newcomer's refusal to run, naming instance `me` and `domain`.
  std::string component_poll(std::uint64_t cycle, std::int64_t now_mono_ns, const std::string& me, int domain) {
    if (cycle % 50 != 0) return {};
    const WriterVerdict w = check(now_mono_ns);
    if (w == WriterVerdict::kNewcomer)
      return "instance '" + me + "' already runs: " + std::to_string(last_count_) + " live writers of " + topic() +
             " on domain " + std::to_string(domain) + "; refusing to run a second";
    const std::uint64_t matched = watch_.status().matched_total;
    if (w == WriterVerdict::kIntruded && last_count_ != reported_) {
      log_warn(me, "another process publishes " + topic() + " (" + std::to_string(last_count_) + " live writers)");
    } else if (w == WriterVerdict::kAlone && now_mono_ns - start_ >= kStartupNs && matched > matched_seen_total_) {
      // A newcomer that saw this process and refused can be gone before the next poll: the cumulative match count
      // still shows it (a clean-clone run's arm missed one so, 50 ms between polls).
      log_warn(me, "another process publishes " + topic() + ": " + std::to_string(matched - matched_seen_total_) +
                       " writer(s) matched since the last check and not alive now (a newcomer that refused to run?)");
    }
    reported_ = last_count_;
    matched_seen_total_ = matched;
    return {};
  }
  const std::string& topic() const { return watch_.topic(); }

 private:
  mw::Subscriber<T> watch_;
  int own_;  ///< 1 when the watch does not see the process's own writer
  std::int64_t start_;
  /// Distinct writers whose samples arrived within the window (the samples are taken and dropped: a watch).
  int heard_writers() {
    if (window_ <= 0) return 0;
    const std::int64_t now = mono_ns();
    mw::SampleInfo info;
    while (watch_.take(scratch_, &info)) {
      auto* slot = std::find_if(heard_.begin(), heard_.end(), [&](const Heard& h) { return h.id == info.writer_id && h.at != 0; });
      if (slot == heard_.end())  // a new one: a free slot, or the one heard longest ago
        slot = std::min_element(heard_.begin(), heard_.end(), [](const Heard& a, const Heard& b) { return a.at < b.at; });
      *slot = {info.writer_id, now};
    }
    return static_cast<int>(std::count_if(heard_.begin(), heard_.end(), [&](const Heard& h) { return h.at != 0 && now - h.at <= window_; }));
  }

  struct Heard {
    std::uint64_t id{0};
    std::int64_t at{0};  ///< mono_ns of the last poll that found its sample; 0 = free
  };
  std::array<Heard, 8> heard_{};
  T scratch_{};
  std::int64_t window_{0};
  int last_count_{0};
  int reported_{1};
  int matched_seen_{-1}, alive_seen_{-1};
  std::uint64_t matched_seen_total_{0};  ///< the watch's cumulative match count at the last component poll
};

}  // namespace duet::rt
