// SPDX-License-Identifier: Apache-2.0
// The `kobuki` base driver against a Kobuki played by the test on a pseudo-terminal: feedback frames written out
// byte by byte from the protocol specification, the driver's Base Control answers checked byte by byte; odometry
// over an encoder wrap; bumper, wheel drop and cliff faults; bad checksums refused and counted; the driver's own
// command timeout; unplugging.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drivers/kobuki/kobuki_base_driver.hpp"
#include "duet/dev/serial_port.hpp"
#include "duet/testing/eventually.hpp"

namespace {

using duet::rt::MonoTime;

using duet::components::KobukiBaseDriver;
using duet::testing::eventually;

std::vector<std::uint8_t> feedback(std::uint16_t ts, std::uint16_t left, std::uint16_t right, std::uint8_t bumper = 0,
                                   std::uint8_t drop = 0, std::uint8_t cliff = 0, bool good = true) {
  std::vector<std::uint8_t> f = {0xAA, 0x55, 17, 0x01, 0x0F, static_cast<std::uint8_t>(ts), static_cast<std::uint8_t>(ts >> 8),
                                 bumper, drop, cliff, static_cast<std::uint8_t>(left), static_cast<std::uint8_t>(left >> 8),
                                 static_cast<std::uint8_t>(right), static_cast<std::uint8_t>(right >> 8), 0, 0, 0, 0, 160, 0};
  std::uint8_t x = 0;
  for (std::size_t i = 2; i < f.size(); ++i) x ^= f[i];
  f.push_back(good ? x : static_cast<std::uint8_t>(x ^ 0xff));
  return f;
}

struct Kobuki : ::testing::Test {
  std::unique_ptr<duet::dev::PseudoTerminal> pty = std::make_unique<duet::dev::PseudoTerminal>();
  std::unique_ptr<KobukiBaseDriver> driver;
  std::vector<std::uint8_t> received;
  std::uint16_t ts = 0;
  Eigen::Vector3d pose;
  duet::VectorXq rates = duet::VectorXq::Zero(2);

  void SetUp() override {
    duet::config::KobukiSettings s;
    s.set_device(pty->slave_path());
    driver = std::make_unique<KobukiBaseDriver>(s, Eigen::Vector3d(1.0, 2.0, 0.0), "test");
  }
  /// Sends a feedback frame and returns the next Base Control frame the driver answers with.
  std::vector<std::uint8_t> exchange(const std::vector<std::uint8_t>& f, double timeout_s = 5) {
    pty->write(f.data(), f.size());
    std::vector<std::uint8_t> frame;
    eventually([&] {
      std::uint8_t buf[256];
      const long n = pty->read(buf, sizeof buf, 5);
      if (n > 0) received.insert(received.end(), buf, buf + n);
      if (received.size() >= 10) {
        frame.assign(received.begin(), received.begin() + 10);
        received.erase(received.begin(), received.begin() + 10);
        return true;
      }
      return false;
    }, timeout_s);
    return frame;
  }
  void wait_open() {  // the driver's thread opens the device; the first answered frame proves it
    // A frame written before the driver opened the device is flushed by it: try again until one is answered.
    ASSERT_TRUE(eventually([&] { return exchange(feedback(ts += 20, 0, 0), 0.2).size() == 10; }, 10));
  }
};

TEST_F(Kobuki, AnswersEachFeedbackFrameWithTheBaseControlBytesOfTheComponentsWheelRates) {
  wait_open();
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  // Both wheels at 0.2 m / 0.035 m = 5.714 rad/s: 200 mm/s straight.
  rates << 0.2 / 0.035, 0.2 / 0.035;
  driver->write(MonoTime(0), rates);
  EXPECT_EQ(exchange(feedback(ts += 20, 0, 0)),
            (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0xC8, 0x00, 0x00, 0x00, 0xCB}));
  // Turning in place at 1 rad/s: ω_r = -ω_l = w · 0.115 / 0.035 → radius 1, speed 115 mm/s.
  rates << 0.115 / 0.035, -0.115 / 0.035;
  driver->write(MonoTime(0), rates);
  EXPECT_EQ(exchange(feedback(ts += 20, 0, 0)),
            (std::vector<std::uint8_t>{0xAA, 0x55, 0x06, 0x01, 0x04, 0x73, 0x00, 0x01, 0x00, 0x71}));
  driver->deactivate(MonoTime(0));
  EXPECT_EQ(exchange(feedback(ts += 20, 0, 0))[5], 0) << "deactivated: speed 0";
}

