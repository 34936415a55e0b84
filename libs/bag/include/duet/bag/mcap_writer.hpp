// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes an MCAP file: records go into a chunk in memory; flush_chunk() compresses it and hands it, with its
// message indexes, to the OS in one write — so a process killed at any moment leaves every flushed chunk
// readable (the recorder flushes at least once a second). close() adds the summary and the footer.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "duet/bag/mcap_records.hpp"

namespace duet::bag {

enum class Compression { kNone, kZstd, kLz4 };
/// "zstd" | "lz4" | "none". Throws ConfigError naming the value.
Compression parse_compression(const std::string& s);
/// The MCAP name of a compression ("" for none).
const char* compression_name(Compression c);

struct WriterOptions {
  Compression compression{Compression::kZstd};
  std::size_t chunk_size{4u << 20};  ///< uncompressed bytes after which a chunk is closed
  std::string profile;               ///< MCAP profile ("" = none; Duet's channels are self-describing)
};

struct WriterStats {
  std::uint64_t messages{0}, chunks{0}, bytes_written{0};
};

class McapWriter {
 public:
  /// Creates (truncates) `path` and writes the magic and the header. Throws BagError.
  McapWriter(const std::string& path, const WriterOptions& options);
  ~McapWriter();  ///< closes the file if close() was not called (errors are swallowed: call close())
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema / channel under the id it carries (ids must be unique, 0 is reserved for schemas).
  void add_schema(const Schema& s);
  void add_channel(const Channel& c);
  /// Appends one message to the open chunk; closes the chunk once it reaches chunk_size.
  void write(const Message& m);
  /// Compresses and writes the open chunk (nothing when it is empty).
  void flush_chunk();
  /// Flushes, writes DataEnd, the summary and the footer; the file is complete and indexed afterwards.
  void close();

  const std::string& path() const { return path_; }
  const WriterStats& stats() const { return stats_; }
  std::size_t open_chunk_bytes() const { return chunk_.size(); }

 private:
  void put(const std::vector<std::uint8_t>& bytes);

  std::string path_;
  WriterOptions options_;
  int fd_{-1};
  std::uint64_t offset_{0};
  WriterStats stats_;
  std::vector<std::uint8_t> chunk_, out_, compressed_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_;  // channel → (log time, offset)
  std::uint64_t chunk_start_{UINT64_MAX}, chunk_end_{0}, start_{UINT64_MAX}, end_{0};
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  struct Compressor;
  std::unique_ptr<Compressor> compressor_;
  bool closed_{false};
};

void append_schema(Out& o, const Schema& s);
void append_channel(Out& o, const Channel& c);

}  // namespace duet::bag
