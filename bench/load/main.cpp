// SPDX-License-Identifier: Apache-2.0
// duet bench load [--robots 1,2,4,8] [--backend cyclonedds|fastdds|both] [--seconds S] [--domain D]
// How many robots one DDS domain carries on this machine (issue #17). For each vendor and each N: N ASSIST-like
// robots (base, torso, two arms at 250 Hz, a person at 10 Hz, a planner at 250 Hz holding a two-arm task) on one
// domain, kept apart by their topic prefix (duet/assist_<k>/...), run by one `duet launch`. Measured from outside,
// as an operator would:
//   discovery   launch start → every planner's first `running` TaskStatus;
//   rates       each component's measured loop rate from its own health topic (min over the robots' components);
//   latency     state → command: arrival here of a command on arm_left minus the arrival of the newest arm_left
//               state before it (the planner's reaction seen on the wire), p50/p99 over every robot;
//   CPU, RSS    per process kind, from /proc over the window (CPU % of one core; RSS at the end).
// Prints a table per vendor and one JSON line.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <cctype>
#include <string>
#include <thread>
#include <vector>

#include "../common/loopback.hpp"
#include "../common/stats.hpp"
#include "duet/mw/participant.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

std::string source(const std::string& rel) {
  if (const char* s = std::getenv("DUET_SOURCE_DIR")) return std::string(s) + "/" + rel;
  return DUET_SOURCE_DIR_FALLBACK "/" + rel;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One robot's files: the ASSIST-like robot's component files with its own robot_name, 250 Hz, absolute paths.
void write_robot(const fs::path& dir, int k) {
  const std::string name = "assist_" + std::to_string(k);
  const fs::path rd = dir / name;
  fs::create_directories(rd);
  for (const char* c : {"base", "torso", "arm_left", "arm_right", "human"}) {
    std::string y = slurp(source(std::string("config/components/assist/") + c + ".yaml"));
    y = std::regex_replace(y, std::regex("robot_name: assist"), "robot_name: " + name);
    y = std::regex_replace(y, std::regex("rate_hz: 1000"), "rate_hz: 250");
    y = std::regex_replace(y, std::regex("robot: \\.\\./\\.\\./robots/"), "robot: " + source("config/robots/"));
    std::ofstream(rd / (std::string(c) + ".yaml")) << y;
  }
  std::string p = slurp(source("config/planner/assist_bench.yaml"));
  p = std::regex_replace(p, std::regex("robot_name: assist"), "robot_name: " + name);
  p = std::regex_replace(p, std::regex("rate_hz: 1000"), "rate_hz: 250");
  p = std::regex_replace(p, std::regex("task: \\.\\./tasks/assist_bench.yaml"), "task: " + source("config/tasks/load_hold.yaml"));
  std::ofstream(rd / "planner.yaml") << p;
}

struct ProcSample {
  double cpu_s{0};
  double rss_mb{0};
  std::string kind;
};

// Every descendant of `root` with its CPU time and RSS.
std::map<int, ProcSample> sample_tree(pid_t root) {
  std::map<int, std::vector<int>> children;
  std::map<int, ProcSample> info;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string n = e.path().filename();
    if (n.empty() || !std::isdigit(static_cast<unsigned char>(n[0]))) continue;
    const std::string stat = slurp(e.path() / "stat");
    const std::size_t rp = stat.rfind(')');
    if (rp == std::string::npos) continue;
    std::istringstream s(stat.substr(rp + 2));
    std::string state;
    long ppid = 0;
    s >> state >> ppid;
    std::string skip;
    for (int i = 0; i < 9; ++i) s >> skip;  // fields 5..13
    double ut = 0, st = 0;
    s >> ut >> st;
    ProcSample p;
    p.cpu_s = (ut + st) / tick;
    p.kind = stat.substr(stat.find('(') + 1, rp - stat.find('(') - 1);  // comm: 15 characters at most
    for (const auto& [prefix, name] : {std::pair{"duet_arm", "arm"}, {"duet_base_odome", "base"}, {"duet_human_perc", "human"},
                                       {"duet_planner", "planner"}})
      if (p.kind == prefix) p.kind = name;
    const std::string status = slurp(e.path() / "status");
    const std::size_t v = status.find("VmRSS:");
    if (v != std::string::npos) p.rss_mb = std::stod(status.substr(v + 6)) / 1024.0;
    info[std::stoi(n)] = p;
    children[static_cast<int>(ppid)].push_back(std::stoi(n));
  }
  std::map<int, ProcSample> out;
  std::vector<int> todo = {root};
  while (!todo.empty()) {
    const int p = todo.back();
    todo.pop_back();
    for (int c : children[p]) {
      if (info.count(c)) out[c] = info[c];
      todo.push_back(c);
    }
  }
  return out;
}

struct Result {
  std::string backend;
  int robots{0};
  double discovery_s{-1};
  double min_rate_250{0}, min_rate_planner{0};
  duet::bench::Stats latency;
  std::map<std::string, std::pair<double, double>> cpu_rss;  // kind → (CPU % per process, RSS MB per process)
  int planners_running{0};
};

