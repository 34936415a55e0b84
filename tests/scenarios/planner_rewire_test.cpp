// SPDX-License-Identifier: Apache-2.0
// The planner's recovery from a pair of participants left unmatched (Fast DDS 2.9 with DDS-Security does that now
// and then; see README, "Security"): a planner that hears some subsystems but never another 5 s after joining the
// domain builds its participant again. The stall itself cannot be forced, so the test makes the same picture the
// honest way — one subsystem starts 7 s late: the planner rebuilds once, naming it, then the task completes.
// Real processes (two Hoap-3 arms and the planner of pouring_two_arm), on each vendor. Domains 41, 145 (and 48, 148 for the second test).
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::testing::ChildProcess;

std::unique_ptr<ChildProcess> start(const std::string& exe, const std::string& config, int domain, const char* backend) {
  setenv("DUET_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("DUET_DDS", backend, 1);
  return std::make_unique<ChildProcess>(
      std::vector<std::string>{duet::testing::binary_path(exe), duet::testing::source_path(config)});
}

int second_domain(int domain) { return domain == 41 ? 48 : 148; }

class PlannerRewire : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(PlannerRewire, ASubsystemNeverHeardMakesThePlannerJoinAgainAndTheTaskStillCompletes) {
  const auto [backend, domain] = GetParam();
  auto left = start("components/arm/duet_arm", "config/components/hoap3/arm_left.yaml", domain, backend);
  ASSERT_TRUE(left->wait_for_output("active", 30)) << left->output();
  auto planner = start("components/planner/duet_planner", "config/planner/pouring_two_arm.yaml", domain, backend);
  ASSERT_TRUE(planner->wait_for_output("building this planner's participant again (1/3", 30)) << planner->output();
  EXPECT_NE(planner->output().find("no state from 'arm_right'"), std::string::npos) << planner->output();
  auto right = start("components/arm/duet_arm", "config/components/hoap3/arm_right.yaml", domain, backend);
  EXPECT_EQ(planner->wait(120), 0) << planner->output();
  EXPECT_NE(planner->output().find("done: all phases complete"), std::string::npos) << planner->output();
  // Heard from both after the first rebuild: no second one.
  EXPECT_EQ(planner->output().find("(2/3"), std::string::npos) << planner->output();
}

// What a participant heard is its own: a subsystem the first participant heard and the rebuilt one never does is
// unmatched just the same (a CI run: the rebuilt planner never heard arm_left again and, counting the old
// participant's sample, never rebuilt a second time). Here arm_left leaves while the planner rebuilds for
// arm_right: the new participant hears arm_right only and must rebuild again, naming arm_left.
TEST_P(PlannerRewire, ASubsystemHeardOnlyByTheOldParticipantMakesTheNewOneJoinAgain) {
  const auto [backend, domain] = GetParam();
  auto left = start("components/arm/duet_arm", "config/components/hoap3/arm_left.yaml", second_domain(domain), backend);
  ASSERT_TRUE(left->wait_for_output("active", 30)) << left->output();
  auto planner = start("components/planner/duet_planner", "config/planner/pouring_two_arm.yaml", second_domain(domain), backend);
  ASSERT_TRUE(planner->wait_for_output("building this planner's participant again (1/3", 30)) << planner->output();
  left->send_signal(SIGTERM);
  ASSERT_EQ(left->wait(30), 0) << left->output();
  auto right = start("components/arm/duet_arm", "config/components/hoap3/arm_right.yaml", second_domain(domain), backend);
  ASSERT_TRUE(planner->wait_for_output("building this planner's participant again (2/3", 30)) << planner->output();
  const std::string out = planner->output();
  const std::size_t second = out.find("(2/3");
  EXPECT_NE(out.rfind("no state from 'arm_left'", second), std::string::npos) << out;
  left = start("components/arm/duet_arm", "config/components/hoap3/arm_left.yaml", second_domain(domain), backend);
  EXPECT_EQ(planner->wait(120), 0) << planner->output();
  EXPECT_NE(planner->output().find("done: all phases complete"), std::string::npos) << planner->output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, PlannerRewire, ::testing::Values(std::make_pair("cyclonedds", 41), std::make_pair("fastdds", 145)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
