// SPDX-License-Identifier: Apache-2.0
#pragma once
// The report of the mobile pouring task (sections 4.3–4.4): samples of the running task as observed on DDS,
// per-phase summaries, and the figures — the top view of the base and person paths (like figure 40) and the
// absolute/relative position responses against their references (like figure 41).
#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace duet::scen {

struct PouringSample {
  double t{0};                    ///< s since the planner's first status
  int phase{0};
  double base_x{0}, base_y{0}, base_phi{0};
  double hand_x{0}, hand_y{0};    ///< the person's tracked hand (top view)
  Eigen::Vector3d p_a{Eigen::Vector3d::Zero()};      ///< absolute position in the world
  Eigen::Vector3d p_a_ref{Eigen::Vector3d::Constant(NAN)};  ///< its reference (NaN outside reaching)
  Eigen::Vector3d p_r{Eigen::Vector3d::Zero()};      ///< relative position (in hand 2's frame)
  Eigen::Vector3d p_r_ref{Eigen::Vector3d::Constant(NAN)};
  double e_a{NAN}, e_r{NAN};      ///< error norms of the first two primitives of the phase
};

struct PhaseSummary {
  std::string name;
  double start_s{0}, end_s{0};
  std::vector<std::pair<std::string, double>> final_errors;  ///< primitive name → error norm at the phase's end
};

/// Writes dir/mobile_pouring.csv, dir/phases.csv and the figures; returns the files written.
std::vector<std::string> write_pouring_report(const std::vector<PouringSample>& samples,
                                              const std::vector<PhaseSummary>& phases, const std::string& dir);

}  // namespace duet::scen
