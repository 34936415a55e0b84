// SPDX-License-Identifier: Apache-2.0
#pragma once
// MCAP (https://mcap.dev/spec, version 0) records Duet writes and reads, and their little-endian encoding.
// Duet writes: Header, Schema, Channel, Message inside Chunks, MessageIndex after each chunk, DataEnd, then a
// summary (Schema, Channel, Statistics, ChunkIndex, SummaryOffset) and the Footer.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "duet/error.hpp"

namespace duet::bag {

/// A file that is not MCAP, is truncated where that is not allowed, or holds a malformed record.
class BagError : public Error {
 public:
  using Error::Error;
};

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

struct Schema {
  std::uint16_t id{0};
  std::string name, encoding;
  std::string data;
};

struct Channel {
  std::uint16_t id{0}, schema_id{0};
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time{0}, publish_time{0};  ///< ns since the Unix epoch
  const std::uint8_t* data{nullptr};
  std::size_t size{0};
};

struct ChunkIndex {
  std::uint64_t message_start_time{0}, message_end_time{0}, chunk_start_offset{0}, chunk_length{0};
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length{0};
  std::string compression;
  std::uint64_t compressed_size{0}, uncompressed_size{0};
};

/// Appends little-endian fields to a byte buffer.
struct Out {
  std::vector<std::uint8_t>& b;
  template <typename T>
  void num(T v) {
    const std::size_t at = b.size();
    b.resize(at + sizeof(T));
    for (std::size_t i = 0; i < sizeof(T); ++i) b[at + i] = static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i));
  }
  void str(const std::string& s) {
    num(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const std::uint8_t* p, std::size_t n) { b.insert(b.end(), p, p + n); }
  /// Starts a record; returns the position of its length field (fill with end_record).
  std::size_t begin_record(Op op) {
    b.push_back(static_cast<std::uint8_t>(op));
    const std::size_t at = b.size();
    num<std::uint64_t>(0);
    return at;
  }
  void end_record(std::size_t at) {
    const std::uint64_t len = b.size() - at - 8;
    for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(len >> (8 * i));
  }
};

/// Reads little-endian fields from a record's content; throws BagError naming the field when it runs out.
struct In {
  const std::uint8_t* p;
  std::size_t n, off{0};
  const char* record;
  void need(std::size_t k, const char* field) const {
    if (k > n - off)  // not off + k > n: a size read from the file (2^64 - 1) would wrap around
      throw BagError(std::string(record) + " record: field '" + field + "' needs " + std::to_string(k) + " bytes at offset " +
                     std::to_string(off) + " of " + std::to_string(n));
  }
  template <typename T>
  T num(const char* field) {
    need(sizeof(T), field);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[off + i]) << (8 * i);
    off += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str(const char* field) {
    const auto len = num<std::uint32_t>(field);
    need(len, field);
    std::string s(reinterpret_cast<const char*>(p + off), len);
    off += len;
    return s;
  }
};

/// CRC-32 (IEEE, as zlib and MCAP).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t seed = 0);

}  // namespace duet::bag
