// SPDX-License-Identifier: Apache-2.0
// The `fri` arm driver against a KRC played by the test: measurements built by offset from the documented FRI 1.0
// layout (duet/testing/fri_layout.hpp), answers checked byte by byte — reflSeqCount, size, id, jntPos mirrored in
// monitor mode and integrated in command mode, the command-mode request only at quality ≥ OK while active;
// duplicated, reordered and malformed datagrams never answered and counted; silence, drive power and quality
// reported through the driver contract.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/fri/fri_arm_driver.hpp"
#include "duet/dev/udp_socket.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/testing/eventually.hpp"
#include "duet/testing/fri_layout.hpp"
#include "duet/testing/paths.hpp"

namespace {

using duet::rt::MonoTime;

using namespace duet::test::fri_layout;
using duet::components::FriArmDriver;
using duet::dev::Endpoint;
using duet::dev::UdpSocket;

const float kQ[7] = {0.1f, -0.2f, 0.3f, -0.4f, 0.5f, -0.6f, 0.7f};
const float kOffset[7] = {0.01f, 0.0f, -0.01f, 0.0f, 0.02f, 0.0f, 0.0f};
constexpr std::uint16_t kMon = 1, kCmd = 2;
constexpr std::uint16_t kBad = 1, kOk = 2, kPerfect = 3, kUnacceptable = 0;

struct Krc : ::testing::Test {
  duet::kin::SerialChain chain = duet::kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  std::unique_ptr<FriArmDriver> driver;
  UdpSocket krc{Endpoint::parse("127.0.0.1", 0, "krc")};
  Endpoint to;
  duet::VectorXq q = duet::VectorXq::Zero(7), qdot = duet::VectorXq::Zero(7);

