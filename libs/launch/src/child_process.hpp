// SPDX-License-Identifier: Apache-2.0
#pragma once
// A child of `duet launch` (a component or a host service such as RouDi): its own process group, ended with its
// supervisor, stdout and stderr into one non-blocking pipe that the supervisor prefixes line by line.
#include <sys/types.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace duet::launch::detail {

/// Starts argv[0] (a path, else looked up in PATH) with `env` added to this environment. Returns its pid; `fd` is
/// the read end of its output. Throws duet::Error when the process cannot be made.
pid_t spawn_child(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env, int& fd);

/// How a child ended, from its wait status: "exited with status N" or "was killed by signal N".
std::string how_it_ended(int wait_status);

/// Moves what the child wrote since the last call to `out`, each complete line prefixed "[name] "; closes `fd`
/// (sets it to -1) at end of file. `partial` keeps an unfinished line between calls.
void pump_lines(int& fd, std::string& partial, const std::string& name, std::ostream& out);

}  // namespace duet::launch::detail
