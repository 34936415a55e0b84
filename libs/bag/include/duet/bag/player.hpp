// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet replay`: publishes a recording's payloads with its timing (log time, scaled by the rate) and each
// channel's recorded QoS; on a terminal, space pauses/resumes, `s` steps one message while paused, `q` quits.
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "duet/mw/participant.hpp"

namespace duet::bag {

struct ReplayOptions {
  std::string file;
  double rate{1.0};
  bool loop{false};
  double start_offset_s{0};                  ///< skip this much of the recording
  std::vector<std::string> topics;           ///< empty = all
  std::map<std::string, std::string> remap;  ///< recorded topic → published topic
  mw::ParticipantOptions dds;
  double wait_for_readers_s{2.0};            ///< before the first message: until every topic has a reader, at most this
  bool keys{true};                           ///< keyboard control when stdin is a terminal
};

struct ReplaySummary {
  std::uint64_t published{0}, failed{0};
  double timing_error_p50_us{0}, timing_error_p99_us{0}, timing_error_max_us{0};  ///< lateness against the schedule
  double seconds{0};
};

/// Throws ConfigError (bad options, unknown topic), BagError (unreadable file) or MiddlewareError.
ReplaySummary replay(const ReplayOptions& o, const std::atomic<bool>& stop, std::ostream& status);

/// Parses "from:=to". Throws ConfigError.
std::pair<std::string, std::string> parse_remap(const std::string& s);

}  // namespace duet::bag
