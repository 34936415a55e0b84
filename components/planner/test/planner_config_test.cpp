// SPDX-License-Identifier: Apache-2.0
// Bad planner configurations and task files: duet_planner exits 2 before touching DDS, with one line naming the
// file, the field path, the value and what was expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

struct Bad {
  const char* name;
  const char* planner_extra;  // appended to a valid planner file
  const char* primitive;      // the one primitive of the task's one phase
  const char* expected;       // in stderr
  const char* phase_extra = "";  // appended to the phase
};

class PlannerConfig : public ::testing::TestWithParam<Bad> {};

TEST_P(PlannerConfig, IsRejectedWithTheFieldPath) {
  const Bad b = GetParam();
  const auto dir = std::filesystem::temp_directory_path() / ("duet_planner_cfg_" + std::string(b.name) + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "planner.yaml") << "robot_name: r\nsubsystems:\n  - {instance: arm}\ntask: task.yaml\n" << b.planner_extra;
  std::ofstream(dir / "task.yaml") << "name: t\nphases:\n  - name: p\n    levels:\n      - primitives:\n          - " << b.primitive
                                   << "\n" << b.phase_extra;
  const auto r = duet::testing::run_process(
      {duet::testing::binary_path("components/planner/duet_planner"), (dir / "planner.yaml").string()}, "", 30);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(b.expected), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlannerConfig,
    ::testing::Values(
        Bad{"part", "", "{variable: arm, kind: position, from: {instance: human, part: knee}}",
            "phases[0].levels[0].primitives[0].from.part: 'knee', expected hand, wrist or elbow"},
        Bad{"no_instance", "", "{variable: arm, kind: position, from: {part: hand}}",
            "primitives[0].from.instance: missing"},
        Bad{"two_refs", "", "{variable: arm, kind: position, hold: true, from: {instance: human}}",
            "give exactly one of target, motion, hold, from"},
        Bad{"feedforward", "", "{variable: arm, kind: position, hold: true, feedforward: true}",
            "primitives[0].feedforward: true needs a moving reference (`from`)"},
        Bad{"offset", "", "{variable: arm, kind: position, from: {instance: human, offset: [1, 0, 0]}}", "from.offset"},
        Bad{"stale", "frame_stale_s: -1\n", "{variable: arm, kind: position, hold: true}", "frame_stale_s: -1, expected > 0 s"},
        Bad{"horizon", "limit_horizon_s: -0.5\n", "{variable: arm, kind: position, hold: true}",
            "limit_horizon_s: -0.5, expected > 0 s"},
        Bad{"variable", "", "{variable: relative, kind: position, hold: true}",
            "variable: 'relative', expected a subsystem or relative/absolute (with left_arm and right_arm)"},
        Bad{"kind", "", "{variable: arm, kind: pose, hold: true}", "kind: 'pose', expected dual_position"},
        Bad{"hold_joint", "", "{variable: arm, kind: position, hold: true}",
            "phases[0].hold_joints: 'wrist:5', expected SUBSYSTEM:JOINT_INDEX", "    hold_joints: ['wrist:5']\n"},
        Bad{"hold_index", "", "{variable: arm, kind: position, hold: true}",
            "phases[0].hold_joints: 'arm:x', expected SUBSYSTEM:JOINT_INDEX", "    hold_joints: ['arm:x']\n"},
        Bad{"duration", "", "{variable: arm, kind: position, hold: true}", "phases[0].duration_s: -2, expected >= 0 s",
            "    duration_s: -2\n"},
        // Issue #11, classes 5 and 9: values the law cannot use, and rates outside the documented range.
        Bad{"gain", "", "{variable: arm, kind: position, hold: true, gain: 1e9}",
            "primitives[0].gain: 1000000000, expected 0 < gain <= rate_hz (1000 /s; omit it for 1)"},
        Bad{"negative_gain", "", "{variable: arm, kind: position, hold: true, gain: -2}", "primitives[0].gain: -2"},
        Bad{"damping", "", "{variable: arm, kind: position, hold: true}", "phases[0].damping: -1, expected 0 < damping <= 1",
            "    damping: -1\n"},
        Bad{"tolerance", "", "{variable: arm, kind: position, hold: true}", "phases[0].tolerance: 5, expected 0 < tolerance <= 1",
            "    tolerance: 5\n"},
        Bad{"rate_zero", "rate_hz: 0\n", "{variable: arm, kind: position, hold: true}", "rate_hz: 0, expected 1 <= rate_hz <= 10000 Hz"},
        Bad{"rate_tiny", "rate_hz: 1e-9\n", "{variable: arm, kind: position, hold: true}", "rate_hz: 1e-09, expected 1 <= rate_hz"},
        Bad{"repeated_key", "robot_name: q\n", "{variable: arm, kind: position, hold: true}",
            "robot_name: key 'robot_name' appears twice (first at line 1)"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
