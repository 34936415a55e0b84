// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet record`: subscribes to the selected topics as serialized samples (the bytes on the wire), picks up topics
// that appear later, and writes them to MCAP with receive time as log time and source time as publish time.
// DDS threads only queue what they take; one thread writes, closes a chunk at least every flush period (≤ 1 s),
// splits files by size or duration, and counts lost samples from gaps in each writer's Header.seq.
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "duet/bag/mcap_writer.hpp"
#include "duet/mw/participant.hpp"

namespace duet::bag {

struct RecordOptions {
  std::string output;              ///< FILE.mcap; with splitting FILE_0.mcap, FILE_1.mcap, ...
  bool all{false};                 ///< every Duet topic, including those that appear later
  std::vector<std::string> topics; ///< exact names
  std::string regex;               ///< ECMAScript regex on the topic name
  WriterOptions writer;
  double flush_period_s{0.5};      ///< a chunk is written at least this often (at most 1 s)
  std::uint64_t split_bytes{0};    ///< start a new file after this many bytes (0 = never)
  double split_duration_s{0};      ///< ... or after this long (0 = never)
  double duration_s{-1};           ///< stop after this long (< 0 = until stopped)
  double status_period_s{1.0};     ///< status line period (0 = no status line)
  mw::ParticipantOptions dds;
};

struct TopicRecord {
  std::string topic, type;
  std::uint64_t messages{0}, bytes{0}, lost{0};
};

struct RecordSummary {
  std::vector<std::string> files;
  std::vector<TopicRecord> topics;
  std::uint64_t messages{0}, bytes{0}, lost{0};
  double seconds{0};
};

/// Records until `stop` or the duration; status lines go to `status`. Throws ConfigError / BagError /
/// MiddlewareError on bad options or I/O failure (the file written so far stays readable).
RecordSummary record(const RecordOptions& o, const std::atomic<bool>& stop, std::ostream& status);

}  // namespace duet::bag
