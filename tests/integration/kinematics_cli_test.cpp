// SPDX-License-Identifier: Apache-2.0
// `duet kinematics` as a user runs it: a real process, JSON lines in and out, compared with the library.
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "duet/kin/cdts.hpp"
#include "duet/kin/mobile_base.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/kin/task_jacobians.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace duet {
namespace {

using duet::testing::binary_path;
using duet::testing::compare_matrices;
using duet::testing::run_process;
using duet::testing::source_path;
namespace pb = google::protobuf;

std::string duet_bin() { return binary_path("tools/duet/duet"); }
std::string robot(const std::string& f) { return source_path("config/robots/" + f); }

std::vector<pb::Struct> parse_lines(const std::string& out) {
  std::vector<pb::Struct> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    pb::Struct s;
    EXPECT_TRUE(pb::util::JsonStringToMessage(line, &s).ok()) << line;
    v.push_back(s);
  }
  return v;
}

Eigen::MatrixXd matrix(const pb::Value& v) {
  const auto& rows = v.list_value().values();
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].list_value().values_size());
  for (int r = 0; r < rows.size(); ++r)
    for (int c = 0; c < m.cols(); ++c) m(r, c) = rows[r].list_value().values(c).number_value();
  return m;
}
Eigen::VectorXd vector(const pb::Value& v) {
  const auto& e = v.list_value().values();
  Eigen::VectorXd x(e.size());
  for (int i = 0; i < e.size(); ++i) x[i] = e[i].number_value();
  return x;
}

