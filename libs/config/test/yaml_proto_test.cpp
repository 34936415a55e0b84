// SPDX-License-Identifier: Apache-2.0
#include "duet/cfg/yaml_proto.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "duet/cfg/expression.hpp"
#include "duet/config/robot.pb.h"
#include "duet/testing/compare.hpp"

namespace duet::cfg {
namespace {

using config::RobotDescription;

TEST(Expression, ReadsNumbersAndSimpleMultiplesOfPi) {
  EXPECT_EQ(evaluate_number("0.31"), 0.31);
  EXPECT_EQ(evaluate_number("-1e-3"), -1e-3);
  EXPECT_EQ(evaluate_number("pi"), std::numbers::pi);
  EXPECT_EQ(evaluate_number("-pi/2"), -std::numbers::pi / 2);
  EXPECT_EQ(evaluate_number(" 3*pi/4 "), 3 * std::numbers::pi / 4);
  EXPECT_FALSE(evaluate_number("pi/x"));
  EXPECT_FALSE(evaluate_number("2+2"));
  EXPECT_FALSE(evaluate_number(""));
}

TEST(YamlProto, FillsNestedFieldsEnumsAndLists) {
  RobotDescription r;
  parse_yaml("name: arm\ndh:\n  convention: modified\n  theta: [0, pi/2]\n  d: [0.1, 0]\n  a: [0, 0]\n"
             "  alpha: [-pi/2, 0]\n  joint_types: [revolute, prismatic]\n",
             r, "t.yaml");
  EXPECT_EQ(r.name(), "arm");
  EXPECT_EQ(r.dh().convention(), config::MODIFIED);
  ASSERT_EQ(r.dh().theta_size(), 2);
  EXPECT_EQ(r.dh().theta(1), std::numbers::pi / 2);
  EXPECT_EQ(r.dh().joint_types(1), config::PRISMATIC);
}

TEST(YamlProto, UnknownKeyNamesFileLinePathAndTheValidKeys) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("name: a\ndh:\n  convnetion: standard\n", r, "robots/x.yaml"), ConfigError,
                             "robots/x.yaml:3:3: dh.convnetion", "unknown key 'convnetion'", "convention");
}

TEST(YamlProto, BadNumberNamesTheListIndexAndValue) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  alpha: [0, 1, pi/x]\n", r, "f.yaml"), ConfigError, "f.yaml:2:",
                             "dh.alpha[2]", "expected a number", "'pi/x'");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  d: [.nan]\n", r, "f.yaml"), ConfigError, "dh.d[0]",
                             "finite number");
}

TEST(YamlProto, WrongShapesAndEnumsAreErrors) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  alpha: 3\n", r, "f.yaml"), ConfigError, "dh.alpha",
                             "expected a list");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh: [1, 2]\n", r, "f.yaml"), ConfigError, "dh", "expected a mapping");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  convention: sideways\n", r, "f.yaml"), ConfigError,
                             "dh.convention", "standard|modified", "'sideways'");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh: {}\nurdf: {file: a}\n", r, "f.yaml"), ConfigError, "urdf",
                             "alternatives");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("name: [\n", r, "f.yaml"), ConfigError, "f.yaml:", "invalid YAML");
}

TEST(YamlProto, MissingFileIsAConfigError) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(load_yaml_file("/nonexistent/robot.yaml", r), ConfigError, "/nonexistent/robot.yaml",
                             "cannot open");
  DUET_EXPECT_THROWS_MESSAGE(load_yaml_file("/tmp", r), ConfigError, "/tmp: is a directory, expected a YAML file");
}

// The hostile pass: `duet calibrate ball_in_hoop /dev/zero` grew to 1 GB and never ended. Devices, FIFOs (which
// would block) and files beyond the size limit are refused before they are read.
TEST(YamlProto, DevicesFifosAndHugeFilesAreRefused) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(load_yaml_file("/dev/zero", r), ConfigError, "/dev/zero: is not a regular file");
  const std::string dir = ::testing::TempDir() + "duet_yaml_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  DUET_EXPECT_THROWS_MESSAGE(load_yaml_file(fifo, r), ConfigError, "fifo.yaml: is not a regular file");
  const std::string huge = dir + "/huge.yaml";
  {
    std::ofstream f(huge);
    const std::string line = "# " + std::string(1022, 'x') + "\n";
    for (std::size_t i = 0; i <= kMaxConfigFileBytes / line.size(); ++i) f << line;
  }
  DUET_EXPECT_THROWS_MESSAGE(load_yaml_file(huge, r), ConfigError, "huge.yaml: more than 16 MiB");
  std::filesystem::remove_all(dir);
}

// Issue #11, class 8: a repeated key is an error at every level, for scalars and lists alike.
TEST(YamlProto, ARepeatedKeyIsAnErrorWithBothLines) {
  RobotDescription r;
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  convention: standard\n  convention: modified\n", r, "f.yaml"), ConfigError,
                             "f.yaml:3:3: dh.convention: key 'convention' appears twice (first at line 2)");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh:\n  d: [0, 1]\n  a: [0, 0]\n  d: [2]\n", r, "f.yaml"), ConfigError,
                             "f.yaml:4:3: dh.d: key 'd' appears twice (first at line 2)");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("name: a\nname: b\n", r, "f.yaml"), ConfigError, "f.yaml:2:1: name: key 'name' appears twice");
  DUET_EXPECT_THROWS_MESSAGE(parse_yaml("dh: {d: [0], d: [1]}\n", r, "f.yaml"), ConfigError, "key 'd' appears twice");
}

}  // namespace
}  // namespace duet::cfg
