// SPDX-License-Identifier: Apache-2.0
// NatNet frames written out in the test from the published packet description (3.1: counts only; 4.1: every
// count followed by its section's byte size), with a marker set, legacy markers and rigid bodies in front of the
// parser; invalid tracking, truncation, lying counts and sizes, NaN; the connect/server-info handshake; and 10^5
// random datagrams.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "duet/dev/natnet.hpp"

namespace {

using namespace duet::dev::natnet;

struct Out {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(T v) {
    std::uint8_t x[sizeof(T)];
    std::memcpy(x, &v, sizeof(T));
    b.insert(b.end(), x, x + sizeof(T));
  }
  void str(const char* s) { b.insert(b.end(), s, s + std::strlen(s) + 1); }
};

struct Body {
  std::int32_t id;
  float p[3], q[4];  // q: x y z w
  bool valid;
};

// frame number 77, one marker set "hand" with 2 markers, 1 legacy marker, the bodies, empty later sections.
std::vector<std::uint8_t> frame(int major, int minor, const std::vector<Body>& bodies) {
  const bool sizes = major > 4 || (major == 4 && minor >= 1);
  Out o;
  o.put<std::uint16_t>(7);
  o.put<std::uint16_t>(0);  // byte count, filled in below
  o.put<std::int32_t>(77);
  o.put<std::int32_t>(1);
  if (sizes) o.put<std::int32_t>(5 + 4 + 24);  // "hand\0", count, 2 × float[3]
  o.str("hand");
  o.put<std::int32_t>(2);
  for (int i = 0; i < 6; ++i) o.put<float>(0.5f * static_cast<float>(i));
  o.put<std::int32_t>(1);
  if (sizes) o.put<std::int32_t>(12);
  for (int i = 0; i < 3; ++i) o.put<float>(9.0f);
  o.put<std::int32_t>(static_cast<std::int32_t>(bodies.size()));
  if (sizes) o.put<std::int32_t>(static_cast<std::int32_t>(38 * bodies.size()));
  for (const Body& b : bodies) {
    o.put<std::int32_t>(b.id);
    for (float v : b.p) o.put<float>(v);
    for (float v : b.q) o.put<float>(v);
    o.put<float>(0.0004f);                               // mean marker error
    o.put<std::int16_t>(b.valid ? 0x0001 : 0x0000);      // params: bit 0 tracking valid
  }
  const int later = sizes ? 5 : 4;  // skeletons, [assets], labeled markers, force plates, devices
  for (int i = 0; i < later; ++i) {
    o.put<std::int32_t>(0);
    if (sizes) o.put<std::int32_t>(0);
  }
  o.put<std::uint32_t>(0), o.put<std::uint32_t>(0), o.put<double>(1.5);
  o.put<std::uint64_t>(1), o.put<std::uint64_t>(2), o.put<std::uint64_t>(3);
  if (sizes) o.put<std::uint32_t>(1), o.put<std::uint32_t>(0);
  o.put<std::int16_t>(0), o.put<std::int32_t>(0);
  const auto n = static_cast<std::uint16_t>(o.b.size() - 4);
  std::memcpy(o.b.data() + 2, &n, 2);
  return o.b;
}

const std::vector<Body> kBodies = {{1, {0.1f, 0.2f, 1.0f}, {0, 0, 0.7071068f, 0.7071068f}, true},
                                   {3, {-1, 2, 3}, {0, 0, 0, 1}, false}};

class NatNetVersions : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(NatNetVersions, ParsesRigidBodiesBehindMarkerSetsAndLegacyMarkers) {
  const auto [major, minor] = GetParam();
  const Version v{static_cast<std::uint8_t>(major), static_cast<std::uint8_t>(minor)};
  const auto f = frame(major, minor, kBodies);
  Frame out;
  ASSERT_EQ(parse_frame(f.data(), f.size(), v, out), Parse::kOk);
  EXPECT_EQ(out.frame_number, 77);
  ASSERT_EQ(out.rigid_body_count, 2u);
  const RigidBody* hand = out.find(1);
  ASSERT_NE(hand, nullptr);
  EXPECT_FLOAT_EQ(hand->y, 0.2f);
  EXPECT_FLOAT_EQ(hand->qz, 0.7071068f);
  EXPECT_FLOAT_EQ(hand->qw, 0.7071068f);
  EXPECT_FLOAT_EQ(hand->mean_error, 0.0004f);
  EXPECT_TRUE(hand->tracking_valid);
  EXPECT_FALSE(out.find(3)->tracking_valid);
  EXPECT_EQ(out.find(2), nullptr);
  // The emulator's own frames parse the same way.
  std::uint8_t buf[4096];
  const std::size_t n = build_frame(out, v, 2.0, buf, sizeof buf);
  Frame again;
  ASSERT_EQ(parse_frame(buf, n, v, again), Parse::kOk);
  EXPECT_EQ(again.rigid_body_count, 2u);
  EXPECT_FLOAT_EQ(again.find(3)->z, 3.0f);
}

INSTANTIATE_TEST_SUITE_P(V, NatNetVersions, ::testing::Values(std::pair{3, 1}, std::pair{4, 0}, std::pair{4, 1}));

TEST(NatNet, ThreeAndFourOneFramesAreNotInterchangeable) {
  Frame out;
  const auto f41 = frame(4, 1, kBodies);
  EXPECT_NE(parse_frame(f41.data(), f41.size(), {3, 1}, out), Parse::kOk);
  const auto f31 = frame(3, 1, kBodies);
  EXPECT_NE(parse_frame(f31.data(), f31.size(), {4, 1}, out), Parse::kOk);
}

TEST(NatNet, RefusesMalformedFramesWithTheirCause) {
  const Version v{4, 1};
  Frame out;
  auto f = frame(4, 1, kBodies);
  EXPECT_EQ(parse_frame(f.data(), 3, v, out), Parse::kTruncated);
  EXPECT_EQ(parse_frame(f.data(), f.size() - 1, v, out), Parse::kByteCountMismatch);
  auto wrong = f;
  wrong[0] = 8;
  EXPECT_EQ(parse_frame(wrong.data(), wrong.size(), v, out), Parse::kNotAFrame);
  // A rigid-body count far beyond the datagram.
  const std::size_t rb_count = 4 + 4 + 4 + 4 + (5 + 4 + 24) + 4 + 4 + 12;
  auto lying = f;
  const std::int32_t huge = 1 << 30;
  std::memcpy(lying.data() + rb_count, &huge, 4);
  EXPECT_EQ(parse_frame(lying.data(), lying.size(), v, out), Parse::kBadCount);
  auto negative = f;
  const std::int32_t minus = -1;
  std::memcpy(negative.data() + rb_count, &minus, 4);
  EXPECT_EQ(parse_frame(negative.data(), negative.size(), v, out), Parse::kBadCount);
  auto size = f;
  const std::int32_t wrong_size = 38 * 2 + 1;
  std::memcpy(size.data() + rb_count + 4, &wrong_size, 4);
  EXPECT_EQ(parse_frame(size.data(), size.size(), v, out), Parse::kSectionSizeMismatch);
  auto nan = f;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + rb_count + 8 + 4, &q, 4);  // the first body's x
  EXPECT_EQ(parse_frame(nan.data(), nan.size(), v, out), Parse::kNotFinite);
  EXPECT_EQ(parse_frame(f.data(), f.size(), {2, 9}, out), Parse::kUnsupportedVersion);
}