TEST(KinematicsCli, OneArmMatchesTheLibrary) {
  const auto r = run_process({duet_bin(), "kinematics", "--robot", robot("kuka_lwr4.yaml")},
                             "{\"q\":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}\n\n{\"q\":[0,0,0,0,0,0,0]}\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = parse_lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  const kin::SerialChain arm = kin::load_robot(robot("kuka_lwr4.yaml"));
  Eigen::VectorXd q(7);
  q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
  const auto& f = lines[0].fields();
  const dq::DualQuaternion x = arm.fkm(q);
  const Jacobian8 J = arm.pose_jacobian(q);
  EXPECT_TRUE(compare_matrices(vector(f.at("fkm")), x.vec8(), 0.0));  // %.17g round-trips exactly
  EXPECT_TRUE(compare_matrices(matrix(f.at("pose_jacobian")), J, 0.0));
  EXPECT_TRUE(compare_matrices(matrix(f.at("translation_jacobian")), kin::translation_jacobian(J, x), 0.0));
  EXPECT_TRUE(compare_matrices(matrix(f.at("rotation_jacobian")), kin::rotation_jacobian(J), 0.0));
  EXPECT_TRUE(compare_matrices(matrix(f.at("distance_jacobian")), kin::distance_jacobian(J, x), 0.0));
  EXPECT_NEAR(vector(lines[1].fields().at("fkm"))[7], 0.55, 1e-15);  // q = 0: 1.1 m straight up, D = ½ p
}

TEST(KinematicsCli, TwoArmsAddTheCooperativeVariables) {
  const auto r = run_process({duet_bin(), "kinematics", "--robot", robot("kuka_lwr4.yaml"), "--robot",
                              robot("kuka_lwr4_urdf.yaml")},
                             "{\"q\":[0.1,0.2,0.3,0.4,0.5,0.6,0.7,-0.1,-0.2,0.3,-0.4,0.5,-0.6,0.7]}\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = parse_lines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  const auto& f = lines[0].fields();
  for (const char* k : {"arms", "relative_pose", "absolute_pose", "relative_pose_jacobian", "absolute_pose_jacobian",
                        "absolute_pose_jacobian_thesis"})
    EXPECT_TRUE(f.contains(k)) << k;
  EXPECT_EQ(matrix(f.at("relative_pose_jacobian")).cols(), 14);
  EXPECT_EQ(f.at("arms").list_value().values_size(), 2);
  // The thesis Jacobian really differs from the exact one at a generic configuration.
  EXPECT_GT((matrix(f.at("absolute_pose_jacobian")) - matrix(f.at("absolute_pose_jacobian_thesis"))).cwiseAbs().maxCoeff(),
            1e-3);
}

TEST(KinematicsCli, BasesGiveTheirJacobians) {
  auto r = run_process({duet_bin(), "kinematics", "--base", "holonomic"}, "{\"q\":[1,2,0.5]}\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(matrix(parse_lines(r.out)[0].fields().at("pose_jacobian")).cols(), 3);
  r = run_process({duet_bin(), "kinematics", "--base", "differential", "--wheel-radius", "0.1", "--track-width", "0.4"},
                  "{\"q\":[1,2,0.5]}\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::MatrixXd J = matrix(parse_lines(r.out)[0].fields().at("pose_jacobian"));
  EXPECT_EQ(J.cols(), 2);
  const kin::DifferentialDriveBase b(0.1, 0.2);
  EXPECT_TRUE(compare_matrices(J, b.pose_jacobian(Eigen::Vector3d(1, 2, 0.5)), 0.0));
}

struct BadCase {
  std::vector<std::string> args;
  std::string input;
  std::string expected;  // part of the one stderr line
};

class KinematicsCliBadInput : public ::testing::TestWithParam<int> {};

TEST(KinematicsCliBadInput, EachGivesOneLineStatusTwoAndNoPartialOutput) {
  const std::string nonunit = (std::filesystem::temp_directory_path() / "duet_cli_nonunit.yaml").string();
  std::ofstream(nonunit) << "dh: {convention: standard, theta: [0], d: [0], a: [0], alpha: [0]}\n"
                            "reference_frame: [1, 0, 0, 0.5, 0, 0, 0, 0]\n";
  const std::string lwr = robot("kuka_lwr4.yaml");
  const std::vector<BadCase> cases = {
      {{"--robot", lwr}, "{\"q\":[1,2,3]}\n", "stdin line 1: q has 3 entries, expected 7"},
      // Strict JSON (issue #11, class 8): NaN cannot be written, "NaN" is a string, 1e999 overflows to inf.
      {{"--robot", lwr}, "{\"q\":[0,0,0,0,0,0,0]}\n{\"q\":[0,0,\"NaN\",0,0,0,0]}\n",
       "stdin line 2: expected {\"q\": [numbers]}: column 11: a string where a number is expected"},
      {{"--robot", lwr}, "{\"q\":[0,0,1e999,0,0,0,0]}\n", "stdin line 1: q[2] is inf, expected a finite number"},
      {{"--robot", lwr}, "{\"q\":[[1,5],2,3,4,5,6]}\n", "column 7: a nested list where a number is expected"},
      {{"--robot", lwr}, "{\"q\":[1,2,3,4,5,6,7,]}\n", "trailing comma in q"},
      {{"--robot", lwr}, "{\"q\":[\"1\",2,3,4,5,6,7]}\n", "a string where a number is expected (write 1, not \"1\")"},
      {{"--robot", lwr}, "{\"q\":[1,2,3,4,5,6,7],\"q\":[1,2,3,4,5,6,7]}\n", "key 'q' appears twice"},
      {{"--robot", lwr}, "{\"q\":[1,2,3,4,5,6,7]} x\n", "unexpected text after the object"},
      {{"--robot", lwr}, "{\"q\":[01,2,3,4,5,6,7]}\n", "expected ',' or ']'"},
      {{"--robot", lwr}, "{\"q\":[1,2,3,4,5,6,7],}\n", "trailing comma in the object"},
      {{"--robot", lwr}, std::string("{\"q\":[1,\x07]}\n"), "expected a number, got '\\x07'"},  // control bytes escaped
      {{"--robot", lwr}, std::string("{\"q\x1b[2J\":[1]}\n"), "control character in a string"},
      {{"--robot", lwr}, "{\"q\":[0,0,0,0,0,0,0], \"qq\": 1}\n", "stdin line 1: expected {\"q\": [numbers]}: column 27: unknown key 'qq'"},
      {{"--robot", lwr}, "not json\n", "stdin line 1"},
      {{"--robot", nonunit}, "", "reference_frame: expected a unit dual quaternion"},
      {{"--robot", "/no/such/robot.yaml"}, "", "/no/such/robot.yaml: cannot open"},
      {{"--robot", lwr, "--verbose"}, "", "unknown argument '--verbose'"},
      {{"--base", "tracked"}, "", "--base: expected holonomic or differential"},
      {{"--base", "differential", "--wheel-radius", "0.1"}, "", "needs --wheel-radius R and --track-width L"},
      {{}, "", "give either one or two --robot"},
  };
  for (const BadCase& c : cases) {
    std::vector<std::string> argv = {duet_bin(), "kinematics"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = run_process(argv, c.input);
    EXPECT_EQ(r.exit_code, 2) << c.expected;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    // Complete lines only: whatever was printed before the bad line parses.
    EXPECT_TRUE(r.out.empty() || r.out.back() == '\n');
    for (const auto& l : parse_lines(r.out)) EXPECT_TRUE(l.fields().contains("fkm"));
  }
  std::filesystem::remove(nonunit);
}

// Issue #11, class 10: output that cannot be written is a failure (status 1, the reason), never a success.
TEST(KinematicsCliBadInput, AFullDiskIsAnError) {
  const auto r = run_process({"/bin/sh", "-c", duet_bin() + " kinematics --robot " + robot("kuka_lwr4.yaml") + " > /dev/full"},
                             "{\"q\":[0.1,0.2,0.3,0.4,0.5,0.6,0.7]}\n");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("writing stdout failed at input line 1: No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace duet
