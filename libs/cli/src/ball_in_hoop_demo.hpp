// SPDX-License-Identifier: Apache-2.0
#pragma once
// `duet demo ball_in_hoop --subjects N --trials M --out DIR` (thesis §5.5.4.1): a batch of simulated subjects, each
// with its own FES response, runs the ball-in-the-hoop deployment under `duet sim` M times; every trial is recorded
// (MCAP), read back and scored with table 7; the report gives per subject N_r, N_H, effective cooperations and
// accomplished tasks (figs. 53–54), both success rates of fig. 55, and one trial's time responses (fig. 52).
#include <cstdint>
#include <iosfwd>
#include <string>

namespace duet::cli {

struct BallInHoopBatchOptions {
  int subjects{5};
  int trials{10};
  std::string out_dir{"out/ball_in_hoop"};
  std::uint32_t seed{1};
  std::string source_dir;  ///< the repository (deployments/, config/)
};

/// Returns 0 when every trial ran (whatever its score); throws ConfigError for bad options.
int ball_in_hoop_demo(const BallInHoopBatchOptions& o, std::ostream& out);

}  // namespace duet::cli
