// SPDX-License-Identifier: Apache-2.0
// The world core on the scenes of config/: the generated robot's joints start at the component files' initial_q,
// a static held broom's welds carry its weight (the Wrench the world publishes), a commanded rate is tracked with
// a measured lag, squeezing the broom shows as internal force, and bad scenes and world files are refused naming
// the file and the element or field. The bus: a second world on one name is refused, a dead one's segment replaced,
// a second driver of one subsystem refused.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <malloc.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "duet/error.hpp"
#include "duet/physics/world.hpp"
#include "duet/physics/world_bus.hpp"
#include "duet/physics/world_link.hpp"
#include "duet/testing/paths.hpp"

namespace {

using duet::physics::World;
using duet::testing::source_path;

double norm3(const std::vector<double>& w, int at) { return std::sqrt(w[at] * w[at] + w[at + 1] * w[at + 1] + w[at + 2] * w[at + 2]); }

TEST(World, StartsAtTheComponentFilesInitialConfiguration) {
  World w(source_path("config/worlds/broom.yaml"), "");
  const std::vector<double> ql = w.q(w.subsystem("arm_left"));
  const std::vector<double> expected = {0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27};  // config/components/broom_mujoco/arm_left.yaml
  ASSERT_EQ(ql.size(), expected.size());
  for (std::size_t i = 0; i < ql.size(); ++i) EXPECT_DOUBLE_EQ(ql[i], expected[i]);
}

TEST(World, TheWeldsOfAStaticHeldBroomCarryItsWeight) {
  World w(source_path("config/worlds/broom.yaml"), "");
  std::int64_t t = 0;
  for (int k = 0; k < 2000; ++k) w.step(t += 1000000);
  std::vector<duet::mw::Wrench> out;
  w.wrenches(t, out);
  ASSERT_EQ(out.size(), 1u);
  const auto& b = out[0];
  ASSERT_EQ(b.grasps.size(), 2u);
  ASSERT_EQ(b.internal.size(), 6u);
  const double weight = 0.5 * 9.81;
  std::printf("[ measured ] static broom: net force (%.4f %.4f %.4f) N vs weight %.4f N; internal |f| %.3f N |τ| %.3f N·m\n", b.net[0],
              b.net[1], b.net[2], weight, norm3(b.internal, 0), norm3(b.internal, 3));
  EXPECT_NEAR(b.net[2], weight, 0.01 * weight);
  EXPECT_NEAR(b.net[0], 0.0, 0.01 * weight);
  EXPECT_NEAR(b.net[1], 0.0, 0.01 * weight);
  // Held still, both hands at their grasp: nothing squeezes the broom beyond the weld's compliance.
  EXPECT_LT(norm3(b.internal, 0), weight);
  EXPECT_EQ(w.instabilities(), 0u);
}

TEST(World, ATrackedRateLagsItsSetPointByAMeasuredAmount) {
  World w(source_path("config/worlds/kuka_setpoint.yaml"), "");
  const int arm = w.subsystem("arm");
  ASSERT_GE(arm, 0);
  const double q0 = w.q(arm)[1];
  std::vector<double> rate(7, 0.0);
  rate[1] = 0.3;
  w.command(arm, rate);
  std::int64_t t = 0;
  for (int k = 0; k < 1000; ++k) w.step(t += 1000000);
  const double moved = w.q(arm)[1] - q0;
  const double lag_s = (0.3 * 1.0 - moved) / 0.3;
  // The servo has the commanded rate as velocity feed-forward: it tracks a ramp with (almost) no steady lag, unlike
  // the position-only servo of Mjcf.AServoedLwr4TracksAVelocityCommandWithAMeasuredLag.
  std::printf("[ measured ] LWR 4 joint 2 at 0.3 rad/s for 1 s (world servo: PD + rate feed-forward + gravity comp.): moved %.4f rad "
              "of 0.3, i.e. %.1f ms behind (negative: ahead)\n", moved, 1e3 * lag_s);
  EXPECT_GT(moved, 0.25);
  EXPECT_LT(moved, 0.3 + 1e-3);
  EXPECT_LT(std::abs(lag_s), 0.05);
}

TEST(World, SqueezingTheBroomIsInternalForce) {
  // One hand pulls away along the broom: the broom cannot stretch, so the welds pull against each other.
  World w(source_path("config/worlds/broom.yaml"), "");
  std::int64_t t = 0;
  for (int k = 0; k < 500; ++k) w.step(t += 1000000);
  std::vector<duet::mw::Wrench> before, after;
  w.wrenches(t, before);
  std::vector<double> rate(7, 0.0);
  rate[3] = 0.2;  // the left elbow: the left hand moves relative to the right
  w.command(w.subsystem("arm_left"), rate);
  for (int k = 0; k < 300; ++k) w.step(t += 1000000);
  w.wrenches(t, after);
  std::printf("[ measured ] internal force before %.3f N, after 0.3 s of one elbow at 0.2 rad/s %.1f N\n", norm3(before[0].internal, 0),
              norm3(after[0].internal, 0));
  EXPECT_GT(norm3(after[0].internal, 0), 10 * std::max(norm3(before[0].internal, 0), 0.1));
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/duet_world_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(p) << text;
  return p;
}

std::string world_file(const std::string& scene, const std::string& extra = "") {
  return write("world.yaml", "robot_name: t\nscene: " + scene + "\nplanner: " + source_path("config/planner/kuka_setpoint.yaml") +
                                 "\nsubsystems:\n  - {component: " + source_path("config/components/kuka_mujoco/arm.yaml") + "}\n" + extra);
}

TEST(World, ABadSceneIsRefusedNamingTheFileAndTheElement) {
  const std::string scene = write("bad_scene.xml", "<mujoco>\n  <include file=\"duet_robot.xml\"/>\n  <worldbody>\n    <geom type=\"sphere\" sizes=\"1\"/>\n  </worldbody>\n</mujoco>\n");
  try {
    World w(world_file(scene), "");
    FAIL() << "accepted";
  } catch (const duet::ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(scene), std::string::npos) << m;
    EXPECT_NE(m.find("geom"), std::string::npos) << m;
    EXPECT_NE(m.find("line 4"), std::string::npos) << m;
  }
}

