// SPDX-License-Identifier: Apache-2.0
// duet bench components — runs components as real processes and reports, from their health topics, the loop
// rate and period jitter they achieve on this machine.
//   duet_bench_components [--set arm|assist] [--seconds S] [--domain D] [--backend fastdds|cyclonedds]
//                         [--planner CONFIG [--triggers states,timer]]
//                         [--transport udp|shm] [--realtime off|on] [--hog N] [--matrix 1] [--timeline 1]
// With --triggers, the same set runs once per planner trigger (issue #12: the event-driven cycle beside the
// timer-driven one in one run), each on its own domain, and a table compares them.
// --transport shm: shared memory between the processes (DUET_SHARED_MEMORY=1; RouDi started for Cyclone DDS if none
// runs). --realtime on: every component and the planner under SCHED_FIFO (arms, torso, base 50, planner 49) with
// memory locked (docs/realtime.md). --hog N: N busy loops at the components' niceness during the run.
// --matrix 1 (with --planner): every combination of vendor, transport, trigger, real-time settings and load, one
// child run each, then one table — and the floor beside it: each vendor's raw round trip (duet bench latency).
// --timeline 1 (with --planner): the planner records each cycle (DUET_PLANNER_TIMELINE) and the bench prints where
// arm_left's state -> command time goes, segment by segment.
// arm: one LWR 4 arm at 1 kHz. assist: the ASSIST-like robot's base, torso and two arms, all at 1 kHz together.
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../common/loopback.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/launch/roudi_service.hpp"
#include "duet/mw/participant.hpp"

namespace {

pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  const pid_t pid = fork();
  if (pid == 0) {
    // Children start under the default policy whatever the bench runs under (its reader may be SCHED_FIFO): a
    // component applies its own `realtime:` section, and a busy loop under SCHED_FIFO would starve the machine.
    sched_param sp{};
    sched_setscheduler(0, SCHED_OTHER, &sp);
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    FILE* f = std::freopen("/dev/null", "w", stderr);
    (void)f;
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}

// A copy of the component or planner file at `path` in a temporary file: its relative `robot:` and `task:` paths made
// absolute, the top-level keys of `replace` dropped and given again with their new values.
std::string rewritten(const std::string& path, const std::vector<std::pair<std::string, std::string>>& replace,
                      const std::string& tag) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::string dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("duet_bench_" + tag + "_" + std::filesystem::path(path).stem().string() + "_" + std::to_string(getpid()) + ".yaml"))
                              .string();
  std::ofstream o(out);
  for (std::string line; std::getline(in, line);) {
    bool dropped = false;
    for (const auto& [k, v] : replace) dropped = dropped || line.rfind(k + ":", 0) == 0;
    if (dropped) continue;
    for (const char* key : {"task: ", "robot: "}) {
      const std::string k = key;
      if (line.rfind(k, 0) == 0 && line.size() > k.size() && line[k.size()] != '/') line = k + dir + "/" + line.substr(k.size());
    }
    o << line << '\n';
  }
  for (const auto& [k, v] : replace) o << k << ": " << v << '\n';
  return out;
}

std::string planner_with_trigger(const std::string& path, const std::string& trigger) {
  return rewritten(path, {{"trigger", trigger}}, "planner_" + trigger);
}

// The real-time settings of docs/realtime.md: the 1 kHz loops at priority 50, the planner a step below.
constexpr const char* kRealtimeComponent = "{policy: fifo, priority: 50, lock_memory: true, prefault_stack_kb: 256}";
constexpr const char* kRealtimePlanner = "{policy: fifo, priority: 51, lock_memory: true, cpus: [1]}";

// One line of the matrix: what the child run printed for the end-to-end latency and the planner's compute time.
struct MatrixRow {
  std::string vendor, transport, trigger, realtime, load, e2e, compute;
};

// A run of this binary as a child; returns its stdout.
std::string run_child(const std::string& cmd) {
  FILE* f = popen(cmd.c_str(), "r");
  std::string all;
  char buf[4096];
  while (f && std::fgets(buf, sizeof buf, f)) all += buf;
  if (f) pclose(f);
  return all;
}

std::string after_p50(const std::string& all, const std::string& prefix) {
  std::istringstream in(all);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0 && line.find(": p50") != std::string::npos) return line.substr(line.find(": p50") + 2);
  return "n/a";
}

