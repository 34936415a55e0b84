// SPDX-License-Identifier: Apache-2.0
#include "duet/bag/mcap_writer.hpp"

#include <fcntl.h>
#include <lz4frame.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>

namespace duet::bag {

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t seed) {
  return static_cast<std::uint32_t>(::crc32_z(seed, data, size));
}

Compression parse_compression(const std::string& s) {
  if (s == "zstd") return Compression::kZstd;
  if (s == "lz4") return Compression::kLz4;
  if (s == "none") return Compression::kNone;
  throw ConfigError("compression: '" + s + "', expected zstd, lz4 or none");
}

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: return "";
  }
  return "";
}

struct McapWriter::Compressor {
  ZSTD_CCtx* zstd{ZSTD_createCCtx()};
  ~Compressor() { ZSTD_freeCCtx(zstd); }
  // Level 1: the recorder must keep up with hundreds of thousands of small messages per second on one core.
  void compress(Compression c, const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) {
    if (c == Compression::kZstd) {
      out.resize(ZSTD_compressBound(in.size()));
      const std::size_t n = ZSTD_compressCCtx(zstd, out.data(), out.size(), in.data(), in.size(), 1);
      if (ZSTD_isError(n)) throw BagError(std::string("zstd: ") + ZSTD_getErrorName(n));
      out.resize(n);
    } else if (c == Compression::kLz4) {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof prefs);
      prefs.frameInfo.contentSize = in.size();
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) throw BagError(std::string("lz4: ") + LZ4F_getErrorName(n));
      out.resize(n);
    } else {
      out = in;
    }
  }
};