// The hostile pass: a free body of size 1e300, or at pos "nan 0 1", was accepted and stepped the arm to NaN.
TEST(World, AbsurdOrNonFiniteSceneNumbersAreRefusedNamingTheElementAndAttribute) {
  const struct {
    const char* body;
    const char* attribute;
  } cases[] = {{"<body name=\"boulder\"><freejoint/><geom type=\"box\" size=\"1e300 1 1\"/></body>", "size"},
               {"<body name=\"ghost\" pos=\"nan 0 1\"><freejoint/><geom size=\"0.1\"/></body>", "pos"},
               {"<body name=\"lead\"><freejoint/><geom size=\"0.1\" mass=\"1e300\"/></body>", "mass"}};
  for (const auto& c : cases) {
    const std::string scene =
        write("absurd_scene.xml", std::string("<mujoco>\n  <include file=\"duet_robot.xml\"/>\n  <worldbody>") + c.body + "</worldbody>\n</mujoco>\n");
    try {
      World w(world_file(scene), "");
      FAIL() << "accepted: " << c.body;
    } catch (const duet::ModelError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(scene), std::string::npos) << m;
      EXPECT_TRUE(m.find(std::string("': ") + c.attribute) != std::string::npos || m.find(std::string("> ") + c.attribute + " = ") != std::string::npos) << m;
      EXPECT_NE(m.find("expected finite"), std::string::npos) << m;
    }
  }
}

TEST(World, AHeldObjectMustBeAFreeBodyOfTheScene) {
  const std::string scene = write("scene.xml", "<mujoco>\n  <include file=\"duet_robot.xml\"/>\n  <worldbody><body name=\"cup\"><geom size=\"0.1\"/></body></worldbody>\n</mujoco>\n");
  try {
    World w(world_file(scene, "held_objects: [{body: bottle, grasps: [arm]}]\n"), "");
    FAIL();
  } catch (const duet::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bottle"), std::string::npos) << e.what();
  }
  try {
    World w(world_file(scene, "held_objects: [{body: cup, grasps: [arm]}]\n"), "");
    FAIL();
  } catch (const duet::Error& e) {
    EXPECT_NE(std::string(e.what()).find("freejoint"), std::string::npos) << e.what();
  }
}

// A constructor that throws after MuJoCo allocated the model and data frees them (World's own destructor does not
// run then): 30 refused worlds leave the heap as it was, where each used to leak its model and data (MBs).
TEST(World, AConstructorThatThrowsAfterLoadingTheSceneFreesTheModelAndData) {
  const std::string scene = write("leak_scene.xml", "<mujoco>\n  <include file=\"duet_robot.xml\"/>\n  <worldbody><body name=\"cup\"><geom size=\"0.1\"/></body></worldbody>\n</mujoco>\n");
  const std::string file = world_file(scene, "held_objects: [{body: cup, grasps: [arm]}]\n");  // no freejoint: refused late
  const auto heap = [] {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<double>(m.uordblks + m.hblkhd);
  };
  EXPECT_THROW(World(file, ""), duet::ModelError);  // warm: the first load sets up what stays
  const double before = heap();
  for (int i = 0; i < 30; ++i) EXPECT_THROW(World(file, ""), duet::ModelError);
  EXPECT_LT(heap() - before, 1e6) << "bytes kept by 30 refused worlds";
}

