// SPDX-License-Identifier: Apache-2.0
// MCAP writer and reader: round trip with each compression, chunking, the summary, a file cut at every kind of
// place (as kill -9 leaves it), a corrupt chunk, a file that is not MCAP; channel QoS metadata and Header.seq.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <tuple>

#include "duet/bag/bag_tools.hpp"
#include "duet/bag/channel_info.hpp"
#include "duet/bag/mcap_reader.hpp"
#include "duet/bag/mcap_writer.hpp"
#include "duet/mw/cdr.hpp"

namespace duet::bag {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("duet_mcap_" + std::to_string(getpid()) + "_" + name)).string();
}

std::vector<std::uint8_t> payload(std::uint32_t i) {
  std::vector<std::uint8_t> p(40 + i % 50);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i * 31 + k);
  return p;
}

// Writes n messages on two channels; returns the path.
std::string write_file(const std::string& name, Compression c, std::uint32_t n, std::size_t chunk_size) {
  const std::string path = temp(name);
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  McapWriter w(path, o);
  w.add_schema({1, "duet::msg::KinematicState", "omgidl", "module duet { };"});
  w.add_channel({1, 1, "duet/a/state", "cdr", {{"duet.reliability", "best_effort"}}});
  w.add_channel({2, 1, "duet/b/state", "cdr", {}});
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto p = payload(i);
    w.write({static_cast<std::uint16_t>(1 + i % 2), i, 1000000000ULL + i * 1000ULL, 999000000ULL + i * 1000ULL, p.data(), p.size()});
  }
  w.close();
  return path;
}

struct Collected {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<std::pair<Message, std::vector<std::uint8_t>>> messages;
};

ScanResult collect(const std::string& path, Collected& c) {
  return scan_mcap(path, {[&](const Schema& s) { c.schemas.push_back(s); }, [&](const Channel& ch) { c.channels.push_back(ch); },
                          [&](const Message& m) {
                            c.messages.push_back({m, std::vector<std::uint8_t>(m.data, m.data + m.size)});
                            return true;
                          }});
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EveryMessageComesBackInOrderWithItsTimes) {
  const std::string path = write_file(std::string("rt_") + compression_name(GetParam()), GetParam(), 5000, 16 * 1024);
  Collected c;
  const ScanResult r = collect(path, c);
  EXPECT_TRUE(r.complete) << r.stopped;
  EXPECT_GT(r.chunks, 5u);
  ASSERT_EQ(c.messages.size(), 5000u);
  ASSERT_EQ(c.channels.size(), 2u);
  EXPECT_EQ(c.channels[0].metadata.at("duet.reliability"), "best_effort");
  ASSERT_EQ(c.schemas.size(), 1u);
  EXPECT_EQ(c.schemas[0].encoding, "omgidl");
  for (std::uint32_t i = 0; i < 5000; ++i) {
    const auto& [m, bytes] = c.messages[i];
    EXPECT_EQ(m.sequence, i);
    EXPECT_EQ(m.channel_id, 1 + i % 2);
    EXPECT_EQ(m.log_time, 1000000000ULL + i * 1000ULL);
    EXPECT_EQ(m.publish_time, 999000000ULL + i * 1000ULL);
    ASSERT_EQ(bytes, payload(i)) << i;
  }
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values(Compression::kZstd, Compression::kLz4, Compression::kNone),
                         [](const auto& i) { return std::string(i.param == Compression::kNone ? "none" : compression_name(i.param)); });

TEST(Mcap, FileCutAnywhereReadsToItsLastCompleteChunk) {
  const std::string path = write_file("cut", Compression::kZstd, 3000, 8 * 1024);
  Collected full;
  const ScanResult all = collect(path, full);
  ASSERT_TRUE(all.complete);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut at many places of the data section: never an exception, messages are a prefix of the full list and
  // only whole chunks are delivered.
  for (std::size_t cut = 9; cut < all.data_end; cut += 997) {
    const std::string p = temp("cut_part");
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    Collected part;
    const ScanResult r = collect(p, part);
    EXPECT_FALSE(r.complete);
    EXPECT_FALSE(r.stopped.empty());
    EXPECT_LE(r.data_end, cut);
    ASSERT_LE(part.messages.size(), full.messages.size());
    for (std::size_t i = 0; i < part.messages.size(); ++i) ASSERT_EQ(part.messages[i].second, full.messages[i].second);
    std::filesystem::remove(p);
  }
  std::filesystem::remove(path);
}

