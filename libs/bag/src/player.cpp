// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/player.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <thread>

#include "duet/bag/channel_info.hpp"
#include "duet/bag/mcap_reader.hpp"
#include "message_prefetch.hpp"

namespace duet::bag {
namespace {

using Clock = std::chrono::steady_clock;
// Sleep until this long before a message's time, then spin: wake-ups on a VM come 100-300 µs late.
constexpr int kSpinUs = 400;

// Raw, non-blocking keys for the lifetime of the object when stdin is a terminal.
class Keys {
 public:
  explicit Keys(bool enable) {
    if (!enable || !::isatty(STDIN_FILENO) || ::tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~Keys() {
    if (active_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  bool active() const { return active_; }
  int poll(int timeout_ms) {
    if (!active_) return -1;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return -1;
    char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? c : -1;
  }

 private:
  termios saved_{};
  bool active_{false};
};

struct Output {
  std::string topic;
  mw::TypeId type;
  std::unique_ptr<mw::SerializedPublisher> pub;
};

}  // namespace

std::pair<std::string, std::string> parse_remap(const std::string& s) {
  const auto at = s.find(":=");
  DUET_THROW_UNLESS(ConfigError, at != std::string::npos && at > 0 && at + 2 < s.size(), "--remap '", s,
                    "': expected FROM:=TO");
  return {s.substr(0, at), s.substr(at + 2)};
}

ReplaySummary replay(const ReplayOptions& o, const std::atomic<bool>& stop, std::ostream& status) {
  DUET_THROW_UNLESS(ConfigError, o.rate > 0 && o.rate <= 1000, "replay: --rate ", o.rate, ", expected (0, 1000]");
  DUET_THROW_UNLESS(ConfigError, o.start_offset_s >= 0, "replay: --start-offset ", o.start_offset_s, ", expected >= 0");
  // 1. The channels (a front-to-back pass that stops at the first message of each channel would need an index;
  //    recordings are read twice instead, which costs decompression only).
  std::map<std::uint16_t, Channel> channels;
  std::uint64_t first_time = UINT64_MAX;
  const ScanResult info = scan_mcap(o.file, {nullptr, [&](const Channel& c) { channels[c.id] = c; },
                                             [&](const Message& m) {
                                               first_time = std::min(first_time, m.log_time);
                                               return true;
                                             }});
  if (!info.complete) status << "replay: " << o.file << " is incomplete (" << info.stopped << "); playing what is readable\n";
  const std::set<std::string> only(o.topics.begin(), o.topics.end());
  for (const std::string& t : only) {
    const bool known = std::any_of(channels.begin(), channels.end(), [&](const auto& c) { return c.second.topic == t; });
    DUET_THROW_UNLESS(ConfigError, known, "replay: --topics: '", t, "' is not in ", o.file);
  }
  for (const auto& [from, to] : o.remap) {
    const bool known = std::any_of(channels.begin(), channels.end(), [&](const auto& c) { return c.second.topic == from; });
    DUET_THROW_UNLESS(ConfigError, known, "replay: --remap: '", from, "' is not in ", o.file);
  }
  auto participant = mw::Participant::create(o.dds);
  std::map<std::uint16_t, Output> outs;
  for (const auto& [id, c] : channels) {
    if (!only.empty() && !only.count(c.topic)) continue;
    mw::TypeId type;
    const auto t = c.metadata.find("duet.type");
    DUET_THROW_UNLESS(BagError, t != c.metadata.end() && mw::type_from_name(t->second, type), o.file, ": channel '", c.topic,
                      "' has no Duet type (metadata duet.type)");
    // The recorded QoS; a reliable topic gets a deep history so that a fast replay never overwrites unsent samples.
    mw::Qos q = qos_from_metadata(c.metadata, mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0});
    if (q.reliability == mw::Reliability::kReliable) q.depth = std::max(q.depth, 1000);
    const auto r = o.remap.find(c.topic);
    Output out{r == o.remap.end() ? c.topic : r->second, type, nullptr};
    out.pub = std::make_unique<mw::SerializedPublisher>(*participant, type, out.topic, q);
    outs.emplace(id, std::move(out));
  }
  DUET_THROW_UNLESS(ConfigError, !outs.empty(), "replay: nothing to play (no channels selected in ", o.file, ")");
  // 2. Readers: wait until each topic is matched (bounded), so the first messages are not published to nobody.
  const auto wait_end = Clock::now() + std::chrono::duration<double>(o.wait_for_readers_s);
  while (!stop && Clock::now() < wait_end &&
         !std::all_of(outs.begin(), outs.end(), [](auto& e) { return e.second.pub->status().matched_readers > 0; }))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  status << "replay: " << outs.size() << " topic(s) from " << o.file << " at rate " << o.rate << (o.loop ? ", looping" : "") << '\n';

  // Wake-ups as close to the schedule as the kernel allows (the default timer slack is 50 µs).
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  Keys keys(o.keys);
  if (keys.active()) status << "replay: keys — space pause/resume, s step (paused), q quit\n";
  ReplaySummary sum;
  std::vector<double> late_us;
  late_us.reserve(1 << 16);
  const auto t_begin = Clock::now();
  const std::uint64_t offset_ns = static_cast<std::uint64_t>(o.start_offset_s * 1e9);
  bool paused = false, quit = false;
  do {
    // The schedule starts at the pass's first message, once it has been read: reading the file's first chunk
    // would otherwise make it, and every message after it until the player caught up, late.
    const std::uint64_t base = first_time + offset_ns;
    MessagePrefetch ahead(o.file, [&](std::uint16_t ch, std::uint64_t t) { return t >= base && outs.count(ch); });
    PrefetchedMessage m;
    std::optional<Clock::time_point> start;
    while (!stop && !quit && ahead.next(m)) {
      if (!start) start = Clock::now();
      const auto due = [&] {
        return *start + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.log_time - base) / o.rate));
      };
      bool step = false;
      for (;;) {  // keys, pause, then sleep to the target (the last kSpinUs spinning)
        const int k = keys.poll(0);
        if (k == ' ') {
          paused = !paused;
          status << (paused ? "replay: paused\n" : "replay: resumed\n") << std::flush;
        } else if (k == 'q') {
          quit = true;
        } else if (k == 's' && paused) {
          step = true;
        }
        if (stop || quit) break;
        if (paused && !step) {
          const auto p0 = Clock::now();
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
          *start += Clock::now() - p0;  // paused time does not count
          continue;
        }
        // Long waits (a gap in the recording, a slow --rate) sleep in 10 ms slices so that a signal or a key
        // is seen at once, not after the gap; never past the spin start (an overslept slice makes it late).
        const auto t_sleep = due() - std::chrono::microseconds(kSpinUs);
        if (!step && Clock::now() + std::chrono::milliseconds(10) < t_sleep) {
          std::this_thread::sleep_until(std::min(Clock::now() + std::chrono::milliseconds(10), t_sleep - std::chrono::milliseconds(2)));
          continue;
        }
        break;
      }
      if (stop || quit) break;
      if (!step) {
        const auto target = due();
        if (Clock::now() < target - std::chrono::microseconds(kSpinUs)) std::this_thread::sleep_until(target - std::chrono::microseconds(kSpinUs));
        while (Clock::now() < target) {
        }
        late_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - target).count());
      } else {
        *start = Clock::now() - std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.log_time - base) / o.rate));
      }
      mw::SerializedSample s;
      s.bytes = std::move(m.bytes);
      if (outs.at(m.channel_id).pub->publish(s)) ++sum.published;
      else ++sum.failed;
    }
  } while (o.loop && !stop && !quit);
  // Reliable samples still in flight: give the readers a moment to acknowledge before the writers go away.
  const auto drain_end = Clock::now() + std::chrono::milliseconds(300);
  while (Clock::now() < drain_end && !stop) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  sum.seconds = std::chrono::duration<double>(Clock::now() - t_begin).count();
  if (!late_us.empty()) {
    std::sort(late_us.begin(), late_us.end());
    sum.timing_error_p50_us = late_us[late_us.size() / 2];
    sum.timing_error_p99_us = late_us[std::min(late_us.size() - 1, late_us.size() * 99 / 100)];
    sum.timing_error_max_us = late_us.back();
  }
  return sum;
}

}  // namespace duet::bag