// Every combination, one child run each (its own domain), then the floor: the vendors' raw round trips.
int matrix(const char* self, const std::string& planner, int seconds, int domain) {
  std::vector<MatrixRow> rows;
  int k = 0;
  for (const char* vendor : {"cyclonedds", "fastdds"})
    for (const char* transport : {"udp", "shm"})
      for (const char* trigger : {"states", "timer"})
        for (const char* rt : {"off", "on"})
          for (const char* load : {"quiet", "hog"}) {
            const std::string pl = planner_with_trigger(planner, trigger);
            const std::string cmd = std::string(self) + " --backend " + vendor + " --transport " + transport + " --realtime " + rt +
                                    " --hog " + (std::string(load) == "hog" ? "2" : "0") + " --seconds " + std::to_string(seconds) +
                                    " --planner " + pl + " --domain " + std::to_string(domain + k++ % 8);
            std::fprintf(stderr, "[bench] %s %s %s realtime %s %s\n", vendor, transport, trigger, rt, load);
            const std::string out = run_child(cmd);
            std::filesystem::remove(pl);
            rows.push_back({vendor, transport, trigger, rt, load, after_p50(out, "end to end"), after_p50(out, "planner compute")});
          }
  std::printf("\nState -> command, arm_left state stamp -> its command received beside the arm (ASSIST set, 1 kHz, %d s each):\n", seconds);
  std::printf("%-11s %-5s %-7s %-9s %-6s %s", "vendor", "link", "trigger", "realtime", "load", "end to end\n");
  for (const MatrixRow& r : rows)
    std::printf("%-11s %-5s %-7s %-9s %-6s %s   (planner compute %s)\n", r.vendor.c_str(), r.transport.c_str(), r.trigger.c_str(),
                r.realtime.c_str(), r.load.c_str(), r.e2e.substr(0, r.e2e.find('\n')).c_str(),
                r.compute.substr(0, r.compute.find(',') == std::string::npos ? r.compute.size() : r.compute.find(',')).c_str());
  // The floor: the vendors' raw round trip (no Duet), UDP and shared memory, measured now on this machine.
  const std::string latency = (std::filesystem::path(self).parent_path() / "duet_bench_latency").string();
  for (const char* t : {"", " --shared-memory"}) {
    const std::string out = run_child(latency + " --seconds 4 --rounds 2 --skip-ddsperf --only raw --domain-base " +
                                      std::to_string(domain + 8) + t + " 2>/dev/null");
    std::printf("\nFloor (%s):\n", *t ? "shared memory" : "UDP");
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("raw ", 0) == 0 || line.rfind("case", 0) == 0) std::printf("  %s\n", line.c_str());
  }
  return 0;
}

// Runs this benchmark once per trigger (a child process each, so every run starts clean) and tabulates the
// end-to-end and compute lines they print.
int compare_triggers(const char* self, const std::vector<std::string>& base_args, const std::string& planner,
                     const std::string& triggers, int domain) {
  std::vector<std::pair<std::string, std::string>> rows;
  std::stringstream list(triggers);
  int k = 0;
  for (std::string t; std::getline(list, t, ',');) {
    const std::string cfg = planner_with_trigger(planner, t);
    std::string cmd = std::string(self);
    for (const auto& a : base_args) cmd += " " + a;
    cmd += " --planner " + cfg + " --domain " + std::to_string(domain + k++);
    std::fprintf(stderr, "[bench] trigger %s\n", t.c_str());
    FILE* f = popen(cmd.c_str(), "r");
    std::string all, e2e, compute;
    char buf[4096];
    while (f && std::fgets(buf, sizeof buf, f)) {
      all += buf;
      const std::string line = buf;
      if (line.rfind("end to end", 0) == 0) e2e = line.substr(line.find(": p50") + 2);
      if (line.rfind("planner compute", 0) == 0) compute = line.substr(line.find(": p50") + 2);
    }
    if (f) pclose(f);
    std::fputs(all.c_str(), stdout);
    std::filesystem::remove(cfg);
    rows.push_back({t, "state -> command " + (e2e.empty() ? std::string("n/a\n") : e2e) + "           compute " +
                           (compute.empty() ? std::string("n/a\n") : compute)});
  }
  std::printf("\nPlanner trigger comparison (same run, same machine):\n");
  for (const auto& [t, r] : rows) std::printf("  %-7s %s", t.c_str(), r.c_str());
  return 0;
}

}  // namespace

