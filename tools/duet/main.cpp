// SPDX-License-Identifier: Apache-2.0
// `duet` — one command with verbs, like `git` or `ros2`. Only dispatch lives here; the verbs are in libs/cli.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "duet/cli/commands.hpp"

namespace {
constexpr const char* kUsage =
    "usage: duet <verb> [args]\n"
    "  kinematics --robot FILE [--robot FILE]     JSON lines {\"q\":[..]} -> fkm and Jacobians\n"
    "  kinematics --base holonomic|differential [--wheel-radius R --track-width L]\n"
    "  demo broom [--out DIR] [--gain G] [--steps N]   example 3.4, augmented vs prioritized, with plots\n"
    "  topic list | echo T | hz T | bw T | info T  [--backend fastdds|cyclonedds] [--domain D] [--interface I]\n"
    "        [--peer IP] [--wait S] [--count N] [--duration S] [--json]   (DUET_DDS, DUET_DOMAIN as defaults)\n"
    "  bench latency [--seconds S] [--rate HZ]     ping-pong through Duet vs raw vendor APIs vs ddsperf\n"
    "  bench kinematics [google-benchmark flags]   fkm/Jacobians/CDTS/whole-body step vs KDL\n";
}

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string verb = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (verb == "kinematics") return duet::cli::kinematics_command(args, std::cin, std::cout, std::cerr);
  if (verb == "demo") return duet::cli::demo_command(args, std::cout, std::cerr);
  if (verb == "topic") return duet::cli::topic_command(args, std::cout, std::cerr);
  if (verb == "bench") return run_bench(args);
  std::cerr << "duet: unknown verb '" << verb << "'\n" << kUsage;
  return 2;
}