void append_schema(Out& o, const Schema& s) {
  const std::size_t at = o.begin_record(Op::kSchema);
  o.num(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.num(static_cast<std::uint32_t>(s.data.size()));
  o.raw(reinterpret_cast<const std::uint8_t*>(s.data.data()), s.data.size());
  o.end_record(at);
}

void append_channel(Out& o, const Channel& c) {
  const std::size_t at = o.begin_record(Op::kChannel);
  o.num(c.id);
  o.num(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  std::vector<std::uint8_t> map;
  Out m{map};
  for (const auto& [k, v] : c.metadata) m.str(k), m.str(v);
  o.num(static_cast<std::uint32_t>(map.size()));
  o.raw(map.data(), map.size());
  o.end_record(at);
}

McapWriter::McapWriter(const std::string& path, const WriterOptions& options)
    : path_(path), options_(options), compressor_(std::make_unique<Compressor>()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw BagError(path + ": cannot create: " + std::strerror(errno));
  std::vector<std::uint8_t> b(std::begin(kMagic), std::end(kMagic));
  Out o{b};
  const std::size_t at = o.begin_record(Op::kHeader);
  o.str(options_.profile);
  o.str("duet");
  o.end_record(at);
  put(b);
  chunk_.reserve(options_.chunk_size + 65536);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
}

void McapWriter::put(const std::vector<std::uint8_t>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw BagError(path_ + ": write failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  offset_ += bytes.size();
  stats_.bytes_written = offset_;
}

void McapWriter::add_schema(const Schema& s) {
  DUET_THROW_UNLESS(BagError, s.id != 0, path_, ": schema '", s.name, "': id 0 is reserved");
  for (const Schema& e : schemas_) DUET_THROW_UNLESS(BagError, e.id != s.id, path_, ": schema id ", s.id, " added twice");
  schemas_.push_back(s);
  // Outside any chunk (MCAP allows both): a damaged chunk must not take the definitions of every later message
  // with it (issue #11, class 6). The open chunk is written after this record, so order is kept.
  std::vector<std::uint8_t> b;
  Out o{b};
  append_schema(o, s);
  put(b);
}

void McapWriter::add_channel(const Channel& c) {
  for (const Channel& e : channels_) DUET_THROW_UNLESS(BagError, e.id != c.id, path_, ": channel id ", c.id, " added twice");
  channels_.push_back(c);
  std::vector<std::uint8_t> b;  // outside any chunk, like schemas
  Out o{b};
  append_channel(o, c);
  put(b);
}

void McapWriter::write(const Message& m) {
  Out o{chunk_};
  const std::uint64_t at_offset = chunk_.size();
  const std::size_t at = o.begin_record(Op::kMessage);
  o.num(m.channel_id);
  o.num(m.sequence);
  o.num(m.log_time);
  o.num(m.publish_time);
  o.raw(m.data, m.size);
  o.end_record(at);
  index_[m.channel_id].emplace_back(m.log_time, at_offset);
  chunk_start_ = std::min(chunk_start_, m.log_time);
  chunk_end_ = std::max(chunk_end_, m.log_time);
  start_ = std::min(start_, m.log_time);
  end_ = std::max(end_, m.log_time);
  ++channel_counts_[m.channel_id];
  ++stats_.messages;
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty() || closed_) return;
  compressor_->compress(options_.compression, chunk_, compressed_);
  out_.clear();
  Out o{out_};
  ChunkIndex ci;
  ci.chunk_start_offset = offset_;
  ci.message_start_time = chunk_start_ == UINT64_MAX ? 0 : chunk_start_;
  ci.message_end_time = chunk_end_;
  ci.compression = compression_name(options_.compression);
  ci.compressed_size = compressed_.size();
  ci.uncompressed_size = chunk_.size();
  const std::size_t at = o.begin_record(Op::kChunk);
  o.num(ci.message_start_time);
  o.num(ci.message_end_time);
  o.num<std::uint64_t>(chunk_.size());
  o.num(crc32(chunk_.data(), chunk_.size()));
  o.str(ci.compression);
  o.num<std::uint64_t>(compressed_.size());
  o.raw(compressed_.data(), compressed_.size());
  o.end_record(at);
  ci.chunk_length = out_.size();
  const std::size_t index_start = out_.size();
  for (const auto& [channel, entries] : index_) {
    ci.message_index_offsets[channel] = offset_ + out_.size();
    const std::size_t r = o.begin_record(Op::kMessageIndex);
    o.num(channel);
    o.num(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) o.num(t), o.num(off);
    o.end_record(r);
  }
  ci.message_index_length = out_.size() - index_start;
  put(out_);
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunks;
  chunk_.clear();
  index_.clear();
  chunk_start_ = UINT64_MAX;
  chunk_end_ = 0;
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  closed_ = true;
  out_.clear();
  Out o{out_};
  std::size_t at = o.begin_record(Op::kDataEnd);
  o.num<std::uint32_t>(0);  // data section CRC not computed
  o.end_record(at);
  put(out_);
  // Summary: one group per record kind, each found through a SummaryOffset.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> s;
  Out so{s};
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, auto&& body) {
    const std::uint64_t start = summary_start + s.size();
    body();
    if (summary_start + s.size() > start) groups.push_back({op, start, summary_start + s.size() - start});
  };
  group(Op::kSchema, [&] {
    for (const Schema& x : schemas_) append_schema(so, x);
  });
  group(Op::kChannel, [&] {
    for (const Channel& x : channels_) append_channel(so, x);
  });
  group(Op::kStatistics, [&] {
    const std::size_t r = so.begin_record(Op::kStatistics);
    so.num<std::uint64_t>(stats_.messages);
    so.num(static_cast<std::uint16_t>(schemas_.size()));
    so.num(static_cast<std::uint32_t>(channels_.size()));
    so.num<std::uint32_t>(0);  // attachments
    so.num<std::uint32_t>(0);  // metadata
    so.num(static_cast<std::uint32_t>(chunk_indexes_.size()));
    so.num<std::uint64_t>(stats_.messages ? start_ : 0);
    so.num<std::uint64_t>(stats_.messages ? end_ : 0);
    so.num(static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (const auto& [c, n] : channel_counts_) so.num(c), so.num(n);
    so.end_record(r);
  });
  group(Op::kChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      const std::size_t r = so.begin_record(Op::kChunkIndex);
      so.num(ci.message_start_time);
      so.num(ci.message_end_time);
      so.num(ci.chunk_start_offset);
      so.num(ci.chunk_length);
      so.num(static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
      for (const auto& [c, off] : ci.message_index_offsets) so.num(c), so.num(off);
      so.num(ci.message_index_length);
      so.str(ci.compression);
      so.num(ci.compressed_size);
      so.num(ci.uncompressed_size);
      so.end_record(r);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + s.size();
  for (const Group& g : groups) {
    const std::size_t r = so.begin_record(Op::kSummaryOffset);
    so.num(static_cast<std::uint8_t>(g.op));
    so.num(g.start);
    so.num(g.length);
    so.end_record(r);
  }
  // Footer: the CRC covers the summary and the footer up to and including summary_offset_start.
  so.num(static_cast<std::uint8_t>(Op::kFooter));
  so.num<std::uint64_t>(20);
  so.num(groups.empty() ? std::uint64_t{0} : summary_start);
  so.num(groups.empty() ? std::uint64_t{0} : summary_offset_start);
  so.num(crc32(s.data(), s.size()));
  so.raw(kMagic, sizeof kMagic);
  put(s);
  ::fsync(fd_);
  ::close(fd_);
  fd_ = -1;
}

}  // namespace duet::bag
