// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/mcap_reader.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace duet::bag {
namespace {

Schema parse_schema(In in) {
  Schema s;
  s.id = in.num<std::uint16_t>("id");
  s.name = in.str("name");
  s.encoding = in.str("encoding");
  const auto n = in.num<std::uint32_t>("data");
  in.need(n, "data");
  s.data.assign(reinterpret_cast<const char*>(in.p + in.off), n);
  return s;
}

Channel parse_channel(In in) {
  Channel c;
  c.id = in.num<std::uint16_t>("id");
  c.schema_id = in.num<std::uint16_t>("schema_id");
  c.topic = in.str("topic");
  c.message_encoding = in.str("message_encoding");
  const auto n = in.num<std::uint32_t>("metadata");
  in.need(n, "metadata");
  const std::size_t end = in.off + n;
  while (in.off < end) {
    std::string k = in.str("metadata key");
    c.metadata[k] = in.str("metadata value");
  }
  return c;
}

Message parse_message(In in) {
  Message m;
  m.channel_id = in.num<std::uint16_t>("channel_id");
  m.sequence = in.num<std::uint32_t>("sequence");
  m.log_time = in.num<std::uint64_t>("log_time");
  m.publish_time = in.num<std::uint64_t>("publish_time");
  m.data = in.p + in.off;
  m.size = in.n - in.off;
  return m;
}

void decompress(const std::string& kind, const std::uint8_t* src, std::size_t n, std::vector<std::uint8_t>& out) {
  if (kind.empty()) {
    out.assign(src, src + n);
  } else if (kind == "zstd") {
    const std::size_t r = ZSTD_decompress(out.data(), out.size(), src, n);
    if (ZSTD_isError(r) || r != out.size()) throw BagError(std::string("zstd chunk: ") + (ZSTD_isError(r) ? ZSTD_getErrorName(r) : "size mismatch"));
  } else if (kind == "lz4") {
    LZ4F_dctx* d = nullptr;
    LZ4F_createDecompressionContext(&d, LZ4F_VERSION);
    std::size_t dst = out.size(), srcn = n, done = 0, used = 0;
    std::size_t r = 1;
    while (r != 0 && used < n) {
      dst = out.size() - done;
      srcn = n - used;
      r = LZ4F_decompress(d, out.data() + done, &dst, src + used, &srcn, nullptr);
      if (LZ4F_isError(r)) {
        LZ4F_freeDecompressionContext(d);
        throw BagError(std::string("lz4 chunk: ") + LZ4F_getErrorName(r));
      }
      done += dst;
      used += srcn;
      // No progress (the output is full but the frame goes on, or nothing could be consumed): damage, not a loop
      // forever — found by the fuzzer (fuzz/mcap_reader_fuzz.cpp).
      if (dst == 0 && srcn == 0) {
        LZ4F_freeDecompressionContext(d);
        throw BagError("lz4 chunk: the frame holds more than uncompressed_size or is cut");
      }
    }
    LZ4F_freeDecompressionContext(d);
    if (done != out.size()) throw BagError("lz4 chunk: size mismatch");
  } else {
    throw BagError("chunk compression '" + kind + "' is not supported (zstd, lz4 or none)");
  }
}

}  // namespace

