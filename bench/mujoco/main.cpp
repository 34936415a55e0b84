// SPDX-License-Identifier: Apache-2.0
// duet bench mujoco [--seconds S] [--rounds N] [--deployment FILE] [--domain D] [--skip-deployment]
// The physics world's costs on this machine, side by side in one run:
//   step      the ASSIST-like robot (base, torso, two LWR 4: 17 DOF) holding a broom (config/worlds/assist_broom.yaml)
//             at 1 ms steps: Duet's World::step (servos, gravity compensation, bus) against bare mj_step on the same
//             model, and the wrench computation; the real-time factor of each (target ≥ 10× for the physics step);
//   transport the world ↔ driver handoff as a round trip of a 7-joint rate command and state: the world bus (shared
//             memory, what Duet uses) against a DDS topic pair on each vendor (what joint-level topics would cost);
//   rates     a whole physics deployment (default deployments/mobile_pouring_mujoco.yaml) run to its end, every
//             component's measured rate, period p99 and overruns from its health topic.
// Prints one JSON line at the end.
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../common/loopback.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/mw/participant.hpp"
#include "duet/physics/world.hpp"
#include "duet/physics/world_bus.hpp"

#include "../common/stats.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

std::string source(const std::string& rel) {
  if (const char* s = std::getenv("DUET_SOURCE_DIR")) return std::string(s) + "/" + rel;
  return DUET_SOURCE_DIR_FALLBACK "/" + rel;
}

using duet::bench::Stats;
using duet::bench::stats;