TEST(NatNet, ConnectAndServerInfoHaveTheDocumentedLayout) {
  std::uint8_t buf[512];
  const std::size_t c = build_connect({4, 1}, buf, sizeof buf);
  ASSERT_EQ(c, 4u + 256 + 4 + 4);
  EXPECT_EQ(buf[0] | buf[1] << 8, 0);
  EXPECT_EQ(buf[2] | buf[3] << 8, 264);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf + 4)), "Duet");
  EXPECT_EQ(buf[4 + 260], 4);
  EXPECT_EQ(buf[4 + 261], 1);
  const std::size_t s = build_server_info({3, 1}, 1511, false, buf, sizeof buf);
  ASSERT_EQ(s, 4u + 256 + 4 + 4 + 8 + 2 + 1 + 4);
  EXPECT_EQ(buf[0], 1);
  EXPECT_EQ(buf[4 + 260], 3);
  EXPECT_EQ(buf[4 + 272] | buf[4 + 273] << 8, 1511);
  Version v;
  std::uint16_t port = 0;
  ASSERT_TRUE(parse_server_info(buf, s, v, port));
  EXPECT_EQ(v.major, 3);
  EXPECT_EQ(v.minor, 1);
  EXPECT_EQ(port, 1511);
  EXPECT_FALSE(parse_server_info(buf, s - 1, v, port));
}

TEST(NatNet, HundredThousandRandomDatagramsNeverCrashOrPassNonFinite) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 700);
  const auto good = frame(4, 1, kBodies);
  std::uniform_int_distribution<std::size_t> pos(0, good.size() - 1);
  int ok = 0;
  for (int i = 0; i < 100000; ++i) {
    std::vector<std::uint8_t> d;
    if (i % 2) {
      d.resize(static_cast<std::size_t>(size(rng)));
      for (auto& x : d) x = static_cast<std::uint8_t>(byte(rng));
      if (d.size() >= 4) d[0] = 7, d[1] = 0, d[2] = static_cast<std::uint8_t>((d.size() - 4) & 0xff), d[3] = static_cast<std::uint8_t>((d.size() - 4) >> 8);
    } else {
      d = good;
      for (int k = 0; k < 1 + i % 4; ++k) d[pos(rng)] = static_cast<std::uint8_t>(byte(rng));
    }
    Frame f;
    for (const Version v : {Version{3, 1}, Version{4, 1}})
      if (parse_frame(d.data(), d.size(), v, f) == Parse::kOk) {
        ++ok;
        ASSERT_LE(f.rigid_body_count, kMaxRigidBodies);
        for (std::size_t b = 0; b < f.rigid_body_count; ++b) ASSERT_TRUE(std::isfinite(f.rigid_bodies[b].qw));
      }
  }
  EXPECT_GT(ok, 100);
}

}  // namespace
