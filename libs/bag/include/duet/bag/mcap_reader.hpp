// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reads an MCAP file front to back: schemas, channels and messages in file order (a chunk's records in its
// order), decompressing chunks (zstd, lz4, none) and checking their CRCs. A file cut short (a recorder killed
// with kill -9) is read up to its last complete, intact chunk; the result says where and why reading stopped.
#include <cstdint>
#include <functional>
#include <string>

#include "duet/bag/mcap_records.hpp"

namespace duet::bag {

struct ScanResult {
  bool complete{false};           ///< DataEnd, summary and footer present
  std::uint64_t data_end{0};      ///< file offset after the last complete record of the data section
  std::uint64_t file_size{0};
  std::uint64_t chunks{0}, messages{0};
  std::string stopped;            ///< why reading stopped early ("" when complete)
  /// Chunks that were skipped because they are damaged (CRC, decompression, sizes), "at byte N: why" each; reading
  /// went on with the next record. Their messages are lost, the rest is delivered.
  std::vector<std::string> damaged;
};

/// Most uncompressed bytes of one chunk Duet reads (its writer closes chunks at 4 MiB by default and at most at
/// kMaxChunkBytes / 4): a larger claim is damage, not data, and is never allocated.
inline constexpr std::uint64_t kMaxChunkBytes = 256ULL << 20;
/// The most a zstd frame can expand: every 128 KiB block as a 4-byte RLE block.
inline constexpr std::uint64_t kMaxZstdRatio = 32768;

struct ScanCallbacks {
  std::function<void(const Schema&)> schema;
  std::function<void(const Channel&)> channel;
  /// Return false to stop reading.
  std::function<bool(const Message&)> message;
};

/// Reads `path`. Throws BagError when it is not an MCAP file at all; a truncated or corrupt tail is reported in
/// the result, not thrown.
ScanResult scan_mcap(const std::string& path, const ScanCallbacks& cb);

}  // namespace duet::bag
