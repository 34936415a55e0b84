// SPDX-License-Identifier: Apache-2.0
// `duet calibrate ball_in_hoop` end to end: synthetic tracker measures of a known tracker placement (the Hoap-3
// right arm holding the hoop), the calibration file read back; bad measures files name the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "duet/kin/robot_description.hpp"
#include "duet/testing/compare.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

using namespace duet;
using duet::testing::binary_path;
using duet::testing::run_process;
using duet::testing::source_path;

namespace {

std::string list(const dq::DualQuaternion& x) {
  std::ostringstream s;
  s.precision(17);
  const Vector8d v = x.vec8();
  s << "[";
  for (int i = 0; i < 8; ++i) s << (i ? ", " : "") << v[i];
  return s.str() + "]";
}
dq::DualQuaternion read_field(const std::string& text, const std::string& field) {
  const std::size_t at = text.find("\n" + field + ": [");
  EXPECT_NE(at, std::string::npos) << field << " in\n" << text;
  if (at == std::string::npos) return {};
  std::istringstream in(text.substr(at + field.size() + 4));
  Vector8d v;
  for (int i = 0; i < 8; ++i) {
    in >> v[i];
    in.ignore(2);
  }
  return dq::DualQuaternion::from_vec8(v);
}

struct Fixture {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("duet_calibrate_" + std::to_string(::getpid()));
  Fixture() { std::filesystem::create_directories(dir); }
  ~Fixture() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

}  // namespace

TEST(Calibrate, RecoversTheTrackerPlacementFromTheMeasures_AlgorithmC2) {
  Fixture f;
  const std::string robot = source_path("config/robots/hoap3_right_arm.yaml");
  const kin::SerialChain arm = kin::load_robot(robot);
  Eigen::VectorXd q(4);
  q << 0.3, 0.4, 0.2, -0.9;  // within the joint limits
  const dq::DualQuaternion x_R0_T = arm.fkm(q);
  // The tracker 2 m away on the robot's left, rotated by (C.3) and a little more.
  const dq::DualQuaternion x_T_M = dq::from_rotation_translation(
      dq::rotation(-1.5, Vector3d(1, 0.1, 0).normalized()), dq::Quaternion::pure(Vector3d(0.4, -2.0, 0.9)));
  const auto at = [&](double x, double y, double z, double angle) {
    return x_T_M * dq::from_rotation_translation(dq::rotation(angle, Vector3d(0, 0, 1)), dq::Quaternion::pure(Vector3d(x, y, z)));
  };
  const dq::DualQuaternion elbow = at(0.45, -0.05, 0.0, 0.3), wrist = at(0.45, 0.25, 0.0, 0.3), ball = at(0.45, 0.30, 0.02, 0.3),
                           placed = at(0.20, -0.10, 0.15, 0.1);
  const std::string measures = f.write("measures.yaml", "robot: " + robot + "\nq: [0.3, 0.4, 0.2, -0.9]\nx_R0_M: " + list(x_T_M * x_R0_T) +
                                                            "\nx_elbow_M: " + list(elbow) + "\nx_wrist_M: " + list(wrist) +
                                                            "\nx_H0_M: " + list(ball) + "\nx_Htask_M: " + list(placed) + "\n");
  const std::string out = (f.dir / "calibration.yaml").string();
  const auto r = run_process({binary_path("tools/duet/duet"), "calibrate", "ball_in_hoop", measures, "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the tracker sees the robot's base at (0.400, -2.000, 0.900) m"), std::string::npos) << r.out;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(duet::testing::compare_dq(read_field(text, "x_T_M"), x_T_M, 1e-12));
  EXPECT_TRUE(duet::testing::compare_dq(read_field(text, "x_task"), dq::conj(x_T_M * x_R0_T) * placed, 1e-12));
  EXPECT_TRUE(duet::testing::compare_dq(read_field(text, "x_wrist_H"), dq::conj(ball) * wrist, 1e-12));
  EXPECT_TRUE(duet::testing::compare_dq(read_field(text, "x_elbow_T"), dq::conj(x_T_M) * elbow, 1e-12));
}

TEST(Calibrate, BadMeasuresNameTheFileAndTheField) {
  Fixture f;
  const std::string robot = source_path("config/robots/hoap3_right_arm.yaml");
  const std::string one = "[1, 0, 0, 0, 0, 0, 0, 0]";
  const std::string ok = "robot: " + robot + "\nq: [0, 0, 0, 0]\nx_R0_M: " + one + "\nx_elbow_M: " + one + "\nx_wrist_M: " + one +
                         "\nx_H0_M: " + one + "\n";
  const struct {
    std::string text, expect;
  } cases[] = {
      {ok, "x_Htask_M: 0 numbers, expected 8"},
      {ok + "x_Htask_M: [1, 0, 0]\n", "x_Htask_M: 3 numbers, expected 8"},
      {ok + "x_Htask_M: [2, 0, 0, 0, 0, 0, 0, 0]\n", "x_Htask_M"},
      {ok + "x_Htask_M: [.nan, 0, 0, 0, 0, 0, 0, 0]\n", "x_Htask_M"},
      {"robot: " + robot + "\nq: [0, 0]\n", "q: 2 joint angles, expected 4"},
      {"q: [0, 0]\n", "robot: missing"},
      {ok + "x_Htask_M: " + one + "\nx_extra: 1\n", "x_extra"},
      // The hostile pass: angles outside the limits and a translation of 1e300 m were accepted.
      {"robot: " + robot + "\nq: [5.0, 0, 0, 0]\nx_R0_M: " + one + "\nx_elbow_M: " + one + "\nx_wrist_M: " + one + "\nx_H0_M: " + one +
           "\nx_Htask_M: " + one + "\n",
       "q[0]: 5 rad, expected an angle within the joint limits"},
      {"robot: " + robot + "\nq: [1e308, 0, 0, 0]\nx_R0_M: " + one + "\nx_elbow_M: " + one + "\nx_wrist_M: " + one + "\nx_H0_M: " + one +
           "\nx_Htask_M: " + one + "\n",
       "q[0]: 1e+308 rad"},
      {ok + "x_Htask_M: [1, 0, 0, 0, 0, 5e299, 0, 0]\n", "x_Htask_M: a translation of 1.0000000000000001e+300 m, expected at most 100 m"},
  };
  for (const auto& c : cases) {
    const std::string file = f.write("bad.yaml", c.text);
    const auto r = run_process({binary_path("tools/duet/duet"), "calibrate", "ball_in_hoop", file});
    EXPECT_EQ(r.exit_code, 2) << c.text << r.out;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_process({binary_path("tools/duet/duet"), "calibrate", "teleport"}).exit_code, 2);
  // -o the measures file itself overwrote the measures; -o a directory failed and left a .tmp behind.
  const std::string measures = f.write("measures.yaml", ok + "x_Htask_M: " + one + "\n");
  const auto self = run_process({binary_path("tools/duet/duet"), "calibrate", "ball_in_hoop", measures, "-o", measures});
  EXPECT_EQ(self.exit_code, 2) << self.out;
  EXPECT_NE(self.err.find("is the measures file itself"), std::string::npos) << self.err;
  std::ifstream in(measures);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), ok + "x_Htask_M: " + one + "\n");
  const std::string dir = (f.dir / "out_dir").string();
  std::filesystem::create_directories(dir);
  const auto to_dir = run_process({binary_path("tools/duet/duet"), "calibrate", "ball_in_hoop", measures, "-o", dir});
  EXPECT_EQ(to_dir.exit_code, 2) << to_dir.out;
  EXPECT_NE(to_dir.err.find("is a directory"), std::string::npos) << to_dir.err;
  EXPECT_FALSE(std::filesystem::exists(dir + ".tmp"));
}

