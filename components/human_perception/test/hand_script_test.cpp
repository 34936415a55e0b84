// SPDX-License-Identifier: Apache-2.0
// The chapter-5 person's scripted hand (sim.hand_spots): the timed script leaves each spot after its hold; a person
// who reacts (sim.react) leaves a spot only once the watched planner shows the robot met it — running, every
// primitive's error below the bound for for_s after her arrival, or the task done — or at her timeout. Each rule
// has a case that fails without it.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/hand_script.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"

using namespace duet;
using components::HandScript;

namespace {

// Two spots 0.1 m apart along x, reached at 0.1 m/s (1 s of travel), each held 2 s.
config::SimHumanSettings settings(const std::string& react = "") {
  config::SimHumanSettings s;
  cfg::parse_yaml("hand_speed: 0.1\nhand_spots:\n  - {pose: [1, 0, 0, 0, 0, 0, 0, 0], hold_s: 2}\n"
                  "  - {pose: [1, 0, 0, 0, 0, 0.05, 0, 0], hold_s: 2}\n" + react, s, "person.yaml");
  return s;
}
double x_of(HandScript& h, double t) { return dq::translation(h.pose(t)).vec3().x(); }
mw::TaskStatus status(const char* state, double error) {
  mw::TaskStatus s;
  s.state = state;
  s.errors.resize(2);
  s.errors[0].error_norm = error;
  s.errors[1].error_norm = error / 2;
  return s;
}

TEST(HandScript, TheTimedScriptLeavesEachSpotAfterItsHold) {
  HandScript h(settings(), "person.yaml");
  EXPECT_FALSE(h.reacts());
  EXPECT_DOUBLE_EQ(x_of(h, 1.99), 0.0);
  EXPECT_NEAR(x_of(h, 2.5), 0.05, 1e-12);  // half-way: left at 2 s, 1 s of travel
  EXPECT_NEAR(x_of(h, 3.0), 0.1, 1e-12);
  EXPECT_EQ(h.spot(), 1u);
}

TEST(HandScript, APersonWhoReactsHoldsTheSpotUntilTheRobotHasMetIt) {
  HandScript h(settings("react: {planner: planner, error_below: 0.004, for_s: 0.5, timeout_s: 20}\n"), "person.yaml");
  ASSERT_TRUE(h.reacts());
  // No planner yet (a late one): she stays, long past her hold.
  EXPECT_DOUBLE_EQ(x_of(h, 5.0), 0.0);
  // Converging, not yet below; then below but not for long enough; a NaN error; a stale planner: none counts.
  h.observe(5.0, status("running", 0.01));
  h.observe(5.1, status("running", 0.003));
  h.observe(5.5, status("running", NAN));
  h.observe(5.6, status("running", 0.003));
  h.observe(5.9, status("stale", 0.001));
  h.observe(6.0, status("running", 0.003));
  EXPECT_DOUBLE_EQ(x_of(h, 6.3), 0.0);
  // Below for 0.5 s: met at 6.5 s; she leaves then (her 2 s hold is long over).
  h.observe(6.5, status("running", 0.003));
  EXPECT_DOUBLE_EQ(x_of(h, 6.5), 0.0);
  EXPECT_NEAR(x_of(h, 7.0), 0.05, 1e-12);
  EXPECT_EQ(h.spot(), 1u);
  // On her way to spot 1 the robot's small error says nothing about it: not met on arrival.
  h.observe(7.2, status("running", 0.001));
  h.observe(7.6, status("running", 0.001));
  EXPECT_EQ(h.timeouts(), 0u);
}

TEST(HandScript, TheHoldStillCountsAndATaskDoneIsMet) {
  HandScript h(settings("react: {planner: planner, error_below: 0.004, for_s: 0}\n"), "person.yaml");
  h.observe(0.5, status("running", 0.001));  // met at 0.5 s, but she holds her 2 s
  EXPECT_DOUBLE_EQ(x_of(h, 1.9), 0.0);
  EXPECT_NEAR(x_of(h, 2.5), 0.05, 1e-12);
  HandScript d(settings("react: {planner: planner, error_below: 0.004}\n"), "person.yaml");
  d.observe(3.0, status("done", 1.0));
  EXPECT_NEAR(x_of(d, 3.5), 0.05, 1e-12);
}

TEST(HandScript, WithoutTheRobotSheGoesOnAtHerTimeout) {
  HandScript h(settings("react: {planner: planner, error_below: 0.004, timeout_s: 4}\n"), "person.yaml");
  h.observe(1.0, status("running", 0.02));
  EXPECT_DOUBLE_EQ(x_of(h, 3.99), 0.0);
  EXPECT_NEAR(x_of(h, 4.5), 0.05, 1e-12);
  EXPECT_EQ(h.timeouts(), 1u);
}

TEST(HandScript, ABadReactionIsRefusedNamingTheField) {
  const struct {
    const char* yaml;
    const char* says;
  } cases[] = {
      {"react: {error_below: 0.004}\n", "sim.react.planner: missing"},
      {"react: {planner: p, error_below: 0}\n", "sim.react.error_below: 0"},
      {"react: {planner: p, error_below: .nan}\n", "react.error_below: expected a finite number"},
      {"react: {planner: p, error_below: 0.01, for_s: -1}\n", "sim.react.for_s: -1"},
      {"react: {planner: p, error_below: 0.01, timeout_s: 1e9}\n", "sim.react.timeout_s: 1000000000"},
  };
  for (const auto& c : cases) {
    try {
      HandScript h(settings(c.yaml), "person.yaml");
      ADD_FAILURE() << c.yaml << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("person.yaml"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
