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

/// `duet launch FILE [--host NAME | --all-hosts] [--until-task-done] [--duration S] [--bin-dir DIR] [--max-restarts N]
/// [--domain D] [--backend B]` (the last two override the deployment's, for tests and side-by-side runs).
int launch_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet deploy render FILE --out DIR [...]` and `duet deploy status FILE [--wait S]`.
/// `duet keys init|issue|check`: DDS-Security keystores and the per-component permissions of a deployment.
int keys_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `duet calibrate ball_in_hoop MEASURES.yaml [-o FILE]`: the thesis's algorithm C.2 (appendix C.3).
int calibrate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet task event NAME --robot R [--planner P]`: a named event for a running task.
int task_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

int deploy_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `duet demo broom [--out DIR] [--gain G] [--steps N]` | `duet demo mobile_pouring [--out DIR] [--domain D] [--backend B]`.
int demo_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `duet record -o FILE.mcap (-a | TOPIC... | --regex RE) [--compression zstd|lz4|none] [--split-size MB]
/// [--split-duration S] [--duration S] [--flush-period S] [DDS flags]`.
int record_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet replay FILE [--rate R] [--loop] [--start-offset S] [--topics A,B] [--remap FROM:=TO] [DDS flags]`.
int replay_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet view`: the Foxglove WebSocket bridge (libs/view).
int view_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// `duet bag info FILE | export FILE [--topics T] [-o OUT.jsonl] | recover FILE [-o OUT.mcap]`.
int bag_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace duet::cli