namespace {

// The committed calibration is what `duet calibrate` makes of the committed measures (the chapter-5 deployments
// read it).
TEST(CalibrateCli, TheCommittedBallInHoopCalibrationIsTheCommittedMeasuresOutcome) {
  const std::string out = (std::filesystem::temp_directory_path() / ("duet_cal_committed_" + std::to_string(getpid()) + ".yaml")).string();
  const auto r = run_process({binary_path("tools/duet/duet"), "calibrate", "ball_in_hoop",
                              source_path("config/calibration/ball_in_hoop_measures.yaml"), "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::ifstream a(out), b(source_path("config/calibration/ball_in_hoop.yaml"));
  const std::string made((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string kept((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  for (const char* f : {"x_T_M", "x_task", "x_wrist_H", "x_elbow_T"})
    EXPECT_LT((read_field(made, f).vec8() - read_field(kept, f).vec8()).norm(), 1e-12) << f;
  std::filesystem::remove(out);
}

// `duet demo ball_in_hoop`: a small batch runs, writes its table, summary and plots, and counts consistently.
TEST(DemoBallInHoop, ABatchOfSubjectsWritesTheTableSummaryAndFigures) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_bih_" + std::to_string(getpid()))).string();
  const auto r = run_process({binary_path("tools/duet/duet"), "demo", "ball_in_hoop", "--subjects", "2", "--trials", "3", "--out", dir,
                              "--seed", "5"}, "", 120);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("subject   N_r   N_H   effective   accomplished"), std::string::npos) << r.out;
  for (const char* f : {"summary.json", "subjects.csv", "trials.csv", "plots.gp"}) EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::ifstream t(dir + "/trials.csv");
  std::string line;
  int rows = 0;
  std::getline(t, line);
  while (std::getline(t, line)) {
    ++rows;
    // effective = robot_role ∧ human_good (the last three columns).
    const std::string tail = line.substr(line.size() - 5);
    EXPECT_EQ(tail[4] == '1', tail[0] == '1' && tail[2] == '1') << line;
  }
  EXPECT_EQ(rows, 6);
  // The thesis's three findings beside this batch's, and the same bytes for the same seed.
  for (const char* fig : {"fig. 53:", "fig. 54:", "fig. 55:"}) EXPECT_NE(r.out.find(fig), std::string::npos) << r.out;
  const std::string again = dir + "_again";
  const auto r2 = run_process({binary_path("tools/duet/duet"), "demo", "ball_in_hoop", "--subjects", "2", "--trials", "3", "--out", again,
                               "--seed", "5"}, "", 120);
  ASSERT_EQ(r2.exit_code, 0) << r2.out << r2.err;
  const auto slurp = [](const std::string& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(slurp(dir + "/trials.csv"), slurp(again + "/trials.csv"));
  EXPECT_EQ(slurp(dir + "/subjects.csv"), slurp(again + "/subjects.csv"));
  std::filesystem::remove_all(again);
  const auto bad = run_process({binary_path("tools/duet/duet"), "demo", "ball_in_hoop", "--subjects", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--subjects"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