TEST(Mcap, CorruptBytesNeverThrowAndLoseAtMostWhatTheyHit) {
  const std::string path = write_file("corrupt", Compression::kNone, 2000, 8 * 1024);
  Collected full;
  const ScanResult all = collect(path, full);
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(all.data_end / 2));
  f.put('\x5a').put('\x5a').put('\x5a');
  f.close();
  Collected part;
  const ScanResult r = collect(path, part);
  EXPECT_TRUE(!r.damaged.empty() || !r.stopped.empty());
  if (!r.damaged.empty()) {
    EXPECT_NE(r.damaged[0].find("at byte"), std::string::npos) << r.damaged[0];
  }
  EXPECT_LT(part.messages.size(), full.messages.size());
  std::filesystem::remove(path);
}

// The records of a file from the documented layout (magic, then op u8 | length u64 LE | content), not from the
// reader under test: (op, offset of the record, length of its content).
std::vector<std::tuple<int, std::size_t, std::uint64_t>> records_of(const std::vector<char>& b) {
  std::vector<std::tuple<int, std::size_t, std::uint64_t>> v;
  std::size_t off = 8;
  while (off + 9 <= b.size()) {
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[off + 1 + i])) << (8 * i);
    v.emplace_back(static_cast<std::uint8_t>(b[off]), off, len);
    off += 9 + len;
  }
  return v;
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

void put_u64(std::vector<char>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// Issue #11, class 6: one flipped bit in the first of 8 chunks loses that chunk's messages only; reading and
// `recover` go on with the next record and say what was dropped.
TEST_P(RoundTrip, ADamagedChunkIsSkippedAndTheRestIsRead) {
  const std::string path = write_file("damaged", GetParam(), 4000, 32 * 1024);
  Collected full;
  ASSERT_TRUE(collect(path, full).complete);
  std::vector<char> b = bytes_of(path);
  std::vector<std::size_t> chunks;
  std::vector<std::uint64_t> lengths;
  for (const auto& [op, off, len] : records_of(b))
    if (op == 0x06) chunks.push_back(off), lengths.push_back(len);
  ASSERT_GE(chunks.size(), 8u);
  b[chunks[0] + 9 + lengths[0] - 100] ^= 0x10;  // a bit inside the first chunk's records
  const std::string bad = temp("damaged_bit.mcap");
  std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  Collected part;
  const ScanResult r = collect(bad, part);
  EXPECT_TRUE(r.complete) << r.stopped;
  ASSERT_EQ(r.damaged.size(), 1u);
  EXPECT_NE(r.damaged[0].find("at byte " + std::to_string(chunks[0])), std::string::npos) << r.damaged[0];
  EXPECT_EQ(part.channels.size(), 2u) << "channel definitions live outside chunks";
  EXPECT_GT(part.messages.size(), full.messages.size() * 6 / 8);
  EXPECT_LT(part.messages.size(), full.messages.size());
  // What is delivered is the tail of the full list, unchanged.
  const std::size_t skip = full.messages.size() - part.messages.size();
  for (std::size_t i = 0; i < part.messages.size(); ++i) ASSERT_EQ(part.messages[i].second, full.messages[skip + i].second);
  const std::string out = temp("damaged_bit.recovered.mcap");
  const RecoverResult rec = recover(bad, out, {});
  EXPECT_EQ(rec.messages, part.messages.size());
  ASSERT_EQ(rec.input.damaged.size(), 1u);
  Collected again;
  const ScanResult ra = collect(out, again);
  EXPECT_TRUE(ra.complete);
  EXPECT_TRUE(ra.damaged.empty());
  EXPECT_EQ(again.messages.size(), part.messages.size());
  for (const auto& p : {path, bad, out}) std::filesystem::remove(p);
}

// Found by fuzz/mcap_reader_fuzz.cpp: an lz4 chunk whose frame holds more than its uncompressed_size looped forever
// (no progress with a full output buffer). Now it is a damaged chunk like any other.
TEST(Mcap, AnLz4ChunkLargerThanItsDeclaredSizeIsDamageNotAHang) {
  const std::string path = write_file("lz4_more", Compression::kLz4, 2000, 32 * 1024);
  std::vector<char> b = bytes_of(path);
  std::size_t chunk = 0;
  for (const auto& [op, off, len] : records_of(b))
    if (op == 0x06 && chunk == 0) chunk = off;
  ASSERT_NE(chunk, 0u);
  const std::size_t usize_at = chunk + 9 + 16;
  std::uint64_t usize = 0;
  for (int i = 0; i < 8; ++i) usize |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b[usize_at + i])) << (8 * i);
  put_u64(b, usize_at, usize / 2);
  const std::string bad = temp("lz4_more_bad.mcap");
  std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
  Collected c;
  const ScanResult r = collect(bad, c);
  ASSERT_EQ(r.damaged.size(), 1u);
  EXPECT_NE(r.damaged[0].find("lz4 chunk"), std::string::npos) << r.damaged[0];
  for (const auto& p : {path, bad}) std::filesystem::remove(p);
}