// ---- transport ----
std::vector<double> bus_rounds(int rounds) {
  const std::string name = "/duet.bench." + std::to_string(::getpid());
  auto world = duet::physics::WorldBus::create(name, "bench", 0.001, {{"arm", duet::physics::SlotKind::kSerial, 7}});
  std::string why;
  auto driver = duet::physics::WorldBus::attach(name, why);
  std::atomic<bool> stop{false};
  const std::uint32_t first = world->header().slots[0].command_seq.load();  // before the thread: no command is missed
  std::thread w([&, first] {  // the world's side: answers each new command with a state
    std::uint32_t last = first;
    double q[7] = {1, 2, 3, 4, 5, 6, 7}, cmd[7];
    while (!stop) {
      const std::uint32_t s = world->header().slots[0].command_seq.load(std::memory_order_acquire);
      if (s == last || (s & 1U)) continue;
      last = s;
      std::uint32_t epoch;
      world->read_command(0, 0, cmd, epoch);
      world->write_state(0, now_ns(), q, cmd);
    }
  });
  std::vector<double> rtt;
  double qd[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  duet::physics::SlotState st;
  for (int i = 0; i < rounds; ++i) {
    const std::uint32_t before = driver->header().slots[0].state_seq.load();
    const std::int64_t t0 = now_ns();
    driver->write_command(0, qd, 7, t0 + 1000000000);
    while (driver->header().slots[0].state_seq.load(std::memory_order_acquire) == before) {
    }
    driver->read_state(0, st);
    rtt.push_back(1e-3 * static_cast<double>(now_ns() - t0));
  }
  stop = true;
  w.join();
  return rtt;
}

std::vector<double> dds_rounds(duet::mw::Backend backend, int domain, int rounds) {
  duet::mw::ParticipantOptions o;
  o.backend = backend;
  o.domain = domain;
  auto a = duet::mw::Participant::create(o);
  auto b = duet::mw::Participant::create(o);
  const duet::mw::Qos q = duet::mw::command_qos();
  duet::mw::Publisher<duet::mw::JointVelocityCommand> cmd_pub(*a, "bench/command", q);
  duet::mw::Subscriber<duet::mw::JointVelocityCommand> cmd_sub(*b, "bench/command", q);
  duet::mw::Publisher<duet::mw::KinematicState> st_pub(*b, "bench/state", q);
  duet::mw::Subscriber<duet::mw::KinematicState> st_sub(*a, "bench/state", q);
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while ((cmd_pub.status().matched_readers < 1 || st_pub.status().matched_readers < 1) && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // discovery only, before any timing
  std::atomic<bool> stop{false};
  std::thread w([&] {
    duet::mw::JointVelocityCommand c;
    duet::mw::KinematicState s;
    s.q.assign(7, 0.5);
    s.qdot.assign(7, 0.0);
    s.jacobian.assign(56, 0.1);
    while (!stop)
      if (cmd_sub.wait_for_data(50000000) && cmd_sub.take(c)) {
        s.qdot = c.qdot;
        st_pub.publish(s);
      }
  });
  duet::mw::JointVelocityCommand c;
  c.qdot.assign(7, 0.1);
  duet::mw::KinematicState s;
  std::vector<double> rtt;
  for (int i = 0; i < rounds; ++i) {
    const std::int64_t t0 = now_ns();
    c.header.seq = static_cast<std::uint64_t>(i);
    cmd_pub.publish(c);
    bool got = false;
    while (!got && st_sub.wait_for_data(1000000000)) got = st_sub.take(s);
    if (got) rtt.push_back(1e-3 * static_cast<double>(now_ns() - t0));
  }
  stop = true;
  w.join();
  return rtt;
}

}  // namespace

int main(int argc, char** argv) {
  duet::bench::keep_dds_on_loopback();
  double seconds = 10;
  int rounds = 5000, domain = 98;
  bool skip_deployment = false;
  std::string deployment = source("deployments/mobile_pouring_mujoco.yaml");
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--seconds" && has) seconds = std::stod(argv[++i]);
    else if (a == "--rounds" && has) rounds = std::stoi(argv[++i]);
    else if (a == "--deployment" && has) deployment = argv[++i];
    else if (a == "--domain" && has) domain = std::stoi(argv[++i]);
    else if (a == "--skip-deployment") skip_deployment = true;
    else {
      std::fprintf(stderr, "usage: duet bench mujoco [--seconds S] [--rounds N] [--deployment FILE] [--domain D] [--skip-deployment]\n");
      return 2;
    }
  }
  if (!(seconds > 0 && seconds <= 3600) || rounds < 1 || rounds > 1000000) {
    std::fprintf(stderr, "duet bench mujoco: --seconds 0..3600, --rounds 1..1e6\n");
    return 2;
  }
  try {
    // ---- step ----
    duet::physics::World world(source("config/worlds/assist_broom.yaml"), "");
    mjModel* m = world.model();
    mjData* bare = mj_makeData(m);
    mj_copyData(bare, m, world.data());
    const int steps = static_cast<int>(seconds / world.timestep());
    std::printf("MuJoCo %s, ASSIST-like robot + broom (config/worlds/assist_broom.yaml): nq %d, nv %d, nu %d, neq %d; %d steps of %.1f ms\n",
                mj_versionString(), m->nq, m->nv, m->nu, m->neq, steps, 1e3 * world.timestep());
    std::int64_t t0 = now_ns();
    for (int k = 0; k < steps; ++k) mj_step(m, bare);
    const double bare_s = 1e-9 * static_cast<double>(now_ns() - t0);
    std::vector<duet::mw::Wrench> w;
    std::vector<double> wrench_us;
    std::int64_t clock = 0;
    t0 = now_ns();
    for (int k = 0; k < steps; ++k) {
      world.step(clock += 1000000);
      if (k % 10 == 0) {
        const std::int64_t a = now_ns();
        world.wrenches(clock, w);
        wrench_us.push_back(1e-3 * static_cast<double>(now_ns() - a));
      }
    }
    const double world_s = 1e-9 * static_cast<double>(now_ns() - t0);
    const double sim_s = steps * world.timestep();
    const Stats ws = stats(wrench_us);
    std::printf("  %-34s %8.2f us/step   real-time factor %7.1fx\n", "bare mj_step", 1e6 * bare_s / steps, sim_s / bare_s);
    std::printf("  %-34s %8.2f us/step   real-time factor %7.1fx   (servos, gravity comp., 1/10 steps wrench)\n",
                "Duet World::step + wrenches", 1e6 * world_s / steps, sim_s / world_s);
    std::printf("  %-34s %8.2f us p50, %.2f us p99   broom internal |f| at the end %.3f N, unstable steps %llu\n", "wrenches()", ws.p50,
                ws.p99, std::sqrt(w[0].internal[0] * w[0].internal[0] + w[0].internal[1] * w[0].internal[1] + w[0].internal[2] * w[0].internal[2]),
                static_cast<unsigned long long>(world.instabilities()));
    mj_deleteData(bare);

    // ---- transport ----
    std::printf("\nworld <-> driver handoff, round trip of a 7-joint command and state (%d rounds):\n", rounds);
    const Stats sb = stats(bus_rounds(rounds));
    std::printf("  %-34s p50 %8.2f us  p99 %8.2f us  max %9.2f us\n", "world bus (shared memory)", sb.p50, sb.p99, sb.max);
    const Stats sc = stats(dds_rounds(duet::mw::Backend::kCycloneDds, domain, rounds));
    std::printf("  %-34s p50 %8.2f us  p99 %8.2f us  max %9.2f us\n", "DDS topics, Cyclone DDS", sc.p50, sc.p99, sc.max);
    const Stats sf = stats(dds_rounds(duet::mw::Backend::kFastDds, domain, rounds));
    std::printf("  %-34s p50 %8.2f us  p99 %8.2f us  max %9.2f us\n", "DDS topics, Fast DDS", sf.p50, sf.p99, sf.max);

    // ---- rates ----
    std::string rates_json = "[]";
    if (!skip_deployment) {
      duet::launch::ResolvedDeployment d = duet::launch::load_deployment(deployment);
      std::printf("\nwhole deployment %s (domain %d) to the end of its task; each component's own health report:\n", d.name.c_str(), domain + 1);
      duet::mw::ParticipantOptions o;
      o.domain = domain + 1;
      o.backend = duet::mw::parse_backend(d.components.front().backend);
      auto p = duet::mw::Participant::create(o);
      std::vector<std::unique_ptr<duet::mw::Subscriber<duet::mw::ComponentHealth>>> subs;
      for (const auto& c : d.components)
        subs.push_back(std::make_unique<duet::mw::Subscriber<duet::mw::ComponentHealth>>(
            *p, "duet/" + c.robot_name + "/" + c.instance + "/health", duet::mw::command_qos()));
      const std::string cmd = std::string("\"") + DUET_BINARY_DIR_FALLBACK + "/tools/duet/duet\" launch \"" + deployment +
                              "\" --all-hosts --until-task-done --domain " + std::to_string(domain + 1) + " > /dev/null 2>&1";
      std::map<std::string, duet::mw::ComponentHealth> last;
      std::thread watch_done;
      std::atomic<bool> finished{false};
      int rc = -1;
      std::thread runner([&] {
        rc = std::system(cmd.c_str());
        finished = true;
      });
      while (!finished) {
        for (std::size_t i = 0; i < subs.size(); ++i) {
          duet::mw::ComponentHealth h;
          while (subs[i]->take(h))
            if (h.state == "active" || h.state == "degraded") last[d.components[i].instance] = h;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      runner.join();
      std::printf("  %-12s %10s %10s %12s %10s %10s   (launch exit %d)\n", "component", "rate [Hz]", "measured", "p99 [us]", "overruns",
                  "cycles", rc);
      rates_json = "[";
      for (const auto& c : d.components) {
        const auto it = last.find(c.instance);
        if (it == last.end()) {
          std::printf("  %-12s (no health report)\n", c.instance.c_str());
          continue;
        }
        const auto& h = it->second;
        std::printf("  %-12s %10.1f %10.1f %12.1f %10llu %10llu\n", c.instance.c_str(), h.rate_hz, h.measured_rate_hz, h.period_p99_us,
                    static_cast<unsigned long long>(h.overruns), static_cast<unsigned long long>(h.cycles));
        char item[256];
        std::snprintf(item, sizeof item, "%s{\"instance\":\"%s\",\"rate_hz\":%.1f,\"measured_rate_hz\":%.2f,\"p99_us\":%.1f}",
                      rates_json.size() > 1 ? "," : "", c.instance.c_str(), h.rate_hz, h.measured_rate_hz, h.period_p99_us);
        rates_json += item;
      }
      rates_json += "]";
    }
    std::printf("\n{\"bench\":\"mujoco\",\"bare_us_per_step\":%.3f,\"world_us_per_step\":%.3f,\"realtime_factor_bare\":%.1f,"
                "\"realtime_factor_world\":%.1f,\"bus_rtt_p50_us\":%.3f,\"bus_rtt_p99_us\":%.3f,\"cyclone_rtt_p50_us\":%.2f,"
                "\"cyclone_rtt_p99_us\":%.2f,\"fastdds_rtt_p50_us\":%.2f,\"fastdds_rtt_p99_us\":%.2f,\"rates\":%s}\n",
                1e6 * bare_s / steps, 1e6 * world_s / steps, sim_s / bare_s, sim_s / world_s, sb.p50, sb.p99, sc.p50, sc.p99, sf.p50, sf.p99,
                rates_json.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet bench mujoco: %s\n", e.what());
    return 1;
  }
  return 0;
}