// --timeline 1: the planner's own account of each cycle (DUET_PLANNER_TIMELINE, components/planner/cycle_timeline.hpp),
// split into the segments of `who`'s state → command path, p50 / p99 µs over the cycles after the first 10 %.
void print_timeline(const std::string& csv, const std::string& who) {
  std::ifstream in(csv);
  std::string header;
  if (!in || !std::getline(in, header)) {
    std::printf("timeline: the planner wrote no %s\n", csv.c_str());
    return;
  }
  std::vector<std::string> cols;
  for (std::stringstream h(header); h.good();) {
    std::string c;
    std::getline(h, c, ',');
    cols.push_back(c);
  }
  const auto col = [&](const std::string& name) { return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin()); };
  const std::size_t stamp = col(who + "_stamp_ns"), arrival = col(who + "_arrival_ns"), written = col(who + "_written_ns");
  if (written >= cols.size()) {
    std::printf("timeline: no columns for %s in %s\n", who.c_str(), csv.c_str());
    return;
  }
  std::vector<std::size_t> arrivals;
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (cols[c].size() > 11 && cols[c].compare(cols[c].size() - 11, 11, "_arrival_ns") == 0) arrivals.push_back(c);
  const char* names[] = {"stamp -> reached the planner", "reached -> the set's last state reached", "set complete -> loop woke",
                         "loop woke -> step done", "step done -> its command written", "stamp -> its command written"};
  std::vector<std::vector<double>> seg(6);
  for (std::string line; std::getline(in, line);) {
    std::vector<long long> v;
    for (std::stringstream l(line); l.good();) {
      std::string c;
      std::getline(l, c, ',');
      v.push_back(std::atoll(c.c_str()));
    }
    if (v.size() != cols.size() || v[0] == 0 || v[written] == 0 || v[stamp] == 0 || v[arrival] == 0) continue;
    long long last = 0;
    for (std::size_t c : arrivals) last = std::max(last, std::min(v[c], static_cast<long long>(v[0])));  // arrivals before the wake
    const auto us = [](long long from, long long to) { return static_cast<double>(to - from) / 1e3; };
    const double d[] = {us(v[stamp], v[arrival]), us(v[arrival], last), us(last, v[0]),
                        us(v[0], v[1]), us(v[1], v[written]), us(v[stamp], v[written])};
    for (int k = 0; k < 6; ++k) seg[k].push_back(d[k]);
  }
  if (seg[0].size() < 100) {
    std::printf("timeline: only %zu complete cycles\n", seg[0].size());
    return;
  }
  std::printf("where %s's state -> command time goes (the planner's timeline, %zu cycles, kept in %s), us:\n", who.c_str(),
              seg[0].size(), csv.c_str());
  for (int k = 0; k < 6; ++k) {
    std::vector<double> x(seg[k].begin() + static_cast<std::ptrdiff_t>(seg[k].size() / 10), seg[k].end());
    std::sort(x.begin(), x.end());
    std::printf("  %-42s p50 %7.1f  p99 %7.1f\n", names[k], x[x.size() / 2], x[std::min(x.size() - 1, x.size() * 99 / 100)]);
  }
}

