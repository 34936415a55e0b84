// SPDX-License-Identifier: Apache-2.0
#pragma once
// Entry points of the `duet` verbs. Each returns the process exit status: 0 success, 1 failure of the work
// itself, 2 bad input (arguments, files, stdin lines) with one explanatory line on `err`.
#include <iosfwd>
#include <string>
#include <vector>

namespace duet::cli {

/// `duet kinematics --robot FILE [--robot FILE] | --base holonomic | --base differential --wheel-radius R
/// --track-width L`: JSON lines in, JSON lines out (see README).
int kinematics_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err);

/// `duet topic list | echo TOPIC | hz TOPIC | bw TOPIC | info TOPIC [--backend B] [--domain D] [--interface I]
/// [--peer IP] [--wait S] [--count N] [--duration S] [--json]`.
int topic_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `duet launch FILE [--host NAME | --all-hosts] [--duration S] [--bin-dir DIR] [--max-restarts N]`.
int launch_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet deploy render FILE --out DIR [...]` and `duet deploy status FILE [--wait S]`.
int deploy_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `duet demo broom [--out DIR] [--gain G] [--steps N]`.
int demo_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace duet::cli
