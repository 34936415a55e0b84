// SPDX-License-Identifier: Apache-2.0
// `duet` — one command with verbs, like `git` or `ros2`. Only dispatch lives here; the verbs are in libs/cli.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "duet/cli/commands.hpp"
#include "duet/lockstep/simulation.hpp"
#include "help.hpp"

int dispatch(const std::string& verb, const std::vector<std::string>& args);

namespace {
// `duet bench <what>` runs the benchmark binary duet_bench_<what>, found beside this binary (installed) or in
// the build tree (bench/), else on the PATH. Benchmarks are separate binaries so that `duet` itself does not
// link the raw vendor baselines.
int run_bench(const std::vector<std::string>& args) {
  if (args.empty() || (args[0] != "latency" && args[0] != "kinematics" && args[0] != "components" && args[0] != "record" &&
                        args[0] != "fri" && args[0] != "mujoco" && args[0] != "load")) {
    std::cerr << "duet bench: expected latency, kinematics, components, record, fri, mujoco or load\n";
    return 2;
  }
  const std::string exe = "duet_bench_" + args[0];
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  std::string path = exe;
  for (const auto& p : {self / exe, self / ".." / ".." / "bench" / exe})
    if (std::filesystem::exists(p)) path = p.string();
  std::vector<char*> argv = {path.data()};
  std::vector<std::string> rest(args.begin() + 1, args.end());
  for (auto& a : rest) argv.push_back(a.data());
  argv.push_back(nullptr);
  execvp(argv[0], argv.data());
  std::cerr << "duet bench: cannot run " << exe << " (build with -DDUET_BUILD_BENCH=ON)\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    duet::tool::print_overview(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  if (std::string(argv[1]) == "help") {
    const std::vector<std::string> words(argv + 2, argv + argc);
    if (words.empty()) {
      duet::tool::print_overview(std::cout);
      return 0;
    }
    if (duet::tool::print_verb_help(words, std::cout)) return 0;
    std::cerr << "duet help: no verb '" << words[0] << "' (duet --help lists them)\n";
    return 2;
  }
  const std::string verb = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  const int rc = dispatch(verb, args);
  // The final flush is checked for every verb: output lost to a full disk or a closed pipe is a failure.
  std::cout.flush();
  if (!std::cout && rc == 0) {  // (a failing verb has said why already)
    std::cerr << "duet " << verb << ": writing stdout failed: " << std::strerror(errno) << '\n';
    return 1;
  }
  return rc;
}

int dispatch(const std::string& verb, const std::vector<std::string>& args) {
  if (verb == "kinematics") return duet::cli::kinematics_command(args, std::cin, std::cout, std::cerr);
  if (verb == "demo") return duet::cli::demo_command(args, std::cout, std::cerr);
  if (verb == "record") return duet::cli::record_command(args, std::cout, std::cerr);
  if (verb == "replay") return duet::cli::replay_command(args, std::cout, std::cerr);
  if (verb == "view") return duet::cli::view_command(args, std::cout, std::cerr);
  if (verb == "bag") return duet::cli::bag_command(args, std::cout, std::cerr);
  if (verb == "topic") return duet::cli::topic_command(args, std::cout, std::cerr);
  if (verb == "bench") return run_bench(args);
  if (verb == "launch") return duet::cli::launch_command(args, std::cout, std::cerr);
  if (verb == "sim") return duet::lockstep::sim_command(args, std::cout, std::cerr);
  if (verb == "deploy") return duet::cli::deploy_command(args, std::cout, std::cerr);
  if (verb == "keys") return duet::cli::keys_command(args, std::cout, std::cerr);
  if (verb == "calibrate") return duet::cli::calibrate_command(args, std::cout, std::cerr);
  if (verb == "task") return duet::cli::task_command(args, std::cout, std::cerr);
  std::cerr << "duet: unknown verb '" << verb << "'\n";
  duet::tool::print_overview(std::cerr);
  return 2;
}