TEST(World, BadWorldFilesNameTheField) {
  const std::string scene = source_path("config/scenes/kuka_setpoint.xml");
  const std::pair<std::string, std::string> cases[] = {
      {"timestep_s: .nan\n", "timestep_s"},
      {"timestep_s: 1\n", "timestep_s"},
      {"held_objects: [{body: x, grasps: [a, b, c]}]\n", "grasps"},
      {"publish_rate_hz: 0\n", "publish_rate_hz"},
  };
  for (const auto& [extra, field] : cases) {
    try {
      World w(world_file(scene, extra), "");
      ADD_FAILURE() << extra << " accepted";
    } catch (const duet::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(WorldBus, ASecondWorldOnOneNameIsRefusedAndADeadOnesSegmentReplaced) {
  const std::string name = "/duet.test." + std::to_string(::getpid());
  auto a = duet::physics::WorldBus::create(name, "w", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 7}});
  // The same process may replace its own (lockstep); another live pid may not: simulate by writing pid 1 (init).
  a->header().world_pid = 1;
  EXPECT_THROW(duet::physics::WorldBus::create(name, "w", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 7}}), duet::ConfigError);
  a->header().world_pid = 999999999;  // no such process: a dead world
  auto b = duet::physics::WorldBus::create(name, "w", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 7}});
  EXPECT_FALSE(a->current());
  EXPECT_TRUE(b->current());
}

TEST(WorldBus, ASecondDriverOfOneSubsystemIsRefused) {
  const std::string name = "/duet.test2." + std::to_string(::getpid());
  auto w = duet::physics::WorldBus::create(name, "w", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 7}});
  std::string why;
  auto d = duet::physics::WorldBus::attach(name, why);
  ASSERT_TRUE(d) << why;
  const int slot = d->find("arm");
  ASSERT_EQ(slot, 0);
  EXPECT_EQ(d->find("nope"), -1);
  d->header().slots[slot].owner_pid = 1;  // a live process (init) drives it
  EXPECT_FALSE(d->claim(slot, why));
  EXPECT_NE(why.find("pid 1"), std::string::npos) << why;
  d->header().slots[slot].owner_pid = 999999999;  // dead: taken over
  EXPECT_TRUE(d->claim(slot, why)) << why;
}

TEST(WorldBus, AttachRefusesWhatIsNotAWorldBus) {
  std::string why;
  EXPECT_FALSE(duet::physics::WorldBus::attach("/duet.none." + std::to_string(::getpid()), why));
  EXPECT_NE(why.find("duet_mujoco_world"), std::string::npos) << why;
  const std::string name = "/duet.junk." + std::to_string(::getpid());
  std::ofstream("/dev/shm" + name) << "not a bus";
  EXPECT_FALSE(duet::physics::WorldBus::attach(name, why));
  EXPECT_NE(why.find("expected"), std::string::npos) << why;
  std::filesystem::remove("/dev/shm" + name);
}

}  // namespace

// The hostile pass: a world stepping NaN published q = NaN x7 through its `mujoco` arm with health `active`. The
// driver's link refuses a non-finite state and a world that went unstable since it connected.
namespace {
TEST(WorldLink, ANonFiniteStateOrAnUnstableWorldIsAFaultUntilConnectedAgain) {
  const std::string name = "/duet.test3." + std::to_string(::getpid());
  auto world = duet::physics::WorldBus::create(name, "w", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 2}});
  duet::physics::WorldLink link(name, "arm", duet::physics::SlotKind::kSerial, 2, 1000000000000);
  double q[2] = {0.1, 0.2}, v[2] = {0, 0};
  world->write_state(0, 1, q, v);
  world->beat(1);
  ASSERT_TRUE(link.connect(2).is_ok());
  duet::physics::SlotState st;
  ASSERT_TRUE(link.read(3, st).is_ok());
  q[1] = std::nan("");
  world->write_state(0, 4, q, v);
  duet::rt::DriverStatus s = link.read(5, st);
  ASSERT_TRUE(s.is_fault());
  EXPECT_NE(std::string(s.reason).find("non-finite"), std::string::npos) << s.reason;
  q[1] = 0.2;
  world->write_state(0, 6, q, v);
  ASSERT_TRUE(link.read(7, st).is_ok());
  world->header().unstable_steps = 1;  // MuJoCo reset a step
  s = link.read(8, st);
  ASSERT_TRUE(s.is_fault());
  EXPECT_NE(std::string(s.reason).find("unstable"), std::string::npos) << s.reason;
  EXPECT_TRUE(link.read(9, st).is_fault()) << "until the component activates again";
  ASSERT_TRUE(link.connect(10).is_ok());
  EXPECT_TRUE(link.read(11, st).is_ok());
}
}  // namespace
