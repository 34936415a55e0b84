// SPDX-License-Identifier: Apache-2.0
// Scenarios balloon (ex. 3.8) and pouring_two_arm (ex. 3.9) on the two Hoap-3 arms, and handover (ex. 4.2) on
// the ASSIST-like robot following a walking person — each one command, `duet launch deployments/<name>.yaml
// --all-hosts --until-task-done`, on both vendors: the task completes (every phase within its tolerance).
// Domains 56-59, 76-77.
#include <gtest/gtest.h>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "lockstep.hpp"

namespace {

struct Case {
  const char* deployment;
  const char* backend;
  int domain;
  std::vector<const char*> phases;
};

class Scenario : public ::testing::TestWithParam<Case> {};

TEST_P(Scenario, CompletesEveryPhaseOverDds) {
  const Case c = GetParam();
  const auto r = duet::testing::run_process(
      {duet::testing::binary_path("tools/duet/duet"), "launch", duet::testing::source_path(std::string("deployments/") + c.deployment + ".yaml"),
       "--all-hosts", "--until-task-done", "--domain", std::to_string(c.domain), "--backend", c.backend},
      "", 240);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* p : c.phases) EXPECT_NE(r.out.find(std::string("phase '") + p + "' done"), std::string::npos) << p << '\n' << r.out;
  EXPECT_NE(r.out.find("task done"), std::string::npos) << r.out;
  // The same deployment under duet sim completes the same phases, within the same tolerances (issue #12).
  duet::testing::expect_lockstep_agrees(duet::testing::source_path(std::string("deployments/") + c.deployment + ".yaml"), r.out,
                                        std::string(c.deployment) + "_" + c.backend);
}

INSTANTIATE_TEST_SUITE_P(
    Thesis, Scenario,
    ::testing::Values(Case{"balloon", "cyclonedds", 56, {"close the arms", "lift the balloon"}},
                      Case{"balloon", "fastdds", 57, {"close the arms", "lift the balloon"}},
                      Case{"pouring_two_arm", "cyclonedds", 58, {"bring the hands closer", "pour"}},
                      Case{"pouring_two_arm", "fastdds", 59, {"bring the hands closer", "pour"}},
                      Case{"handover", "cyclonedds", 76, {"hand over"}},
                      Case{"handover", "fastdds", 77, {"hand over"}}),
    [](const auto& i) { return std::string(i.param.deployment) + "_" + i.param.backend; });

}  // namespace
