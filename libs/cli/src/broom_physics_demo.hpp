// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <ostream>
#include <string>

namespace duet::cli {

struct BroomPhysicsOptions {
  std::string source_dir;   ///< where deployments/broom_mujoco_*.yaml are
  std::string out_dir{"out/broom_mujoco"};
  int domain{-1};           ///< < 0: the deployments' own (augmented, prioritized); else this and this + 1
  std::string backend;      ///< empty: the deployments'
  double timeout_s{120};
};

/// `duet demo broom --physics mujoco`: both laws' deployments under MuJoCo, one after the other, watched over DDS
/// (the broom's Wrench and the planner's TaskStatus); writes per-law CSVs, summary.json and the plots. Returns 0
/// when both tasks completed.
int broom_physics_demo(const BroomPhysicsOptions& o, std::ostream& out);

}  // namespace duet::cli
