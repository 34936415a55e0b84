// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reports of the scenarios: a folder, CSV files, and a gnuplot script that turns them into PNG figures.
#include <string>
#include <vector>

namespace duet::scen {

/// Creates `dir` (and parents). Throws duet::Error naming the folder.
void make_report_dir(const std::string& dir);

/// Writes `script` to dir/script_name and, when gnuplot is installed, runs it with the variable `dir` set;
/// returns the script's path followed by those of the `pngs` it produced (gnuplot missing or failing: the
/// script only, so the user can run it elsewhere).
std::vector<std::string> plot_with_gnuplot(const std::string& dir, const std::string& script_name, const char* script,
                                           const std::vector<std::string>& pngs);

}  // namespace duet::scen
