// SPDX-License-Identifier: Apache-2.0
// The `natnet` human driver against a Motive server played by the test: the driver's NAT_CONNECT checked byte by
// byte, a NAT_SERVERINFO written out in the test switching it to NatNet 3.1, frames written out from the packet
// description: the hand taken from the tracker frame M to the robot's frame through x_T^M, each frame published
// once, an untracked hand publishing nothing (degraded), silence a fault, junk counted; and the multicast stream.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "drivers/natnet_human_driver.hpp"
#include "duet/dev/udp_socket.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/testing/eventually.hpp"

namespace {

using duet::dev::Endpoint;
using duet::dev::UdpSocket;
using duet::testing::eventually;

// One cycle's read on the process's clock: whether a new frame was published.
bool take_frame(duet::components::HumanDriver& d, duet::mw::HumanState& st) {
  bool fresh = false;
  d.read(duet::rt::mono_now(), st, fresh);
  return fresh;
}
// The driver's status now: a read whose sample is dropped (call it where no new frame is pending).
duet::rt::DriverStatus status_of(duet::components::HumanDriver& d) {
  duet::mw::HumanState scratch;
  bool fresh = false;
  return d.read(duet::rt::mono_now(), scratch, fresh);
}

struct Out {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(T v) {
    std::uint8_t x[sizeof(T)];
    std::memcpy(x, &v, sizeof(T));
    b.insert(b.end(), x, x + sizeof(T));
  }
  void finish() {
    const auto n = static_cast<std::uint16_t>(b.size() - 4);
    std::memcpy(b.data() + 2, &n, 2);
  }
};

/// A NatNet 3.1 frame (counts without byte sizes): no marker sets, no legacy markers, the hand body (id 1).
std::vector<std::uint8_t> frame31(std::int32_t number, float x, float y, float z, bool valid, float qw = 1) {
  Out o;
  o.put<std::uint16_t>(7), o.put<std::uint16_t>(0), o.put<std::int32_t>(number);
  o.put<std::int32_t>(0), o.put<std::int32_t>(0);  // marker sets, legacy markers
  o.put<std::int32_t>(1);
  o.put<std::int32_t>(1), o.put<float>(x), o.put<float>(y), o.put<float>(z);
  o.put<float>(0), o.put<float>(0), o.put<float>(0), o.put<float>(qw);  // qx qy qz qw
  o.put<float>(0.0002f), o.put<std::int16_t>(valid ? 1 : 0);
  for (int i = 0; i < 4; ++i) o.put<std::int32_t>(0);  // skeletons, labeled markers, force plates, devices
  o.put<std::uint32_t>(0), o.put<std::uint32_t>(0), o.put<double>(0.5), o.put<std::uint64_t>(0), o.put<std::uint64_t>(0),
      o.put<std::uint64_t>(0), o.put<std::int16_t>(0), o.put<std::int32_t>(0);
  o.finish();
  return o.b;
}

// The driver on the NatNet 3.1 multicast stream of a loopback "Motive", hand = rigid body 1.
duet::config::NatNetSettings multicast_settings(std::uint16_t data_port) {
  duet::config::NatNetSettings s;
  s.set_multicast(true);
  s.set_local_address("127.0.0.1");
  s.set_data_port(data_port);
  s.add_version(3), s.add_version(1);
  s.set_hand_id(1);
  return s;
}

std::uint16_t free_port() {
  UdpSocket s(Endpoint::parse("127.0.0.1", 0, "probe"));
  return s.local().port();
}

TEST(NatNetDriver, UnicastConnectsAdoptsTheServersVersionAndPublishesEachTrackedFrameOnceInTheRobotFrame) {
  UdpSocket motive(Endpoint::parse("127.0.0.1", 0, "motive"));
  const std::uint16_t data_port = free_port();
  duet::config::NatNetSettings s;
  s.set_server("127.0.0.1");
  s.set_local_address("127.0.0.1");
  s.set_command_port(motive.local().port());
  s.set_data_port(data_port);
  s.set_hand_id(1);
  s.set_timeout_s(0.1);
  // The robot's frame sits 1 m along x of the tracker frame: x_T^M = translation (1, 0, 0).
  for (double v : {1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0}) s.add_tracker_pose(v);
  auto driver = duet::components::make_natnet_driver(s, "test", 100);

  // The NAT_CONNECT: id 0, 264 bytes of sSender — name "Duet", then app and NatNet versions (4.1 requested).
  std::uint8_t buf[2048];
  Endpoint client;
  long n = 0;
  ASSERT_TRUE(eventually([&] { return (n = motive.receive(buf, sizeof buf, 50, &client)) > 0; }, 10));
  ASSERT_EQ(n, 268);
  EXPECT_EQ(buf[0] | buf[1] << 8, 0);
  EXPECT_EQ(buf[2] | buf[3] << 8, 264);
  EXPECT_STREQ(reinterpret_cast<char*>(buf + 4), "Duet");
  EXPECT_EQ(buf[4 + 260], 4);
  EXPECT_EQ(buf[4 + 261], 1);
  // NAT_SERVERINFO saying NatNet 3.1: name[256], version[4], NatNet version[4], clock u64, data port u16, multicast
  // u8, group[4].
  Out info;
  info.put<std::uint16_t>(1), info.put<std::uint16_t>(0);
  for (int i = 0; i < 256; ++i) info.put<std::uint8_t>(static_cast<std::uint8_t>(i < 6 ? "Motive"[i] : 0));
  for (const int v : {3, 1, 0, 0, 3, 1, 0, 0}) info.put<std::uint8_t>(static_cast<std::uint8_t>(v));
  info.put<std::uint64_t>(1000000), info.put<std::uint16_t>(data_port), info.put<std::uint8_t>(0);
  for (const int v : {239, 255, 42, 99}) info.put<std::uint8_t>(static_cast<std::uint8_t>(v));
  info.finish();
  motive.send(info.b.data(), info.b.size(), client);

  const Endpoint data = Endpoint::parse("127.0.0.1", data_port, "data");
  duet::mw::HumanState st;
  std::int32_t number = 0;
  // Frames in 3.1 layout until one is published (the server info has then been taken).
  ASSERT_TRUE(eventually([&] {
    const auto f = frame31(++number, 2.0f, 0.5f, 1.2f, true);
    motive.send(f.data(), f.size(), data);
    return take_frame(*driver, st);
  }, 10));
  // Frames sent by earlier tries of the loop may still be queued (seen in a clean-clone CI run): take them, then
  // one more frame must be published exactly once.
  for (int i = 0; i < 100 && take_frame(*driver, st);) ++i;
  const auto one = frame31(++number, 2.0f, 0.5f, 1.2f, true);
  motive.send(one.data(), one.size(), data);
  ASSERT_TRUE(eventually([&] { return take_frame(*driver, st); }, 5));
  const Eigen::Vector3d p = duet::dq::translation(st.hand.to_dq()).vec3();
  EXPECT_NEAR(p.x(), 1.0, 1e-6);  // 2.0 in M is 1.0 in T
  EXPECT_NEAR(p.y(), 0.5, 1e-6);
  EXPECT_NEAR(p.z(), 1.2, 1e-6);
  EXPECT_TRUE(status_of(*driver).is_ok()) << status_of(*driver).reason;
  EXPECT_FALSE(take_frame(*driver, st)) << "the same frame is published once";
  // The hand untracked: nothing published, degraded.
  const auto hidden = frame31(++number, 9.0f, 9.0f, 9.0f, false);
  motive.send(hidden.data(), hidden.size(), data);
  ASSERT_TRUE(eventually([&] { return !take_frame(*driver, st) && !status_of(*driver).is_ok(); }, 5));
  EXPECT_NE(std::string(status_of(*driver).reason).find("not tracked"), std::string::npos) << status_of(*driver).reason;
  // Junk and a repeated frame number are refused and counted.
  const std::uint64_t before = driver->device_rejected();
  const std::uint8_t junk[] = {7, 0, 200, 0, 1, 2, 3};
  motive.send(junk, sizeof junk, data);
  const auto again = frame31(number, 2.0f, 0.5f, 1.2f, true);
  motive.send(again.data(), again.size(), data);
  ASSERT_TRUE(eventually([&] { return driver->device_rejected() >= before + 2; }, 5)) << driver->device_rejected();
  // Silence: a fault once the 100 ms timeout passes.
  ASSERT_TRUE(eventually([&] {
    take_frame(*driver, st);
    return status_of(*driver).is_fault();
  }, 5));
  EXPECT_NE(std::string(status_of(*driver).reason).find("no NatNet frame for"), std::string::npos) << status_of(*driver).reason;
}

TEST(NatNetDriver, ReceivesTheMulticastStream) {
  const std::uint16_t data_port = free_port();
  const duet::config::NatNetSettings s = multicast_settings(data_port);
  auto driver = duet::components::make_natnet_driver(s, "test", 100);
  UdpSocket motive(Endpoint::parse("127.0.0.1", 0, "motive"));
  in_addr iface{};
  iface.s_addr = motive.local().addr.sin_addr.s_addr;
  ASSERT_EQ(setsockopt(motive.fd(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface), 0);
  const Endpoint group = Endpoint::parse("239.255.42.99", data_port, "group");
  duet::mw::HumanState st;
  std::int32_t number = 0;
  ASSERT_TRUE(eventually([&] {
    const auto f = frame31(++number, 0.1f, 0.2f, 0.3f, true);
    motive.send(f.data(), f.size(), group);
    return take_frame(*driver, st);
  }, 10));
  EXPECT_NEAR(duet::dq::translation(st.hand.to_dq()).vec3().z(), 0.3, 1e-6);
}

}  // namespace

// The hostile pass: a forged frame from another sender was taken, a zero quaternion published as NaN, a hand at
// 3e38 m as is, and frame numbers from 2e9 blocked the real server's frames until the timeout.
struct MulticastMotive : ::testing::Test {
  std::uint16_t data_port = free_port();
  std::unique_ptr<duet::components::HumanDriver> driver;
  UdpSocket motive{Endpoint::parse("127.0.0.1", 0, "motive")}, forger{Endpoint::parse("127.0.0.1", 0, "forger")};
  Endpoint group = Endpoint::parse("239.255.42.99", data_port, "group");
  duet::mw::HumanState st;
  void SetUp() override {
    duet::config::NatNetSettings s = multicast_settings(data_port);
    s.set_timeout_s(5);
    driver = duet::components::make_natnet_driver(s, "test", 100);
    for (UdpSocket* u : {&motive, &forger}) {
      in_addr iface{};
      iface.s_addr = u->local().addr.sin_addr.s_addr;
      ASSERT_EQ(setsockopt(u->fd(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface), 0);
    }
  }
  void send(UdpSocket& from, const std::vector<std::uint8_t>& f) { ASSERT_TRUE(from.send(f.data(), f.size(), group)); }
  // Sends frames from the server until one with this z is published (the first ones may precede the driver's join,
  // an earlier frame may still be in flight).
  bool published(std::int32_t& number, float z = 0.3f) {
    return eventually([&] {
      send(motive, frame31(++number, 0.1f, 0.2f, z, true));
      return take_frame(*driver, st) && std::abs(duet::dq::translation(st.hand.to_dq()).vec3().z() - z) < 1e-6;
    }, 10);
  }
};

TEST_F(MulticastMotive, ZeroQuaternionsAndAbsurdPositionsAreRefusedStaleCountedAndReported) {
  std::int32_t number = 0;
  ASSERT_TRUE(published(number));
  const std::uint64_t before = driver->device_rejected();
  send(motive, frame31(++number, 0.1f, 0.2f, 0.3f, true, 0.0f));  // qx = qy = qz = qw = 0
  ASSERT_TRUE(eventually([&] { return !take_frame(*driver, st) && driver->device_rejected() == before + 1; }, 5));
  EXPECT_EQ(status_of(*driver).level, duet::rt::DriverStatus::Level::kDegraded);
  EXPECT_NE(std::string(status_of(*driver).reason).find("quaternion norm 0"), std::string::npos) << status_of(*driver).reason;
  send(motive, frame31(++number, 3e38f, 0.2f, 0.3f, true));
  ASSERT_TRUE(eventually([&] { return !take_frame(*driver, st) && driver->device_rejected() == before + 2; }, 5));
  // A good frame is published again, finite.
  ASSERT_TRUE(published(number, 0.4f));
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(std::isfinite(st.hand.to_dq().vec8()[i]));
  EXPECT_NEAR(duet::dq::translation(st.hand.to_dq()).vec3().z(), 0.4, 1e-6);
}

TEST_F(MulticastMotive, AnotherSendersFramesAreDroppedAndAFrameNumberJumpDoesNotLockOutTheServer) {
  std::int32_t number = 0;
  ASSERT_TRUE(published(number));
  send(forger, frame31(2000000000, 9.0f, 9.0f, 9.0f, true));
  ASSERT_TRUE(eventually([&] { return driver->device_rejected() >= 1; }, 5));
  EXPECT_NE(std::string(status_of(*driver).reason).find("another sender"), std::string::npos) << status_of(*driver).reason;
  ASSERT_TRUE(published(number, 0.5f)) << "the server's next frame after the forger's";
  EXPECT_NEAR(duet::dq::translation(st.hand.to_dq()).vec3().z(), 0.5, 1e-6);
  // The server itself jumping ahead and back (a restart without a silence): its frames are still taken.
  send(motive, frame31(2000000000, 0.1f, 0.2f, 0.6f, true));
  ASSERT_TRUE(eventually([&] { return take_frame(*driver, st) && std::abs(duet::dq::translation(st.hand.to_dq()).vec3().z() - 0.6) < 1e-6; }, 5));
  number = 10;
  ASSERT_TRUE(published(number, 0.7f)) << "frames far behind the last were refused until the timeout";
  EXPECT_NEAR(duet::dq::translation(st.hand.to_dq()).vec3().z(), 0.7, 1e-6);
}