int run(int argc, char** argv) {
  std::string set = "assist", backend = "cyclonedds", planner, triggers, transport = "udp", realtime = "off";
  int seconds = 10, domain = 230, hogs = 0;
  bool want_matrix = false, want_timeline = false;
  std::vector<std::string> base_args;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--set") set = v;
    else if (k == "--seconds") seconds = std::atoi(v.c_str());
    else if (k == "--domain") domain = std::atoi(v.c_str());
    else if (k == "--backend") backend = v;
    else if (k == "--planner") planner = v;
    else if (k == "--triggers") triggers = v;
    else if (k == "--transport") transport = v;
    else if (k == "--realtime") realtime = v;
    else if (k == "--hog") hogs = std::atoi(v.c_str());
    else if (k == "--matrix") want_matrix = v == "1";
    else if (k == "--timeline") want_timeline = v == "1";
    if (k != "--planner" && k != "--triggers" && k != "--domain") base_args.insert(base_args.end(), {k, v});
  }
  if (transport != "udp" && transport != "shm") throw std::runtime_error("--transport: '" + transport + "', expected udp or shm");
  if (realtime != "off" && realtime != "on") throw std::runtime_error("--realtime: '" + realtime + "', expected off or on");
  if (hogs < 0 || hogs > 16) throw std::runtime_error("--hog: expected 0..16 busy loops");
  if (want_matrix && !planner.empty()) return matrix(argv[0], planner, seconds, domain - 12);
  if (!triggers.empty() && !planner.empty()) return compare_triggers(argv[0], base_args, planner, triggers, domain - 8);
  const std::string src = DUET_SOURCE_DIR_FALLBACK, bin = DUET_BINARY_DIR_FALLBACK;
  struct Proc {
    std::string instance, exe, config;
  };
  std::vector<Proc> procs = {{"arm_left", bin + "/components/arm/duet_arm", src + "/config/components/assist/arm_left.yaml"}};
  if (set == "assist") {
    procs.push_back({"arm_right", bin + "/components/arm/duet_arm", src + "/config/components/assist/arm_right.yaml"});
    procs.push_back({"torso", bin + "/components/arm/duet_arm", src + "/config/components/assist/torso.yaml"});
    procs.push_back({"base", bin + "/components/base_odometry/duet_base_odometry", src + "/config/components/assist/base.yaml"});
  }
  std::vector<std::string> env = {"DUET_DOMAIN=" + std::to_string(domain), "DUET_DDS=" + backend};
  const std::string timeline_csv = (std::filesystem::temp_directory_path() / ("duet_bench_timeline_" + std::to_string(getpid()) + ".csv")).string();
  if (want_timeline) env.push_back("DUET_PLANNER_TIMELINE=" + timeline_csv);
  const bool shm = transport == "shm";
  if (shm) env.push_back("DUET_SHARED_MEMORY=1");
  // A static made before the first participant, so destroyed after the iceoryx runtime that participant creates
  // (itself a static): the runtime says goodbye to RouDi at exit, and with RouDi already stopped it printed
  // "Sending IpcMessageType::TERMINATION to RouDi failed" after every shared-memory run.
  static duet::launch::RoudiService roudi;
  if (shm && backend == "cyclonedds") {
    const std::string why = roudi.start(duet::launch::kRoudiService, 20, std::cerr);
    if (!why.empty()) throw std::runtime_error(why);
  }
  std::vector<std::string> temporary;
  if (realtime == "on")
    for (Proc& pr : procs) temporary.push_back(pr.config = rewritten(pr.config, {{"realtime", kRealtimeComponent}}, "rt"));
  // The reader beside the arm stands for the arm's own: under the real-time settings it runs as the arm does (its DDS
  // threads, created with the participant below, inherit the policy), not behind it.
  if (realtime == "on") {
    sched_param sp{};
    sp.sched_priority = 50;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::fprintf(stderr, "[bench] SCHED_FIFO for the reader refused: %s\n", std::strerror(errno));
  }
  duet::mw::ParticipantOptions o;
  o.domain = domain;
  o.backend = duet::mw::parse_backend(backend);
  o.shared_memory = shm;  // the reader beside the arm hears it as the planner does
  auto p = duet::mw::Participant::create(o);
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::ComponentHealth>>> health;
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::KinematicState>>> states;
  for (const Proc& pr : procs) {
    health.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::ComponentHealth>>(
        *p, "duet/assist/" + pr.instance + "/health", duet::mw::command_qos()));
    states.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::KinematicState>>(
        *p, "duet/assist/" + pr.instance + "/state", duet::mw::Qos{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 64, 0, 0}));
  }
  std::unique_ptr<duet::mw::Subscriber<duet::mw::TaskStatus>> status;
  if (!planner.empty()) {
    const std::string pl = realtime == "on" ? rewritten(planner, {{"realtime", kRealtimePlanner}}, "rt") : planner;
    if (realtime == "on") temporary.push_back(pl);
    procs.push_back({"planner", bin + "/components/planner/duet_planner", pl});
    status = std::make_unique<duet::mw::Subscriber<duet::mw::TaskStatus>>(*p, "duet/assist/planner/status",
        duet::mw::Qos{duet::mw::Reliability::kReliable, duet::mw::Durability::kVolatile, 1000, 0, 0});
    health.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::ComponentHealth>>(*p, "duet/assist/planner/health",
                                                                                      duet::mw::command_qos()));
    states.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::KinematicState>>(*p, "duet/assist/planner/none",
                                                                                      duet::mw::command_qos()));
  }
  std::vector<double> compute_us;
  // End-to-end: an arm's state stamp → the command computed from it arriving here (a reader beside the arm, on
  // its DDS path), timestamped in the middleware's listener thread.
  std::mutex e2e_mutex;
  std::vector<double> e2e_us;
  std::unique_ptr<duet::mw::Subscriber<duet::mw::JointVelocityCommand>> arm_cmd;
  if (!planner.empty()) {
    arm_cmd = std::make_unique<duet::mw::Subscriber<duet::mw::JointVelocityCommand>>(*p, "duet/assist/arm_left/command",
                                                                                      duet::mw::command_qos());
    arm_cmd->on_sample([&](const duet::mw::JointVelocityCommand& c) {
      const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
      std::lock_guard<std::mutex> l(e2e_mutex);
      if (c.header.stamp_ns > 0) e2e_us.push_back(static_cast<double>(now - c.header.stamp_ns) / 1e3);
    });
  }
  duet::mw::TaskStatus ts;
  std::vector<pid_t> pids, hog_pids;
  for (const Proc& pr : procs) pids.push_back(spawn({pr.exe, pr.config}, env));
  for (int h = 0; h < hogs; ++h) hog_pids.push_back(spawn({"/bin/sh", "-c", "while :; do :; done"}, {}));
  std::fprintf(stderr, "[bench] %zu component(s) at 1 kHz on %s domain %d for %d s ...\n", procs.size(), backend.c_str(), domain, seconds);
  std::vector<std::size_t> received(procs.size(), 0);
  std::vector<duet::mw::ComponentHealth> last(procs.size());
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  duet::mw::KinematicState s;
  // Count state samples only over the last (seconds - 2) s, after start-up.
  const auto count_from = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < end) {
    for (std::size_t i = 0; i < procs.size(); ++i) {
      while (states[i]->take(s))
        if (std::chrono::steady_clock::now() > count_from) ++received[i];
      while (health[i]->take(last[i])) {
      }
    }
    if (status)
      while (status->take(ts))
        if (ts.state == "running" && std::chrono::steady_clock::now() > count_from) compute_us.push_back(ts.compute_time_us);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  arm_cmd.reset();
  for (pid_t pid : hog_pids) kill(pid, SIGKILL);
  for (pid_t pid : pids) kill(pid, SIGTERM);
  for (pid_t pid : hog_pids) waitpid(pid, nullptr, 0);
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  for (const std::string& t : temporary) std::filesystem::remove(t);
  std::printf("\nComponents at 1 kHz (%s, %s, %s, realtime %s, %d busy loops), loop statistics over each component's last 4096 periods; µs\n", set.c_str(), backend.c_str(),
              transport.c_str(), realtime.c_str(), hogs);
  std::printf("%-10s %10s %10s %10s %10s %10s %10s %14s\n", "instance", "rate Hz", "p50", "p99", "max", "overruns", "cycles",
              "states rx/s");
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const auto& h = last[i];
    std::printf("%-10s %10.1f %10.1f %10.1f %10.1f %10llu %10llu %14.1f\n", procs[i].instance.c_str(), h.measured_rate_hz,
                h.period_p50_us, h.period_p99_us, h.period_max_us, static_cast<unsigned long long>(h.overruns),
                static_cast<unsigned long long>(h.cycles), static_cast<double>(received[i]) / (seconds - 2));
  }
  if (!compute_us.empty()) {
    std::sort(compute_us.begin(), compute_us.end());
    const auto pct = [&](double q) { return compute_us[std::min(compute_us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(compute_us.size())))]; };
    std::printf("planner compute per cycle (17-DOF: blocks from the messages, compose, CDTS, primitives, 2-level DLS; no DDS I/O): p50 %.1f us, p99 %.1f us, max %.1f us (%zu samples)\n",
                pct(0.5), pct(0.99), compute_us.back(), compute_us.size());
  }
  if (e2e_us.size() > 100) {
    e2e_us.erase(e2e_us.begin(), e2e_us.begin() + static_cast<std::ptrdiff_t>(e2e_us.size() / 10));  // start-up, in time order
    std::sort(e2e_us.begin(), e2e_us.end());
    const auto pct = [&](double q) { return e2e_us[std::min(e2e_us.size() - 1, static_cast<std::size_t>(q * static_cast<double>(e2e_us.size())))]; };
    std::printf("end to end, arm_left state stamp -> its command received (state -> planner -> command, incl. waiting for the planner's next cycle): p50 %.0f us, p99 %.0f us, max %.0f us (%zu commands)\n",
                pct(0.5), pct(0.99), e2e_us.back(), e2e_us.size());
  }
  if (want_timeline) print_timeline(timeline_csv, "arm_left");
  return 0;
}

int main(int argc, char** argv) {
  duet::bench::keep_dds_on_loopback();
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet bench components: %s\n", e.what());
    return 2;
  }
}