long max_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// Issue #11, class 7: a chunk claiming 4 GiB or 2^62 uncompressed bytes (or 2^64 - 1 compressed ones) in a small
// file is damage: named with the offset, never allocated.
TEST_P(RoundTrip, SizesReadFromTheFileAreBoundedBeforeUse) {
  const std::string path = write_file("sizes", GetParam(), 3000, 32 * 1024);
  const std::vector<char> good = bytes_of(path);
  std::size_t chunk = 0;
  for (const auto& [op, off, len] : records_of(good))
    if (op == 0x06 && chunk == 0) chunk = off;
  ASSERT_NE(chunk, 0u);
  const std::size_t usize_at = chunk + 9 + 16;  // after message_start_time, message_end_time
  const long rss0 = max_rss_kb();
  for (const std::uint64_t claim : {4294967296ULL, 1ULL << 62, ~0ULL}) {
    std::vector<char> b = good;
    put_u64(b, usize_at, claim);
    const std::string bad = temp("sizes_bad.mcap");
    std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    Collected c;
    const ScanResult r = collect(bad, c);
    ASSERT_EQ(r.damaged.size(), 1u) << claim;
    EXPECT_NE(r.damaged[0].find("at byte " + std::to_string(chunk) + ": Chunk: uncompressed_size " + std::to_string(claim)),
              std::string::npos)
        << r.damaged[0];
    std::filesystem::remove(bad);
  }
  // The records length (after the compression string) claiming 2^64 - 1 bytes.
  {
    std::vector<char> b = good;
    std::uint32_t name_len = 0;
    for (int i = 0; i < 4; ++i) name_len |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[usize_at + 12 + i])) << (8 * i);
    put_u64(b, usize_at + 12 + 4 + name_len, ~0ULL);
    const std::string bad = temp("sizes_bad.mcap");
    std::ofstream(bad, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    Collected c;
    const ScanResult r = collect(bad, c);
    ASSERT_EQ(r.damaged.size(), 1u);
    EXPECT_NE(r.damaged[0].find("field 'records' needs 18446744073709551615 bytes"), std::string::npos) << r.damaged[0];
    std::filesystem::remove(bad);
  }
  EXPECT_LT(max_rss_kb() - rss0, 200 * 1024) << "a claimed size was allocated";
  std::filesystem::remove(path);
}

TEST(Mcap, NotAnMcapFileIsAnError) {
  const std::string p = temp("not_mcap");
  std::ofstream(p) << "hello world, not a recording";
  EXPECT_THROW(scan_mcap(p, {}), BagError);
  EXPECT_THROW(scan_mcap(temp("missing"), {}), BagError);
  EXPECT_THROW(parse_compression("gzip"), ConfigError);
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace duet::bag

namespace duet::bag {
namespace {

TEST(ChannelInfo, QosRoundTripsThroughMetadataAndBadValuesAreErrors) {
  const mw::Qos q{mw::Reliability::kBestEffort, mw::Durability::kTransientLocal, 5, 3000000, 10000000};
  const mw::Qos back = qos_from_metadata(qos_metadata(q), mw::command_qos());
  EXPECT_EQ(back.reliability, q.reliability);
  EXPECT_EQ(back.durability, q.durability);
  EXPECT_EQ(back.depth, 5);
  EXPECT_EQ(back.deadline_ns, q.deadline_ns);
  EXPECT_EQ(back.liveliness_lease_ns, q.liveliness_lease_ns);
  EXPECT_THROW(qos_from_metadata({{"duet.reliability", "sometimes"}}, q), BagError);
  EXPECT_THROW(qos_from_metadata({{"duet.deadline_ns", "-4"}}, q), BagError);
  EXPECT_THROW(qos_from_metadata({{"duet.history_depth", "12x"}}, q), BagError);
  EXPECT_EQ(qos_from_metadata({}, q).depth, 5);  // missing keys keep the fallback
}

TEST(ChannelInfo, HeaderSeqIsReadFromTheBytesOfEveryFrameIdLength) {
  for (const std::string frame : {"", "a", "abc", "abcd", "world", "a_much_longer_frame_name"}) {
    mw::JointVelocityCommand c;
    c.header.frame_id = frame;
    c.header.seq = 0x0102030405060708ULL;
    std::vector<std::uint8_t> b;
    mw::cdr_encode(c, b);
    std::uint64_t seq = 0;
    ASSERT_TRUE(header_seq(b.data(), b.size(), seq)) << frame;
    EXPECT_EQ(seq, c.header.seq) << frame;
    EXPECT_FALSE(header_seq(b.data(), 10, seq));
  }
}

}  // namespace
}  // namespace duet::bag
