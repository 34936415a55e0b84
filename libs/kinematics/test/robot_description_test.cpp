// SPDX-License-Identifier: Apache-2.0
#include "duet/kin/robot_description.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "duet/testing/compare.hpp"
#include "test_robots.hpp"

namespace duet::kin {
namespace {

class RobotFile : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(RobotFile, LoadsWithTheExpectedDof) {
  const SerialChain c = load_robot(test::robot_file(GetParam().first));
  EXPECT_EQ(c.dof(), GetParam().second);
  EXPECT_TRUE(dq::is_unit(c.effector()));
}

INSTANTIATE_TEST_SUITE_P(ConfigRobots, RobotFile,
                         ::testing::Values(std::pair<std::string, int>{"kuka_lwr4.yaml", 7},
                                           std::pair<std::string, int>{"kuka_lwr4_urdf.yaml", 7},
                                           std::pair<std::string, int>{"hoap3_left_arm.yaml", 4},
                                           std::pair<std::string, int>{"hoap3_right_arm.yaml", 4},
                                           std::pair<std::string, int>{"torso_2dof.yaml", 2},
                                           std::pair<std::string, int>{"torso_1dof.yaml", 1}));

TEST(RobotDescription, HoapEffectorRowIsApplied_Table9) {
  const SerialChain left = test::hoap3_left();
  // r_x(−π/2) p_z(0.171): the effector frame's translation is 0.171 along the rotated z (= +y).
  EXPECT_TRUE(duet::testing::compare_matrices(dq::translation(left.effector()).vec3(), Vector3d(0, 0.171, 0), 1e-15));
}

class BadRobotFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("duet_robot_" + std::to_string(::getpid()) + "_" + std::to_string(n_++) + ".yaml"))
                                 .string();
    std::ofstream(path) << text;
    files_.push_back(path);
    return path;
  }
  ~BadRobotFile() override {
    for (const auto& f : files_) std::filesystem::remove(f);
  }
  std::vector<std::string> files_;
  int n_ = 0;
};

TEST_F(BadRobotFile, ListLengthMismatchNamesTheField) {
  const std::string p = write("dh: {convention: standard, theta: [0, 0], d: [0], a: [0, 0], alpha: [0, 0]}\n");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(p), ConfigError, p, "dh.d", "has 1 entries, expected 2");
}

TEST_F(BadRobotFile, NonUnitFrameNamesTheFieldAndValue) {
  const std::string p =
      write("dh: {convention: standard, theta: [0], d: [0], a: [0], alpha: [0]}\nreference_frame: [1, 1, 0, 0, 0, 0, 0, 0]\n");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(p), ConfigError, p, "reference_frame", "unit dual quaternion", "‖P‖² = 2");
  const std::string q = write("dh: {convention: standard, theta: [0], d: [0], a: [0], alpha: [0]}\neffector: [1, 0, 0]\n");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(q), ConfigError, "effector", "expected 8 numbers", "got 3");
}

TEST_F(BadRobotFile, MissingModelConventionOrUrdf) {
  DUET_EXPECT_THROWS_MESSAGE(load_robot(write("name: x\n")), ConfigError, "expected either 'dh' or 'urdf'");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(write("dh: {theta: [0], d: [0], a: [0], alpha: [0]}\n")), ConfigError,
                             "dh.convention", "standard|modified");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(write("urdf: {file: nothere.urdf, base_link: a, tip_link: b}\n")), ModelError,
                             "nothere.urdf", "cannot open");
  DUET_EXPECT_THROWS_MESSAGE(load_robot(write("dh: {convention: standard, theta: [0], d: [0], a: [0], alpha: [0]}\n"
                                              "limits: {velocity: [0]}\n")),
                             ConfigError, "velocity 0", "velocity > 0");
}

TEST_F(BadRobotFile, UnknownKeyIsRejected) {
  DUET_EXPECT_THROWS_MESSAGE(load_robot(write("name: x\nrefrence_frame: [1,0,0,0,0,0,0,0]\n")), ConfigError,
                             ":2:1: refrence_frame", "unknown key");
}

}  // namespace
}  // namespace duet::kin
