// SPDX-License-Identifier: Apache-2.0
// Scenario mobile_pouring (sections 4.3–4.4, table 4) end to end, one command — README command 1's demo:
// differential base, 2-DOF torso, two Hoap-3 arms, a walking person and the planner as six processes over DDS.
// Asserted: the task completes; the reaching phase ends at the spot defined relative to the person where the
// person stopped (not where they stood first: the robot followed them with no change to the task); the final
// errors are below the task's tolerances; the report and the figures are written. On each vendor, and with the
// planner on Fast DDS while the subsystems use Cyclone DDS. Domains 60-62.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "lockstep.hpp"

namespace {

struct Case {
  const char* name;
  int domain;
  const char* backend;  // all components; "" = the deployment's, with the planner moved to fastdds
};

std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell == "nan" ? NAN : std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class MobilePouring : public ::testing::TestWithParam<Case> {};

TEST_P(MobilePouring, RobotFollowsThePersonThenPours_Table4) {
  const Case c = GetParam();
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_pouring_" + std::string(c.name) + "_" +
                                                                      std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  std::string deployment = duet::testing::source_path("deployments/mobile_pouring.yaml");
  if (std::string(c.backend).empty()) {  // planner on the other vendor than the subsystems
    std::ifstream in(deployment);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string planner = "restart: \"no\"}";
    ASSERT_NE(text.find(planner), std::string::npos);
    text.replace(text.find(planner), planner.size(), "restart: \"no\", backend: fastdds}");
    std::size_t at;
    while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, duet::testing::source_path("config/"));
    deployment = dir + "/mobile_pouring.yaml";
    std::ofstream(deployment) << text;
  }
  std::vector<std::string> argv = {duet::testing::binary_path("tools/duet/duet"), "demo", "mobile_pouring", "--out", dir,
                                   "--deployment", deployment, "--domain", std::to_string(c.domain), "--timeout", "240"};
  if (std::string(c.backend).size()) argv.insert(argv.end(), {"--backend", c.backend});
  const auto r = duet::testing::run_process(argv, "", 300);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 2 'filling the glass' started"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Result: task complete"), std::string::npos) << r.out;

  const auto rows = read_csv(dir + "/mobile_pouring.csv");
  ASSERT_GT(rows.size(), 100u);
  // Columns: 0 t, 1 phase, 2-4 base, 5-6 hand, 7-9 p_a, 10-12 p_a ref, 13-15 p_r, 16-18 p_r ref, 19 e_a, 20 e_r.
  const auto& first = rows.front();
  std::size_t last_reach = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i][1] == 0) last_reach = i;
  const auto& end = rows[last_reach];
  // The person moved (0.85 m), and the spot with them; the absolute position ended at the final spot.
  const double person_moved = std::hypot(end[5] - first[5], end[6] - first[6]);
  EXPECT_GT(person_moved, 0.7);
  const double spot_moved = std::hypot(end[10] - first[10], end[11] - first[11]);
  EXPECT_NEAR(spot_moved, person_moved, 0.05);
  const double at_spot = std::sqrt(std::pow(end[7] - end[10], 2) + std::pow(end[8] - end[11], 2) + std::pow(end[9] - end[12], 2));
  EXPECT_LT(at_spot, 0.01) << "reaching tolerance";
  // The base drove: it ends well past where the first spot was (x 1.7 m), i.e. it followed the person.
  EXPECT_GT(end[2], first[10] + 0.2);
  EXPECT_LT(end[20], 0.01);
  // Filling the glass ended within its tolerance (2 mm on the relative dual position).
  EXPECT_LT(rows.back()[19], 0.002 + 1e-9);
  EXPECT_EQ(rows.back()[1], 1);
  for (const char* f : {"phases.csv", "mobile_pouring.gp", "launch.log"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  {  // the planner's own log, in launch.log, against the lockstep run (issue #12)
    std::ifstream log(dir + "/launch.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    duet::testing::expect_lockstep_agrees(duet::testing::source_path("deployments/mobile_pouring.yaml"), text,
                                          std::string("mobile_pouring_") + c.name);
  }
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (const char* f : {"fig40_top_view.png", "fig41_position_responses.png"})
      EXPECT_GT(std::filesystem::file_size(dir + "/" + f), 10000u) << f;
  }
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, MobilePouring,
                         ::testing::Values(Case{"cyclone", 60, "cyclonedds"}, Case{"fastdds", 61, "fastdds"},
                                           Case{"planner_on_fastdds", 62, ""}),
                         [](const auto& i) { return std::string(i.param.name); });

}  // namespace
