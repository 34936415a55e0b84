// SPDX-License-Identifier: Apache-2.0
// A binary linked from the cores alone (the planner and the physics world), for the link check: it takes the
// address of their entry points so that their objects are really linked in.
#include <cstdio>

#include "duet/physics/world.hpp"
#include "duet/plan/planner.hpp"

int main() {
  void (duet::plan::Planner::*step)(const duet::plan::Inputs&, duet::plan::Outputs&) = &duet::plan::Planner::step;
  duet::plan::PlannerSetup (*load)(const std::string&) = &duet::plan::load_planner;
  std::printf("%d %d %zu\n", step != nullptr, load != nullptr, sizeof(duet::physics::World));
  return 0;
}