Result run(const std::string& backend, int n, double seconds, int domain) {
  Result r;
  r.backend = backend;
  r.robots = n;
  const fs::path dir = fs::temp_directory_path() / ("duet_load_" + std::to_string(::getpid()) + "_" + backend + "_" + std::to_string(n));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int k = 0; k < n; ++k) write_robot(dir, k);
  duet::mw::ParticipantOptions o;
  o.backend = duet::mw::parse_backend(backend);
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  const duet::mw::Qos watch{duet::mw::Reliability::kBestEffort, duet::mw::Durability::kVolatile, 1, 0, 0};
  std::mutex m;
  std::vector<std::int64_t> first_running(n, -1);
  std::vector<std::int64_t> last_state(n, -1);
  std::vector<double> lat_us;
  std::map<std::string, duet::mw::ComponentHealth> health;
  std::atomic<bool> measuring{false};
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::TaskStatus>>> status;
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::KinematicState>>> states;
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::JointVelocityCommand>>> commands;
  std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::ComponentHealth>>> healths;
  for (int k = 0; k < n; ++k) {
    const std::string b = "duet/assist_" + std::to_string(k) + "/";
    status.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::TaskStatus>>(*p, b + "planner/status", duet::mw::command_qos()));
    status.back()->on_sample([&, k](const duet::mw::TaskStatus& s) {
      std::lock_guard<std::mutex> l(m);
      if (s.state == "running" && first_running[k] < 0) first_running[k] = now_ns();
    });
    states.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::KinematicState>>(*p, b + "arm_left/state", watch));
    states.back()->on_sample([&, k](const duet::mw::KinematicState&) {
      std::lock_guard<std::mutex> l(m);
      last_state[k] = now_ns();
    });
    commands.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::JointVelocityCommand>>(*p, b + "arm_left/command",
                                                                                             duet::mw::command_reader_qos()));
    commands.back()->on_sample([&, k](const duet::mw::JointVelocityCommand&) {
      const std::int64_t t = now_ns();
      std::lock_guard<std::mutex> l(m);
      if (measuring && last_state[k] > 0) lat_us.push_back(1e-3 * static_cast<double>(t - last_state[k]));
    });
    for (const char* c : {"base", "torso", "arm_left", "arm_right", "human", "planner"}) {
      const std::string key = "assist_" + std::to_string(k) + "/" + c;
      healths.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::ComponentHealth>>(*p, b + c + "/health", duet::mw::command_qos()));
      healths.back()->on_sample([&, key](const duet::mw::ComponentHealth& h) {
        std::lock_guard<std::mutex> l(m);
        if (measuring) health[key] = h;
      });
    }
  }
  // One launch per robot (instances are per robot), started together.
  const std::int64_t t0 = now_ns();
  std::vector<pid_t> launches;
  for (int k = 0; k < n; ++k) {
    const std::string rd = (dir / ("assist_" + std::to_string(k))).string();
    std::ofstream f(rd + "/deployment.yaml");
    f << "name: assist_" << k << "\ndds: {domain: " << domain << ", backend: " << backend << "}\nhosts:\n  - name: robot\n    components:\n"
      << "      - {kind: base_odometry, config: base.yaml}\n      - {kind: torso, config: torso.yaml, after: [base]}\n"
      << "      - {kind: arm, config: arm_left.yaml, after: [torso]}\n      - {kind: arm, config: arm_right.yaml, after: [torso]}\n"
      << "      - {kind: human_perception, config: human.yaml}\n"
      << "      - {kind: planner, config: planner.yaml, after: [arm_left, arm_right], restart: \"no\"}\n";
    f.close();
    std::fflush(stdout);  // the child would write this process's buffered lines again
    const pid_t pid = fork();
    if (pid == 0) {
      FILE* o1 = std::freopen("/dev/null", "w", stdout);
      FILE* o2 = std::freopen("/dev/null", "w", stderr);
      (void)o1, (void)o2;
      const std::string duet = DUET_BINARY_DIR_FALLBACK "/tools/duet/duet";
      execl(duet.c_str(), duet.c_str(), "launch", (rd + "/deployment.yaml").c_str(), "--all-hosts", static_cast<char*>(nullptr));
      _exit(127);
    }
    launches.push_back(pid);
  }
  const auto all_running = [&] {
    std::lock_guard<std::mutex> l(m);
    for (std::int64_t t : first_running)
      if (t < 0) return false;
    return true;
  };
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!all_running() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  {
    std::lock_guard<std::mutex> l(m);
    std::int64_t last = t0;
    for (std::int64_t t : first_running)
      if (t > 0) ++r.planners_running, last = std::max(last, t);
    if (r.planners_running == n) r.discovery_s = 1e-9 * static_cast<double>(last - t0);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));  // past start-up transients
  std::map<int, ProcSample> before;
  for (pid_t l : launches)
    for (const auto& [pid, s] : sample_tree(l)) before[pid] = s;
  measuring = true;
  const auto w0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  measuring = false;
  const double window = std::chrono::duration<double>(Clock::now() - w0).count();
  std::map<int, ProcSample> after;
  for (pid_t l : launches)
    for (const auto& [pid, s] : sample_tree(l)) after[pid] = s;
  std::map<std::string, std::vector<std::pair<double, double>>> per_kind;
  for (const auto& [pid, s] : after) {
    const auto b = before.find(pid);
    if (b == before.end()) continue;
    per_kind[s.kind].push_back({100.0 * (s.cpu_s - b->second.cpu_s) / window, s.rss_mb});
  }
  for (const auto& [kind, v] : per_kind) {
    double c = 0, rs = 0;
    for (const auto& [cpu, rss] : v) c += cpu, rs += rss;
    r.cpu_rss[kind] = {c / static_cast<double>(v.size()), rs / static_cast<double>(v.size())};
  }
  for (pid_t l : launches) kill(l, SIGINT);
  for (pid_t l : launches) waitpid(l, nullptr, 0);
  std::lock_guard<std::mutex> l(m);
  r.min_rate_250 = 1e9, r.min_rate_planner = 1e9;
  for (const auto& [key, h] : health) {
    if (key.find("/human") != std::string::npos) continue;
    double& target = key.find("/planner") != std::string::npos ? r.min_rate_planner : r.min_rate_250;
    target = std::min(target, h.measured_rate_hz);
  }
  if (r.min_rate_250 > 1e8) r.min_rate_250 = 0;
  if (r.min_rate_planner > 1e8) r.min_rate_planner = 0;
  r.latency = duet::bench::stats(lat_us);
  for (auto& s : status) s->on_sample(nullptr);
  for (auto& s : states) s->on_sample(nullptr);
  for (auto& s : commands) s->on_sample(nullptr);
  for (auto& s : healths) s->on_sample(nullptr);
  fs::remove_all(dir);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  duet::bench::keep_dds_on_loopback();
  std::vector<int> robots = {1, 2, 4, 8};
  std::vector<std::string> backends = {"cyclonedds", "fastdds"};
  double seconds = 10;
  int domain = 174;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--robots" && has) {
      robots.clear();
      std::stringstream ss(argv[++i]);
      for (std::string t; std::getline(ss, t, ',');) robots.push_back(std::stoi(t));
    } else if (a == "--backend" && has) {
      const std::string b = argv[++i];
      backends = b == "both" ? std::vector<std::string>{"cyclonedds", "fastdds"} : std::vector<std::string>{b};
    } else if (a == "--seconds" && has) {
      seconds = std::stod(argv[++i]);
    } else if (a == "--domain" && has) {
      domain = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: duet bench load [--robots 1,2,4,8] [--backend cyclonedds|fastdds|both] [--seconds S] [--domain D]\n");
      return 2;
    }
  }
  for (int n : robots)
    if (n < 1 || n > 32) {
      std::fprintf(stderr, "duet bench load: --robots: %d, expected 1..32\n", n);
      return 2;
    }
  if (!(seconds >= 1 && seconds <= 600) || domain < 0 || domain > 230) {
    std::fprintf(stderr, "duet bench load: --seconds 1..600, --domain 0..230\n");
    return 2;
  }
  std::string json = "[";
  for (const std::string& b : backends) {
    std::printf("\n%s: N ASSIST-like robots on one domain (base, torso, 2 arms @ 250 Hz, person @ 10 Hz, planner @ 250 Hz each)\n", b.c_str());
    std::printf("  %3s %7s %13s %12s %12s %12s %12s  %s\n", "N", "procs", "discovery [s]", "min 250 Hz", "min planner", "st->cmd p50",
                "st->cmd p99", "CPU % / RSS MB per process");
    for (int n : robots) {
      const Result r = run(b, n, seconds, domain);
      std::string cpu;
      char buf[128];
      for (const auto& [kind, v] : r.cpu_rss) {
        std::snprintf(buf, sizeof buf, "%s %.1f%%/%.0f ", kind.c_str(), v.first, v.second);
        cpu += buf;
      }
      std::printf("  %3d %7d %13.2f %12.1f %12.1f %9.0f us %9.0f us  %s%s\n", n, 6 * n, r.discovery_s, r.min_rate_250, r.min_rate_planner,
                  r.latency.p50, r.latency.p99, cpu.c_str(), r.planners_running < n ? "(not every planner ran)" : "");
      std::fflush(stdout);
      std::snprintf(buf, sizeof buf, "%s{\"backend\":\"%s\",\"robots\":%d,\"discovery_s\":%.3f,\"min_rate_hz\":%.1f,", json.size() > 1 ? "," : "",
                    b.c_str(), n, r.discovery_s, r.min_rate_250);
      json += buf;
      std::snprintf(buf, sizeof buf, "\"planner_min_rate_hz\":%.1f,\"latency_p50_us\":%.0f,\"latency_p99_us\":%.0f}", r.min_rate_planner,
                    r.latency.p50, r.latency.p99);
      json += buf;
    }
  }
  std::printf("\n{\"bench\":\"load\",\"runs\":%s]}\n", json.c_str());
  return 0;
}
