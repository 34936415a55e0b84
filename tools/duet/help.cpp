// SPDX-License-Identifier: Apache-2.0
#include "help.hpp"

#include <string_view>

namespace duet::tool {
namespace {

struct Verb {
  const char* group;
  const char* name;      // "demo broom"
  const char* synopsis;  // its arguments and options
  const char* what;
  const char* example;
};

// DDS flags shared by every verb that joins a domain.
constexpr const char* kDds = "[--backend fastdds|cyclonedds] [--domain D] [--interface I] [--peer IP] [--identity ENCLAVE]";

const Verb kVerbs[] = {
    {"model", "kinematics", "--robot FILE [--robot FILE] | --base holonomic|differential [--wheel-radius R --track-width L]",
     "JSON lines {\"q\":[..]} on stdin -> fkm, pose Jacobian, for two robots x_r, x_a and their Jacobians, on stdout",
     "echo '{\"q\":[0,0.5,0,-1,0,0.5,0]}' | duet kinematics --robot config/robots/kuka_lwr4.yaml"},
    {"model", "calibrate ball_in_hoop", "MEASURES.yaml [-o CALIBRATION.yaml]",
     "thesis algorithm C.2: the motion tracker's five measures -> x_T^M, x_task, x_wrist^H",
     "duet calibrate ball_in_hoop config/calibration/ball_in_hoop_measures.yaml -o out/calibration.yaml"},
    {"run", "demo mobile_pouring", "[--out DIR] [--domain D] [--backend B]",
     "sections 4.3-4.4 (table 4) over DDS on this machine: six processes, plots of figs. 40-41",
     "duet demo mobile_pouring --out out/mobile_pouring"},
    {"run", "demo broom", "[--out DIR] [--gain G] [--steps N] [--physics mujoco]",
     "examples 3.4-3.5: augmented vs prioritized laws on the two-arm broom, with plots",
     "duet demo broom --out out/broom"},
    {"run", "demo ball_in_hoop", "[--subjects N] [--trials M] [--out DIR] [--seed S]",
     "section 5.5.4: simulated subjects, table 7, figs. 52-55", "duet demo ball_in_hoop --subjects 5 --trials 10"},
    {"run", "launch", "FILE --all-hosts | --host NAME [--until-task-done] [--duration S] [--domain D] [--backend B] [--keystore DIR] "
                      "[--max-restarts N] [--up-timeout S] [--bin-dir DIR]",
     "supervise a deployment's components in dependency order (a scenario: exit 0 when the planner completes its task)",
     "duet launch deployments/kuka_setpoint.yaml --all-hosts --until-task-done"},
    {"run", "sim", "FILE [--until-task-done] [--duration S] [--out DIR] [--record F.mcap] [--seed N] [--delay-ticks K] [--realtime] "
                   "[--event T:NAME]... [--domain D] [--backend B]",
     "the same components in one process on simulated time, in lockstep (deterministic, fast)",
     "duet sim deployments/mobile_pouring.yaml --out out/sim"},
    {"run", "task event", "NAME --robot R [--planner P] [--timeout S] " "[DDS flags]",
     "a named event for the running task (x_task frozen at a grasp)", "duet task event grasp --robot hoap3"},
    {"run", "deploy render", "FILE --out DIR [--bin-dir D] [--root R]", "systemd units and compose files per host",
     "duet deploy render deployments/assist_components.yaml --out out/deploy"},
    {"run", "deploy status", "FILE [--wait S]", "every component's health, over DDS",
     "duet deploy status deployments/assist_components.yaml"},
    {"observe", "topic", "list | echo T | hz T | bw T | info T [--wait S] [--count N] [--duration S] [--json] [DDS flags]",
     "what is on the domain, either vendor", "duet topic hz duet/kuka/arm/state"},
    {"observe", "view", "[--deployment FILE] [--port 8765] [--bind ADDR] [--allow-origin URL] [--token T] [--max-clients N] "
                        "[--topics REGEX] [--throttle TOPIC=HZ] [--www DIR] [DDS flags]",
     "a Foxglove WebSocket server for every Duet topic and the built-in 3D page on http://127.0.0.1:8765/",
     "duet view --deployment deployments/mobile_pouring.yaml"},
    {"record", "record", "-o FILE.mcap (-a | TOPIC... | --regex RE) [--compression zstd|lz4|none] [--split-size MB] "
                         "[--split-duration S] [--duration S] [DDS flags]",
     "DDS traffic to MCAP as received, loss counted from Header.seq", "duet record -a -o run.mcap"},
    {"record", "replay", "FILE [--rate R] [--loop] [--start-offset S] [--topics A,B] [--remap FROM:=TO] [DDS flags]",
     "a recording back onto the wire with its timing", "duet replay run.mcap --rate 0.5"},
    {"record", "bag", "info FILE | export FILE [--topics T] [-o OUT.jsonl] | recover FILE [-o OUT.mcap]",
     "what a recording holds; its samples as JSON lines; a damaged file read past", "duet bag export run.mcap -o run.jsonl"},
    {"secure", "keys init", "KEYSTORE [--days N]", "a DDS-Security CA (identity and permissions CA)", "duet keys init out/keystore"},
    {"secure", "keys issue", "KEYSTORE FILE [--days N] [--domain D]", "an identity and permissions per component of a deployment",
     "duet keys issue out/keystore deployments/assist_reach_secure.yaml"},
    {"secure", "keys check", "KEYSTORE FILE [--domain D]", "every enclave present, of this keystore's CA, valid, signed, for the domain",
     "duet keys check out/keystore deployments/assist_reach_secure.yaml"},
    {"measure", "bench latency", "[--seconds S] [--rate HZ]", "state -> command ping-pong through Duet vs the raw vendor APIs vs ddsperf",
     "duet bench latency --seconds 10"},
    {"measure", "bench kinematics", "[google-benchmark flags]", "fkm, Jacobians, CDTS and the whole-body step vs KDL",
     "duet bench kinematics"},
    {"measure", "bench components", "[--seconds S]", "the components' loop rates and periods, over DDS", "duet bench components"},
    {"measure", "bench record", "[--seconds S] [--rates R,...]", "the recorder's throughput and loss", "duet bench record"},
    {"measure", "bench fri", "[--seconds S] [--rate HZ]", "the FRI driver's answer latency vs a bare UDP echo", "duet bench fri"},
    {"measure", "bench mujoco", "[--seconds S] [--rounds N]", "physics real-time factor vs bare mj_step; world bus vs DDS",
     "duet bench mujoco"},
    {"measure", "bench load", "[--robots 1,2,4,8] [--backend B]", "N ASSIST-like robots on one domain: discovery, rates, latency, CPU",
     "duet bench load --robots 1,2"},
};

constexpr const char* kGroups[][2] = {{"model", "Model: kinematics from the command line, calibration"},
                                      {"run", "Run: demos, deployments, simulated time, task events"},
                                      {"observe", "Observe: what is on the wire, live"},
                                      {"record", "Record: MCAP recordings"},
                                      {"secure", "Secure: DDS-Security keystores"},
                                      {"measure", "Measure: benchmarks"}};

}  // namespace

void print_overview(std::ostream& out) {
  out << "usage: duet <verb> [args]      duet help <verb> shows its options and an example\n";
  for (const auto& [group, title] : kGroups) {
    out << '\n' << title << '\n';
    for (const Verb& v : kVerbs)
      if (std::string_view(v.group) == group) {
        std::string name = v.name;
        name.resize(std::max<std::size_t>(name.size(), 24), ' ');
        out << "  " << name << v.what << '\n';
      }
  }
  out << "\nDDS flags (every verb that joins a domain): " << kDds
      << "\n(defaults from DUET_DDS, DUET_DOMAIN, DUET_INTERFACE, DUET_PEERS, DUET_SECURITY)\n";
}

bool print_verb_help(const std::vector<std::string>& words, std::ostream& out) {
  const std::string one = words.empty() ? "" : words[0], two = words.size() > 1 ? one + " " + words[1] : one;
  bool any = false;
  for (const Verb& v : kVerbs) {
    const bool match = v.name == two || v.name == one || (words.size() == 1 && std::string_view(v.name).starts_with(one + " "));
    if (!match) continue;
    out << (any ? "\n" : "") << "duet " << v.name << ' ' << v.synopsis << "\n  " << v.what << "\n  example: " << v.example << '\n';
    any = true;
  }
  if (any) out << "\nDDS flags: " << kDds << '\n';
  return any;
}

}  // namespace duet::tool
