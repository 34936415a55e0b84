// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet bag info | export | recover`.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "duet/bag/mcap_reader.hpp"
#include "duet/bag/mcap_writer.hpp"

namespace duet::bag {

struct ChannelInfo {
  std::uint16_t id{0};
  std::string topic, type, reliability;
  std::uint64_t messages{0}, bytes{0}, gaps{0}, lost{0};  ///< gaps: jumps in Header.seq; lost: samples missing in them
  std::uint64_t first_ns{0}, last_ns{0};
};

struct BagInfo {
  std::string path;
  ScanResult scan;
  std::uint64_t file_bytes{0}, first_ns{0}, last_ns{0}, messages{0};
  std::vector<ChannelInfo> channels;
};

BagInfo bag_info(const std::string& path);
void print_info(const BagInfo& info, std::ostream& out);

/// One JSON object per message: {"topic", "type", "log_time", "publish_time", "sequence", "message": {...}}, the
/// message decoded from its CDR (or "error" with the reason). Returns the number of lines written.
std::uint64_t export_jsonl(const std::string& path, const std::vector<std::string>& topics, std::ostream& out);

struct RecoverResult {
  ScanResult input;
  std::uint64_t messages{0};
  std::string output;
};
/// Reads `in` up to its last intact chunk and writes a complete, indexed `out`.
RecoverResult recover(const std::string& in, const std::string& out, const WriterOptions& options);

}  // namespace duet::bag