ScanResult scan_mcap(const std::string& path, const ScanCallbacks& cb) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw BagError(path + ": is a directory, expected an MCAP file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw BagError(path + ": cannot open");
  f.seekg(0, std::ios::end);
  ScanResult res;
  res.file_size = static_cast<std::uint64_t>(f.tellg());
  f.seekg(0);
  std::uint8_t magic[8];
  if (!f.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, kMagic, 8) != 0)
    throw BagError(path + ": not an MCAP file (bad magic)");
  std::uint64_t off = 8;
  res.data_end = off;
  std::vector<std::uint8_t> content, chunk;
  bool in_summary = false;
  const auto stop = [&](const std::string& why) {
    res.stopped = "at byte " + std::to_string(off) + ": " + why;
    return res;
  };
  for (;;) {
    std::uint8_t head[9];
    if (!f.read(reinterpret_cast<char*>(head), 9)) {
      if (f.gcount() == 0 && in_summary) return stop("summary without a footer");
      return stop(f.gcount() == 0 ? "end of file (no DataEnd record: the recording was not closed)" : "truncated record header");
    }
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
    if (len > res.file_size - off - 9) return stop("truncated record (" + std::to_string(len) + " bytes declared)");
    content.resize(len);
    if (!f.read(reinterpret_cast<char*>(content.data()), static_cast<std::streamsize>(len))) return stop("truncated record");
    const auto op = static_cast<Op>(head[0]);
    try {
      switch (op) {
        case Op::kSchema:
          if (!in_summary && cb.schema) cb.schema(parse_schema({content.data(), len, 0, "Schema"}));
          break;
        case Op::kChannel:
          if (!in_summary && cb.channel) cb.channel(parse_channel({content.data(), len, 0, "Channel"}));
          break;
        case Op::kMessage:
          ++res.messages;
          if (cb.message && !cb.message(parse_message({content.data(), len, 0, "Message"}))) return res;
          break;
        case Op::kChunk: {
          In in{content.data(), len, 0, "Chunk"};
          in.num<std::uint64_t>("message_start_time");
          in.num<std::uint64_t>("message_end_time");
          const auto usize = in.num<std::uint64_t>("uncompressed_size");
          const auto crc = in.num<std::uint32_t>("uncompressed_crc");
          const std::string kind = in.str("compression");
          const auto csize = in.num<std::uint64_t>("records");
          in.need(csize, "records");
          // Sizes from the file are bounded before anything is allocated: by Duet's limit, and by what the
          // compression can hold (none: equal; zstd: the frame's own content size; lz4: at most 255:1).
          if (usize > kMaxChunkBytes)
            throw BagError("Chunk: uncompressed_size " + std::to_string(usize) + " exceeds the " + std::to_string(kMaxChunkBytes) +
                           " bytes a chunk may have");
          if (kind.empty() && usize != csize)
            throw BagError("Chunk: uncompressed_size " + std::to_string(usize) + " but " + std::to_string(csize) +
                           " uncompressed record bytes");
          if (kind == "zstd") {
            const unsigned long long declared = ZSTD_getFrameContentSize(in.p + in.off, csize);
            if (usize / kMaxZstdRatio > csize + 64)
              throw BagError("Chunk: uncompressed_size " + std::to_string(usize) + " from " + std::to_string(csize) +
                             " zstd bytes exceeds zstd's largest expansion");
            if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != usize)
              throw BagError("Chunk: uncompressed_size " + std::to_string(usize) + " but the zstd frame holds " +
                             (declared == ZSTD_CONTENTSIZE_ERROR ? std::string("no valid frame") : std::to_string(declared) + " bytes"));
          }
          if (kind == "lz4" && usize / 255 > csize + 64)
            throw BagError("Chunk: uncompressed_size " + std::to_string(usize) + " from " + std::to_string(csize) +
                           " lz4 bytes exceeds lz4's 255:1");
          try {
            chunk.resize(usize);
          } catch (const std::bad_alloc&) {
            throw BagError("Chunk: cannot allocate " + std::to_string(usize) + " bytes");
          }
          decompress(kind, in.p + in.off, csize, chunk);
          if (crc != 0 && crc32(chunk.data(), chunk.size()) != crc) throw BagError("chunk CRC mismatch");
          // Parse all of it first: a bad record means the chunk is corrupt and none of it is delivered.
          std::size_t p = 0;
          std::vector<std::pair<Op, std::pair<std::size_t, std::size_t>>> records;
          while (p < chunk.size()) {
            if (chunk.size() - p < 9) throw BagError("Chunk: truncated inner record");
            std::uint64_t l = 0;
            for (int i = 0; i < 8; ++i) l |= static_cast<std::uint64_t>(chunk[p + 1 + static_cast<std::size_t>(i)]) << (8 * i);
            if (l > chunk.size() - p - 9) throw BagError("Chunk: inner record overruns the chunk");
            records.push_back({static_cast<Op>(chunk[p]), {p + 9, l}});
            p += 9 + l;
          }
          for (const auto& [rop, span] : records) {
            const In rin{chunk.data() + span.first, span.second, 0, "chunk record"};
            if (rop == Op::kSchema && cb.schema) cb.schema(parse_schema(rin));
            else if (rop == Op::kChannel && cb.channel) cb.channel(parse_channel(rin));
            else if (rop == Op::kMessage) {
              ++res.messages;
              if (cb.message && !cb.message(parse_message(rin))) return res;
            }
          }
          ++res.chunks;
          break;
        }
        case Op::kDataEnd: in_summary = true; break;
        case Op::kFooter:
          res.complete = true;
          res.data_end = off;
          return res;
        default: break;  // header, indexes, statistics, attachments, metadata: not needed front to back
      }
    } catch (const BagError& e) {
      // A damaged chunk is skipped (its record length is intact: the next record starts after it); damage
      // anywhere else stops the scan.
      if (op != Op::kChunk) return stop(e.what());
      res.damaged.push_back("at byte " + std::to_string(off) + ": " + e.what());
    }
    off += 9 + len;
    if (!in_summary) res.data_end = off;
  }
}

}  // namespace duet::bag
