// SPDX-License-Identifier: Apache-2.0
#pragma once
// Scenario runs under `duet sim` (issue #12): the lockstep run of a deployment, the phases it reports done with
// their final errors, and the check that a DDS run of the same deployment agrees (same phases completed, in
// order; each phase that ends on its tolerance ended within it in both runs).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "duet/plan/setup.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace duet::testing {

struct PhaseDone {
  std::string name;
  double error{0};
};

/// "phase 'NAME' done in T s, error E" lines, in order (the planner's own log line, in either mode's output).
inline std::vector<PhaseDone> phases_done(const std::string& log) {
  std::vector<PhaseDone> v;
  static const std::regex re("phase '([^']*)' done in [0-9.]+ s, error ([0-9.eE+-]+|nan|inf)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back({(*it)[1].str(), std::stod((*it)[2].str())});
  return v;
}

struct SimRun {
  ProcessResult process;
  std::string out_dir;
  std::vector<PhaseDone> phases;
  std::vector<std::vector<std::string>> status;  ///< CSV rows of the planner's TaskStatus, header first
};

inline std::vector<std::vector<std::string>> read_status_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// `duet sim DEPLOYMENT --until-task-done --out DIR [extra...]`.
inline SimRun run_sim(const std::string& deployment, const std::string& tag, const std::vector<std::string>& extra = {}) {
  SimRun r;
  r.out_dir = (std::filesystem::temp_directory_path() / ("duet_sim_" + tag + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(r.out_dir);
  std::vector<std::string> argv = {binary_path("tools/duet/duet"), "sim", deployment, "--until-task-done", "--out", r.out_dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  r.process = run_process(argv, "", 120);
  r.phases = phases_done(r.process.out);
  r.status = read_status_csv(r.out_dir + "/planner_status.csv");
  return r;
}

/// The planner file a deployment names (the component of kind planner).
inline std::string planner_of(const std::string& deployment) {
  std::ifstream in(deployment);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::smatch m;
  EXPECT_TRUE(std::regex_search(text, m, std::regex("kind: planner, config: ([^,}]+)"))) << deployment;
  return (std::filesystem::path(deployment).parent_path() / m[1].str()).string();
}

/// The DDS run's output and the lockstep run agree: the same phases completed in the same order, and each phase
/// that ends on its tolerance (not a timed one) ended within it in both.
inline void expect_lockstep_agrees(const std::string& deployment, const std::string& dds_output, const std::string& tag) {
  const SimRun sim = run_sim(deployment, tag);
  ASSERT_EQ(sim.process.exit_code, 0) << sim.process.out << sim.process.err;
  const auto dds = phases_done(dds_output);
  const plan::PlannerSetup setup = plan::load_planner(planner_of(deployment));
  ASSERT_EQ(sim.phases.size(), static_cast<std::size_t>(setup.task.phases_size())) << sim.process.out;
  ASSERT_EQ(dds.size(), sim.phases.size()) << dds_output;
  for (std::size_t i = 0; i < dds.size(); ++i) {
    EXPECT_EQ(dds[i].name, sim.phases[i].name);
    const auto& ph = setup.task.phases(static_cast<int>(i));
    if (ph.duration_s() > 0) continue;
    // A phase that ends on a condition (chapter 5's δ_stop) reports that condition's error.
    const double tol = ph.has_until() ? ph.until().below() : ph.tolerance() > 0 ? ph.tolerance() : 1e-3;
    EXPECT_LT(sim.phases[i].error, tol) << "lockstep, phase " << sim.phases[i].name;
    EXPECT_LT(dds[i].error, tol) << "DDS, phase " << dds[i].name;
  }
  std::filesystem::remove_all(sim.out_dir);
}

}  // namespace duet::testing
