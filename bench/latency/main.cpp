// SPDX-License-Identifier: Apache-2.0
// duet bench latency — round trip of a 7-joint KinematicState at 1 kHz for each backend pair through Duet, beside
// raw same-vendor ping-pongs written against each vendor's API and Cyclone's own ddsperf, all in one run.
//   duet_bench_latency [--seconds S] [--rate HZ] [--domain-base D] [--skip-ddsperf]
// Each case runs the pong side in a separate process (this binary re-executed with --pong KIND) on its own
// domain; the ping side measures in its application thread.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "duet/launch/deployment.hpp"
#include "duet/launch/roudi_service.hpp"
#include "pingpong.hpp"

namespace {

std::atomic<bool> g_stop{false};

struct Case {
  std::string name, ping, pong;  // kinds: duet:<backend>, raw:<backend>, ddsperf
  std::string same_vendor_raw;   // the raw case this Duet case is compared with
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

const char* kCycloneLo =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/>"
    "</Interfaces><AllowMulticast>true</AllowMulticast></General></Domain></CycloneDDS>";

pid_t spawn(const std::vector<std::string>& argv, const std::string& out_file = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!out_file.empty()) {
      FILE* f = std::freopen(out_file.c_str(), "w", stdout);
      (void)f;
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  return pid;
}

int run_pong(const std::string& kind, int domain) {
  signal(SIGTERM, [](int) { g_stop = true; });
  using namespace duet::bench;
  if (kind == "duet:fastdds") duet_pong("fastdds", domain, g_stop);
  else if (kind == "duet:cyclonedds") duet_pong("cyclonedds", domain, g_stop);
  else if (kind == "raw:fastdds") raw_fastdds_pong(domain, g_stop);
  else if (kind == "raw:cyclonedds") raw_cyclonedds_pong(domain, g_stop);
  else return 2;
  return 0;
}

struct Row {
  std::string name;
  std::size_t n{0};
  int timeouts{0};
  double p50{NAN}, p99{NAN}, max{NAN}, allocs_per_ping{NAN};
};

// ddsperf prints RTT/2 per second: "... size 720 mean 25.6us min 11.4us 50% 17.5us 90% ... 99% 57.5us max 514.9us cnt 998".
Row run_ddsperf(int domain, int seconds, int rate) {
  Row r;
  r.name = "ddsperf C<->C (RTT = 2 x printed)";
  setenv("CYCLONEDDS_URI", kCycloneLo, 1);
  const std::string d = std::to_string(domain);
  const pid_t pong = spawn({"ddsperf", "-i", d, "-D" + std::to_string(seconds + 3), "pong"}, "/dev/null");
  const std::string out = "/tmp/duet_ddsperf_" + std::to_string(getpid()) + ".txt";
  const pid_t ping = spawn({"ddsperf", "-i", d, "-D" + std::to_string(seconds + 1), "ping", std::to_string(rate) + "Hz", "size", "720"}, out);
  int st = 0;
  waitpid(ping, &st, 0);
  kill(pong, SIGTERM);
  waitpid(pong, &st, 0);
  unsetenv("CYCLONEDDS_URI");
  FILE* f = std::fopen(out.c_str(), "r");
  if (!f) return r;
  char line[1024];
  std::vector<double> p50s;
  double p99 = 0, mx = 0;
  std::size_t cnt = 0;
  int lines = 0;
  while (std::fgets(line, sizeof line, f)) {
    const char* a = std::strstr(line, " 50% ");
    if (!a || !std::strstr(line, "size 720")) continue;
    if (++lines == 1) continue;  // first second: discovery and warm-up
    double v50 = 0, v99 = 0, vmax = 0;
    unsigned long c = 0;
    std::sscanf(a, " 50%% %lfus", &v50);
    if (const char* b = std::strstr(line, " 99% ")) std::sscanf(b, " 99%% %lfus", &v99);
    if (const char* b = std::strstr(line, " max ")) std::sscanf(b, " max %lfus", &vmax);
    if (const char* b = std::strstr(line, " cnt ")) std::sscanf(b, " cnt %lu", &c);
    p50s.push_back(2 * v50);
    p99 = std::max(p99, 2 * v99);
    mx = std::max(mx, 2 * vmax);
    cnt += c;
  }
  std::fclose(f);
  std::remove(out.c_str());
  r.n = cnt;
  r.p50 = percentile(p50s, 0.5);
  r.p99 = p99;
  r.max = mx;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 10, rate = 1000, domain_base = 200, rounds = 5;
  bool ddsperf = true;
  std::string only;  // run only the cases whose name contains this
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--pong" && i + 3 < argc + 1) {
      duet::bench::use_shared_memory() = i + 4 < argc && std::string(argv[i + 4]) == "--shared-memory";
      return run_pong(argv[i + 1], std::atoi(argv[i + 3]));
    }
    if (a == "--seconds" && i + 1 < argc) seconds = std::atoi(argv[++i]);
    else if (a == "--rate" && i + 1 < argc) rate = std::atoi(argv[++i]);
    else if (a == "--domain-base" && i + 1 < argc) domain_base = std::atoi(argv[++i]);
    else if (a == "--rounds" && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (a == "--skip-ddsperf") ddsperf = false;
    else if (a == "--shared-memory") duet::bench::use_shared_memory() = true;
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else {
      std::fprintf(stderr, "usage: duet bench latency [--seconds S] [--rate HZ] [--domain-base D] [--rounds R] [--skip-ddsperf] [--shared-memory] [--only TEXT]\n");
      return 2;
    }
  }
  if (seconds <= 0 || rate <= 0 || rate > 10000) {
    std::fprintf(stderr, "duet bench latency: --seconds > 0 and --rate in (0, 10000] expected\n");
    return 2;
  }
  std::vector<Case> cases = {
      {"raw Fast<->Fast", "raw:fastdds", "raw:fastdds", ""},
      {"raw Cyclone<->Cyclone", "raw:cyclonedds", "raw:cyclonedds", ""},
      {"Duet Fast<->Fast", "duet:fastdds", "duet:fastdds", "raw Fast<->Fast"},
      {"Duet Cyclone<->Cyclone", "duet:cyclonedds", "duet:cyclonedds", "raw Cyclone<->Cyclone"},
      {"Duet Fast ping / Cyclone pong", "duet:fastdds", "duet:cyclonedds", ""},
      {"Duet Cyclone ping / Fast pong", "duet:cyclonedds", "duet:fastdds", ""},
  };
  // Cyclone DDS's shared memory needs RouDi: started here unless one runs (and stopped at the end).
  duet::launch::RoudiService roudi;
  if (duet::bench::use_shared_memory()) {
    const std::string why = roudi.start(duet::launch::kRoudiService, 20, std::cerr);
    if (!why.empty()) {
      std::fprintf(stderr, "duet bench latency: --shared-memory: %s\n", why.c_str());
      return 1;
    }
  }
  if (!only.empty()) {
    std::erase_if(cases, [&](const Case& c) { return c.name.find(only) == std::string::npos; });
    ddsperf = ddsperf && std::string("ddsperf").find(only) != std::string::npos;
  }
  char self[4096];
  const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  self[len > 0 ? len : 0] = '\0';
  // The cases run interleaved, `rounds` times each for seconds/rounds: drift in the machine's load then
  // affects every case alike instead of whichever ran during a busy spell.
  duet::bench::PingOptions o;
  o.count = std::max(1, seconds * rate / rounds);
  o.warmup = std::min(200, o.count / 5);
  o.period_us = 1000000 / rate;
  std::vector<duet::bench::PingResult> total(cases.size());
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const Case& c = cases[k];
      const int domain = domain_base + static_cast<int>(k);
      std::fprintf(stderr, "[bench] round %d/%d %s: %d pings at %d Hz on domain %d\n", round + 1, rounds, c.name.c_str(),
                   o.count, rate, domain);
      std::vector<std::string> pong_argv = {self, "--pong", c.pong, "--domain", std::to_string(domain)};
      if (duet::bench::use_shared_memory()) pong_argv.push_back("--shared-memory");
      const pid_t pong = spawn(pong_argv);
      o.domain = domain;
      duet::bench::PingResult res;
      const std::string backend = c.ping.substr(c.ping.find(':') + 1);
      if (c.ping.rfind("duet:", 0) == 0) res = duet::bench::duet_ping(backend, o);
      else if (c.ping == "raw:fastdds") res = duet::bench::raw_fastdds_ping(o);
      else res = duet::bench::raw_cyclonedds_ping(o);
      kill(pong, SIGTERM);
      int st = 0;
      waitpid(pong, &st, 0);
      total[k].rtt_us.insert(total[k].rtt_us.end(), res.rtt_us.begin(), res.rtt_us.end());
      total[k].timeouts += res.timeouts;
      total[k].ping_allocations += res.ping_allocations;
    }
  }
  std::vector<Row> rows;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const duet::bench::PingResult& res = total[k];
    Row r;
    r.name = cases[k].name;
    r.n = res.rtt_us.size();
    r.timeouts = res.timeouts;
    r.p50 = percentile(res.rtt_us, 0.5);
    r.p99 = percentile(res.rtt_us, 0.99);
    r.max = percentile(res.rtt_us, 1.0);
    r.allocs_per_ping = static_cast<double>(res.ping_allocations) /
                        static_cast<double>(std::max<std::size_t>(1, r.n + static_cast<std::size_t>(r.timeouts)));
    rows.push_back(r);
  }
  const int domain = domain_base + static_cast<int>(cases.size());
  if (ddsperf && std::system("command -v ddsperf >/dev/null 2>&1") == 0) rows.push_back(run_ddsperf(domain, seconds, rate));
  std::printf("\nRound trip of a 7-joint KinematicState (reliable, keep-last 1, %s), %d Hz, %d s per case in %d "
              "interleaved rounds; µs\n",
              duet::bench::use_shared_memory() ? "shared memory" : "UDP on loopback", rate, seconds, rounds);
  std::printf("%-36s %7s %8s %9s %9s %9s %12s %12s\n", "case", "pings", "timeouts", "p50", "p99", "max", "p50 vs raw",
              "allocs/ping");
  for (const Row& r : rows) {
    std::string vs = "";
    for (const Case& c : cases)
      if (c.name == r.name && !c.same_vendor_raw.empty())
        for (const Row& b : rows)
          if (b.name == c.same_vendor_raw) {
            char t[32];
            std::snprintf(t, sizeof t, "%+.1f%%", 100.0 * (r.p50 / b.p50 - 1.0));
            vs = t;
          }
    char al[32] = "n/a";
    if (!std::isnan(r.allocs_per_ping)) std::snprintf(al, sizeof al, "%.2f", r.allocs_per_ping);
    std::printf("%-36s %7zu %8d %9.1f %9.1f %9.1f %12s %12s\n", r.name.c_str(), r.n, r.timeouts, r.p50, r.p99, r.max, vs.c_str(), al);
  }
  std::printf("allocs/ping: heap allocations of the ping thread per publish + wait + take, after warm-up.\n");
  return 0;
}