  void SetUp() override {
    duet::config::FriSettings s;
    s.set_port(0);  // any free port: tests run concurrently
    s.set_bind("127.0.0.1");
    s.set_timeout_s(0.05);
    driver = std::make_unique<FriArmDriver>(s, 1000.0);
    driver->configure(chain, duet::VectorXq::Zero(7));
    to = Endpoint::parse("127.0.0.1", driver->port(), "driver");
  }
  /// Sends a datagram; returns the answer (empty when none came within `timeout_ms`).
  Bytes exchange(const Bytes& m, int timeout_ms = 2000) {
    EXPECT_TRUE(krc.send(m.b.data(), m.b.size(), to));
    return receive(timeout_ms);
  }
  Bytes receive(int timeout_ms = 2000) {
    Bytes a(2048);
    const long n = krc.receive(a.b.data(), a.b.size(), timeout_ms);
    a.b.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return a;
  }
};

TEST_F(Krc, MonitorModeAnswersEveryMeasurementMirroringCmdJntPosPlusOffset) {
  const Bytes a = exchange(measurement(100, kMon, kPerfect, 0.001f, kQ, kOffset));
  ASSERT_EQ(a.b.size(), 376u);
  EXPECT_EQ(a.get_u16(kDatagramId), 0x1005);
  EXPECT_EQ(a.get_u16(kPacketSize), 376);
  EXPECT_EQ(a.get_u16(kReflSeq), 100);
  EXPECT_EQ(a.get_u32(kCmdFlags), 0x0001u);  // joint position
  for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(a.get_f32(kJntPos + 4 * i), kQ[i] + kOffset[i]) << i;
  EXPECT_EQ(a.get_u16(kCmdBoolData) & 1, 0) << "not active: no command-mode request";
  const Bytes b = exchange(measurement(101, kMon, kPerfect, 0.001f, kQ, kOffset));
  EXPECT_EQ(b.get_u16(kReflSeq), 101);
  EXPECT_EQ(b.get_u16(kSendSeq), static_cast<std::uint16_t>(a.get_u16(kSendSeq) + 1)) << "the remote's own counter";
  EXPECT_FALSE(driver->read(MonoTime(0), q, qdot).is_fault());  // (degraded: this KRC sends slower than its sample time)
  EXPECT_NEAR(q[0], kQ[0] + kOffset[0], 1e-6);  // msrJntPos
}

TEST_F(Krc, CommandModeIsRequestedOnlyWhileActiveAndAtQualityOkOrBetter) {
  ASSERT_EQ(exchange(measurement(1, kMon, kPerfect, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 0);
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  EXPECT_EQ(exchange(measurement(2, kMon, kPerfect, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 1);
  EXPECT_EQ(exchange(measurement(3, kMon, kOk, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 1);
  EXPECT_EQ(exchange(measurement(4, kMon, kBad, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 0);
  EXPECT_EQ(exchange(measurement(5, kMon, kUnacceptable, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 0);
  Bytes off = measurement(6, kMon, kPerfect, 0.001f, kQ);
  off.u16(kPower, 0);
  EXPECT_EQ(exchange(off).get_u16(kCmdBoolData) & 1, 0) << "drives off";
  EXPECT_EQ(exchange(measurement(7, kMon, kPerfect, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 1);
  driver->deactivate({});
  EXPECT_EQ(exchange(measurement(8, kMon, kPerfect, 0.001f, kQ)).get_u16(kCmdBoolData) & 1, 0);
}

TEST_F(Krc, CommandModeIntegratesTheComponentsRatesFromTheMirroredPosition) {
  exchange(measurement(1, kMon, kPerfect, 0.002f, kQ, kOffset));
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  duet::VectorXq rate = duet::VectorXq::Zero(7);
  rate[0] = 0.5;
  rate[6] = -0.25;
  ASSERT_TRUE(driver->write(MonoTime(0), rate).is_ok());
  for (std::uint16_t k = 1; k <= 10; ++k) {
    const Bytes a = exchange(measurement(static_cast<std::uint16_t>(1 + k), kCmd, kPerfect, 0.002f, kQ, kOffset));
    ASSERT_EQ(a.get_u16(kReflSeq), 1 + k);
    EXPECT_NEAR(a.get_f32(kJntPos), kQ[0] + kOffset[0] + 0.5 * 0.002 * k, 2e-6) << k;
    EXPECT_NEAR(a.get_f32(kJntPos + 24), kQ[6] + kOffset[6] - 0.25 * 0.002 * k, 2e-6) << k;
    EXPECT_FLOAT_EQ(a.get_f32(kJntPos + 4), kQ[1] + kOffset[1]);
  }
  // The target never leaves the joint limits, however long the rate is held.
  rate[0] = 1e6;
  driver->write(MonoTime(0), rate);
  const Bytes a = exchange(measurement(12, kCmd, kPerfect, 0.002f, kQ, kOffset));
  EXPECT_LE(a.get_f32(kJntPos), chain.upper_limits()[0] + 1e-6);
  // NaN from above is never integrated.
  rate[0] = std::numeric_limits<double>::quiet_NaN();
  driver->write(MonoTime(0), rate);
  const float before = a.get_f32(kJntPos);
  EXPECT_FLOAT_EQ(exchange(measurement(13, kCmd, kPerfect, 0.002f, kQ, kOffset)).get_f32(kJntPos), before);
}

TEST_F(Krc, DuplicatedReorderedAndMalformedDatagramsAreNeverAnsweredAndAreCounted) {
  ASSERT_EQ(exchange(measurement(50, kMon, kPerfect, 0.001f, kQ)).get_u16(kReflSeq), 50);
  // Each refused datagram is followed by a good one: the first answer that comes back must be the good one's.
  Bytes wrong_id = measurement(51, kMon, kPerfect, 0.001f, kQ);
  wrong_id.u16(kDatagramId, 0x1005);
  Bytes wrong_size_field = measurement(51, kMon, kPerfect, 0.001f, kQ);
  wrong_size_field.u16(kPacketSize, 915);
  Bytes nan = measurement(51, kMon, kPerfect, 0.001f, kQ);
  nan.f32(kMsrJntPos + 8, std::numeric_limits<float>::quiet_NaN());
  Bytes truncated = measurement(51, kMon, kPerfect, 0.001f, kQ);
  truncated.b.resize(600);
  Bytes bad_state = measurement(51, 7, kPerfect, 0.001f, kQ);
  const Bytes duplicate = measurement(50, kMon, kPerfect, 0.001f, kQ);
  const Bytes older = measurement(49, kMon, kPerfect, 0.001f, kQ);
  std::uint16_t seq = 51;
  for (const Bytes* bad : std::vector<const Bytes*>{&wrong_id, &wrong_size_field, &nan, &truncated, &bad_state, &duplicate, &older}) {
    ASSERT_TRUE(krc.send(bad->b.data(), bad->b.size(), to));
    const Bytes a = exchange(measurement(seq, kMon, kPerfect, 0.001f, kQ));
    EXPECT_EQ(a.get_u16(kReflSeq), seq) << "a refused datagram was answered";
    ++seq;
    // Later duplicates/older ones are relative to the newest seq.
  }
  const FriArmDriver::Counters c = driver->counters();
  EXPECT_EQ(c.refused[static_cast<int>(duet::dev::fri::Parse::kWrongId)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(duet::dev::fri::Parse::kSizeFieldMismatch)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(duet::dev::fri::Parse::kNotFinite)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(duet::dev::fri::Parse::kWrongSize)], 1u);
  EXPECT_EQ(c.refused[static_cast<int>(duet::dev::fri::Parse::kBadEnum)], 1u);
  EXPECT_EQ(c.out_of_order, 2u);
  EXPECT_EQ(driver->device_rejected(), 7u);
  EXPECT_EQ(c.answered, 8u);
}

TEST_F(Krc, StatusFollowsSilencePowerAndQuality) {
  using Level = duet::rt::DriverStatus::Level;
  duet::rt::DriverStatus st = driver->activate(MonoTime(0));
  ASSERT_TRUE(st.is_fault());
  EXPECT_NE(std::string(st.reason).find("no FRI measurement received"), std::string::npos) << st.reason;
  exchange(measurement(1, kMon, kPerfect, 0.001f, kQ));
  EXPECT_TRUE(driver->activate(MonoTime(0)).is_ok());
  // Silence: the 50 ms timeout of this test passes without a measurement.
  ASSERT_TRUE(duet::testing::eventually([&] { return driver->read(MonoTime(0), q, qdot).is_fault(); }, 5));
  st = driver->read(MonoTime(0), q, qdot);
  EXPECT_NE(std::string(st.reason).find("no FRI measurement for"), std::string::npos) << st.reason;
  Bytes off = measurement(2, kMon, kPerfect, 0.001f, kQ);
  off.u16(kPower, 0);
  exchange(off);
  st = driver->read(MonoTime(0), q, qdot);
  EXPECT_TRUE(st.is_fault());
  EXPECT_NE(std::string(st.reason).find("drives off"), std::string::npos) << st.reason;
  exchange(measurement(3, kMon, kUnacceptable, 0.001f, kQ));
  EXPECT_TRUE(driver->read(MonoTime(0), q, qdot).is_fault());
  exchange(measurement(4, kCmd, kBad, 0.001f, kQ));
  EXPECT_EQ(driver->read(MonoTime(0), q, qdot).level, Level::kDegraded);
  exchange(measurement(5, kCmd, kPerfect, 0.001f, kQ));
  EXPECT_EQ(driver->read(MonoTime(0), q, qdot).level, Level::kOk);
  exchange(measurement(6, kMon, kPerfect, 0.001f, kQ));
  st = driver->read(MonoTime(0), q, qdot);
  EXPECT_EQ(st.level, Level::kDegraded) << "active but in monitor mode";
  EXPECT_NE(std::string(st.reason).find("monitor mode"), std::string::npos) << st.reason;
}

}  // namespace

namespace {
TEST_F(Krc, AfterASilenceARestartedKrcsSequenceCounterIsTaken) {
  ASSERT_EQ(exchange(measurement(500, kMon, kPerfect, 0.001f, kQ)).get_u16(kReflSeq), 500);
  ASSERT_TRUE(duet::testing::eventually([&] { return driver->read(MonoTime(0), q, qdot).is_fault(); }, 5));  // 50 ms of silence
  EXPECT_EQ(exchange(measurement(1, kMon, kPerfect, 0.001f, kQ)).get_u16(kReflSeq), 1) << "the restarted KRC is answered";
  EXPECT_FALSE(driver->read(MonoTime(0), q, qdot).is_fault());
}
}  // namespace

// A forger on another port (the hostile pass: three forged monitor-mode measurements commanding joint 1 = 1.2 rad
// moved the emulated robot there): once the driver has locked onto the KRC, the forger is never answered, what it
// sent never reaches the target nor the published state, and health names it.
namespace {
TEST_F(Krc, AnotherSendersMeasurementsAreDroppedUnreadCountedAndReported) {
  ASSERT_EQ(exchange(measurement(10, kMon, kPerfect, 0.001f, kQ)).get_u16(kReflSeq), 10);
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  UdpSocket forger{Endpoint::parse("127.0.0.1", 0, "forger")};
  float forged_q[7];
  std::copy(std::begin(kQ), std::end(kQ), forged_q);
  forged_q[0] = 1.2f;
  for (std::uint16_t k = 0; k < 3; ++k) {
    const Bytes f = measurement(static_cast<std::uint16_t>(20 + k), kMon, kPerfect, 0.001f, forged_q);
    ASSERT_TRUE(forger.send(f.b.data(), f.b.size(), to));
  }
  ASSERT_TRUE(duet::testing::eventually([&] { return driver->counters().foreign == 3; }, 5)) << driver->counters().foreign;
  Bytes none(2048);
  EXPECT_LE(forger.receive(none.b.data(), none.b.size(), 0), 0) << "the forger was answered";
  // The KRC's next measurement is answered with its own position, not the forger's.
  const Bytes a = exchange(measurement(11, kMon, kPerfect, 0.001f, kQ));
  ASSERT_EQ(a.get_u16(kReflSeq), 11);
  EXPECT_FLOAT_EQ(a.get_f32(kJntPos), kQ[0]);
  const duet::rt::DriverStatus st = driver->read(MonoTime(0), q, qdot);
  EXPECT_NEAR(q[0], kQ[0], 1e-6);
  EXPECT_EQ(st.level, duet::rt::DriverStatus::Level::kDegraded);
  EXPECT_NE(std::string(st.reason).find("from another sender"), std::string::npos) << st.reason;
  EXPECT_EQ(driver->device_rejected(), 3u) << "health's count of refused datagrams includes the foreign ones";
}

// With fri.krc given, a sender that is not the KRC is dropped even when it comes first.
TEST(KrcAddress, OnlyTheConfiguredKrcIsHeardEvenWhenAForgerComesFirst) {
  const duet::kin::SerialChain chain = duet::kin::load_robot(duet::testing::source_path("config/robots/kuka_lwr4.yaml"));
  UdpSocket krc{Endpoint::parse("127.0.0.1", 0, "krc")}, forger{Endpoint::parse("127.0.0.1", 0, "forger")};
  duet::config::FriSettings s;
  s.set_port(0);
  s.set_krc(krc.local().to_string());
  s.set_timeout_s(0.05);
  FriArmDriver driver(s, 1000.0);
  driver.configure(chain, duet::VectorXq::Zero(7));
  const Endpoint to = Endpoint::parse("127.0.0.1", driver.port(), "driver");
  const Bytes f = measurement(1, kMon, kPerfect, 0.001f, kQ);
  ASSERT_TRUE(forger.send(f.b.data(), f.b.size(), to));
  ASSERT_TRUE(duet::testing::eventually([&] { return driver.counters().foreign == 1; }, 5));
  ASSERT_TRUE(krc.send(f.b.data(), f.b.size(), to));
  Bytes a(2048);
  EXPECT_EQ(krc.receive(a.b.data(), a.b.size(), 2000), 376);
  EXPECT_EQ(driver.counters().answered, 1u);
  EXPECT_THROW(
      {
        duet::config::FriSettings bad;
        bad.set_krc("robot.local");
        FriArmDriver d(bad, 1000.0);
      },
      duet::ConfigError);
}

// Joint values outside the model's limits (forged 3.4e38 rad were published as the arm's state): never taken nor
// answered, a fault naming the joint; a mirrored position just past a limit is commanded at the limit.
TEST_F(Krc, AMeasurementOutsideTheJointLimitsIsAFaultNeverPublishedAndTheMirrorIsClamped) {
  ASSERT_EQ(exchange(measurement(1, kMon, kPerfect, 0.001f, kQ)).get_u16(kReflSeq), 1);
  Bytes absurd = measurement(2, kMon, kPerfect, 0.001f, kQ);
  absurd.f32(kMsrJntPos + 4, 3.4e38f);
  EXPECT_TRUE(exchange(absurd, 300).b.empty()) << "an out-of-limit measurement was answered";
  EXPECT_EQ(driver->counters().out_of_limits, 1u);
  const duet::rt::DriverStatus st = driver->read(MonoTime(0), q, qdot);
  EXPECT_TRUE(st.is_fault());
  EXPECT_NE(std::string(st.reason).find("joint 2"), std::string::npos) << st.reason;
  EXPECT_NEAR(q[1], kQ[1], 1e-6) << "the absurd value was published";
  // The mirror: cmdJntPos 0.01 rad past the upper limit of joint 1 (inside the margin) is answered at the limit.
  float edge[7];
  std::copy(std::begin(kQ), std::end(kQ), edge);
  edge[0] = static_cast<float>(chain.upper_limits()[0] + 0.01);
  const Bytes a = exchange(measurement(3, kMon, kPerfect, 0.001f, edge));
  ASSERT_EQ(a.get_u16(kReflSeq), 3);
  EXPECT_LE(a.get_f32(kJntPos), static_cast<float>(chain.upper_limits()[0]));
}
}  // namespace
