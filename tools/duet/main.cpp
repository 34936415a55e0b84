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

int dispatch(const std::string& verb, const std::vector<std::string>& args);

namespace {
constexpr const char* kUsage =
    "usage: duet <verb> [args]\n"
    "  kinematics --robot FILE [--robot FILE]     JSON lines {\"q\":[..]} -> fkm and Jacobians\n"
    "  kinematics --base holonomic|differential [--wheel-radius R --track-width L]\n"
    "  demo broom [--out DIR] [--gain G] [--steps N]   example 3.4, augmented vs prioritized, with plots\n"
    "  task event NAME --robot R [--planner P]   a named event for the running task (x_task frozen at a grasp)\n"
    "  demo ball_in_hoop [--subjects N] [--trials M] [--out DIR] [--seed S]   section 5.5.4: simulated subjects, table 7, figs. 52-55\n"
    "  demo mobile_pouring [--out DIR] [--domain D] [--backend B]   sections 4.3-4.4 over DDS, figs. 40-41\n"
    "  record -o FILE.mcap (-a | TOPIC... | --regex RE) [--compression zstd|lz4|none] [--split-size MB]\n"
    "        [--split-duration S] [--duration S] [DDS flags]   DDS traffic to MCAP, loss counted from Header.seq\n"
    "  replay FILE [--rate R] [--loop] [--start-offset S] [--topics A,B] [--remap FROM:=TO] [DDS flags]\n"
    "  bag info FILE | export FILE [--topics T] [-o OUT.jsonl] | recover FILE [-o OUT.mcap]\n"
    "  topic list | echo T | hz T | bw T | info T  [--backend fastdds|cyclonedds] [--domain D] [--interface I]\n"
    "        [--peer IP] [--identity ENCLAVE] [--wait S] [--count N] [--duration S] [--json]   (DUET_DDS, DUET_DOMAIN,\n"
    "        DUET_SECURITY as defaults; DDS flags of record, replay, view are the same)\n"
    "  launch FILE --all-hosts | --host NAME [--until-task-done] [--duration S] [--domain D] [--backend B]\n"
    "        supervise a deployment's components (a scenario: exit 0 when the planner completes its task)\n"
    "  sim FILE [--until-task-done] [--duration S] [--out DIR] [--record F.mcap] [--seed N] [--delay-ticks K] [--realtime]\n"
    "        the same components in one process on simulated time, in lockstep (deterministic; fast)\n"    "  deploy render FILE --out DIR [--bin-dir D] [--root R]   systemd units + compose files per host\n"
    "  deploy status FILE [--wait S]                  every component's health, over DDS\n"
    "  keys init KEYSTORE [--days N]                  a DDS-Security CA (identity + permissions CA)\n"
    "  keys issue KEYSTORE FILE [--days N] [--domain D]   an identity + permissions per component of a deployment\n"
    "  keys check KEYSTORE FILE [--domain D]          every enclave present, valid, signed, for the domain\n"
    "  calibrate ball_in_hoop MEASURES.yaml [-o F]    thesis algorithm C.2: tracker measures -> x_T^M, x_task, x_wrist^H\n"
    "  view [--deployment FILE] [--port 8765] [--domain D] [--backend B] [--topics REGEX] [--throttle TOPIC=HZ]\n"
    "        a Foxglove WebSocket server for every Duet topic, and the built-in 3D page on http://host:port/\n"
    "  bench latency [--seconds S] [--rate HZ]     ping-pong through Duet vs raw vendor APIs vs ddsperf\n"
    "  bench kinematics [google-benchmark flags]   fkm/Jacobians/CDTS/whole-body step vs KDL\n"
    "  bench fri [--seconds S] [--rate HZ]         the FRI driver's answer latency on loopback vs a bare UDP echo\n"
    "  bench mujoco [--seconds S] [--rounds N]     physics real-time factor vs bare mj_step; world bus vs DDS; rates\n"
    "  bench load [--robots 1,2,4,8] [--backend B]   N ASSIST-like robots on one domain: discovery, rates, latency, CPU\n";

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
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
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
  std::cerr << "duet: unknown verb '" << verb << "'\n" << kUsage;
  return 2;
}
