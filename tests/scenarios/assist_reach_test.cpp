// SPDX-License-Identifier: Apache-2.0
// Whole-body scenario on one machine, one command: the ASSIST-like robot's base, torso and arms and the planner
// (on the other vendor) — `duet launch deployments/assist_reach.yaml --all-hosts --until-task-done` returns 0
// when the 17-DOF task completes. Domain 219.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "lockstep.hpp"

namespace {

TEST(AssistReach, WholeBodyTaskCompletesFromPublishedStatesOnly_Corollary4_1) {
  std::ifstream in(duet::testing::source_path("deployments/assist_reach.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("domain: 44"), 10, "domain: 219");
  std::size_t at;
  while ((at = text.find("../config/")) != std::string::npos) text.replace(at, 10, duet::testing::source_path("config/"));
  const std::string dir = (std::filesystem::temp_directory_path() / ("duet_assist_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir + "/deployments");
  std::ofstream(dir + "/deployments/assist_reach.yaml") << text;
  const auto r = duet::testing::run_process({duet::testing::binary_path("tools/duet/duet"), "launch",
                                             dir + "/deployments/assist_reach.yaml", "--all-hosts", "--until-task-done"},
                                            "", 240);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 'carry forward' done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("task done"), std::string::npos) << r.out;
  duet::testing::expect_lockstep_agrees(duet::testing::source_path("deployments/assist_reach.yaml"), r.out, "assist_reach");
  std::filesystem::remove_all(dir);
}

}  // namespace
