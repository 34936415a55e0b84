// SPDX-License-Identifier: Apache-2.0
// `duet view --deployment` reads every deployment of the repository: the hostile pass found the four chapter-5 ones
// refused (`frame_id: unknown key`: the person's file was read as an arm's).
#include <gtest/gtest.h>

#include <filesystem>

#include "duet/testing/paths.hpp"
#include "duet/view/robot_model.hpp"

namespace {

TEST(RobotModel, EveryDeploymentOfTheRepositoryLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(duet::testing::source_path("deployments"))) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    try {
      const duet::view::RobotModel m = duet::view::load_robot_model(e.path().string());
      EXPECT_FALSE(m.robot_name.empty()) << e.path();
      EXPECT_FALSE(m.subsystems.empty()) << e.path();
      for (const auto& s : m.subsystems) EXPECT_TRUE(s.is_base || s.chain.dof() > 0) << e.path() << ": " << s.instance;
    } catch (const std::exception& ex) {
      // Only a deployment without a planner may be refused (the subsystem tree is the planner's), and it says so.
      EXPECT_NE(std::string(ex.what()).find("no planner component"), std::string::npos) << e.path() << ": " << ex.what();
    }
  }
  EXPECT_GE(n, 20);
}

}  // namespace