TEST_F(Kobuki, TheDriversOwnCommandTimeoutStopsTheBase) {
  wait_open();
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  rates << 5.0, 5.0;
  driver->write(MonoTime(0), rates);
  EXPECT_NE(exchange(feedback(ts += 20, 0, 0))[5], 0);
  // No write for longer than the 0.1 s default: the next answers stop the base.
  ASSERT_TRUE(eventually([&] { return exchange(feedback(ts += 20, 0, 0))[5] == 0; }, 5));
}

TEST_F(Kobuki, OdometryFollowsTheEncodersAcrossTheWrap) {
  wait_open();
  exchange(feedback(ts += 20, 65530, 65530));
  ASSERT_TRUE(driver->read(MonoTime(0), pose, rates).is_ok());
  const double x0 = pose[0];
  exchange(feedback(ts += 20, 10, 10));  // +16 ticks each, over 65535
  driver->read(MonoTime(0), pose, rates);
  const double metres = 16 * 2 * M_PI * 0.035 / 2578.33;
  EXPECT_NEAR(pose[0] - x0, metres, 1e-9);
  EXPECT_NEAR(pose[1], 2.0, 1e-12);
  EXPECT_NEAR(rates[0], 16 * 2 * M_PI / 2578.33 / 0.020, 1e-6) << "rad/s over the 20 ms between the frames";
  // One wheel only: the heading turns by Δ / wheelbase.
  exchange(feedback(ts += 20, 10, 26));
  driver->read(MonoTime(0), pose, rates);
  EXPECT_NEAR(pose[2], metres / 0.23, 1e-9);
}

TEST_F(Kobuki, BumperWheelDropAndCliffAreFaultsThatClearWhenTheConditionEnds) {
  wait_open();
  for (const auto& [frame, word] : std::vector<std::pair<std::vector<std::uint8_t>, std::string>>{
           {feedback(ts += 20, 0, 0, 0x02), "bumper"}, {feedback(ts += 20, 0, 0, 0, 0x01), "wheel drop"},
           {feedback(ts += 20, 0, 0, 0, 0, 0x04), "cliff"}}) {
    exchange(frame);
    const duet::rt::DriverStatus st = driver->read(MonoTime(0), pose, rates);
    EXPECT_TRUE(st.is_fault()) << word;
    EXPECT_NE(std::string(st.reason).find(word), std::string::npos) << st.reason;
    EXPECT_TRUE(driver->activate(MonoTime(0)).is_fault()) << "no activation while the condition lasts";
  }
  exchange(feedback(ts += 20, 0, 0));
  EXPECT_TRUE(driver->activate(MonoTime(0)).is_ok());
}

TEST_F(Kobuki, BadChecksumsAreRefusedCountedAndMoveNothing) {
  wait_open();
  exchange(feedback(ts += 20, 100, 100));
  driver->read(MonoTime(0), pose, rates);
  const double x = pose[0];
  const auto bad = feedback(ts += 20, 5000, 5000, 0, 0, 0, false);
  pty->write(bad.data(), bad.size());
  exchange(feedback(ts += 20, 100, 100));  // answered: the bad one before it was skipped
  driver->read(MonoTime(0), pose, rates);
  EXPECT_DOUBLE_EQ(pose[0], x);
  EXPECT_EQ(driver->device_rejected(), 1u);
}

TEST_F(Kobuki, SilenceAndUnpluggingAreFaults) {
  wait_open();
  ASSERT_TRUE(driver->activate(MonoTime(0)).is_ok());
  ASSERT_TRUE(eventually([&] { return driver->read(MonoTime(0), pose, rates).is_fault(); }, 5));
  EXPECT_NE(std::string(driver->read(MonoTime(0), pose, rates).reason).find("no feedback"), std::string::npos);
  pty.reset();  // unplugged
  ASSERT_TRUE(eventually([&] {
    const duet::rt::DriverStatus st = driver->read(MonoTime(0), pose, rates);
    return std::string(st.reason).find("gone") != std::string::npos || std::string(st.reason).find("cannot open") != std::string::npos;
  }, 5));
}

}  // namespace
