// SPDX-License-Identifier: Apache-2.0
// `duet launch FILE [--host NAME | --all-hosts] [--duration S] [--bin-dir DIR] [--max-restarts N]` and
// `duet deploy render FILE --out DIR [--bin-dir DIR] [--root DIR] [--image NAME]` / `duet deploy status FILE`.
#include <chrono>
#include <cmath>
#include <csignal>
#include <map>
#include <ostream>
#include <thread>

#include "duet/cfg/number.hpp"
#include "duet/cli/commands.hpp"
#include "duet/error.hpp"
#include "duet/launch/render.hpp"
#include "duet/launch/security.hpp"
#include "duet/launch/supervisor.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/sample_check.hpp"

namespace duet::cli {
namespace {
std::atomic<bool> g_stop{false};

}  // namespace

int launch_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    DUET_THROW_UNLESS(ConfigError, !args.empty(), "usage: duet launch FILE [--host NAME | --all-hosts] [--duration S]");
    launch::SupervisorOptions o;
    int domain = -1;
    std::string backend, keystore;
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--all-hosts") {
        o.all_hosts = true;
        continue;
      }
      if (a == "--until-task-done") {
        o.until_task_done = true;
        continue;
      }
      DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), a, ": missing value");
      const std::string& v = args[++i];
      if (a == "--host") o.host = v;
      else if (a == "--duration") o.duration_s = cfg::parse_number(a, v, 0, 365 * 86400.0);
      else if (a == "--bin-dir") o.bin_dir = v;
      else if (a == "--max-restarts") o.max_restarts = cfg::parse_integer(a, v, 0, 1000);
      else if (a == "--up-timeout") o.up_timeout_s = cfg::parse_number(a, v, 0.001, 3600);
      else if (a == "--domain") domain = cfg::parse_integer(a, v, 0, 230);
      else if (a == "--backend") backend = v;
      else if (a == "--keystore") keystore = v;
      else throw ConfigError("unknown option '" + a + "' (expected --host, --all-hosts, --until-task-done, --duration, --bin-dir, "
                             "--max-restarts, --up-timeout, --domain, --backend, --keystore)");
    }
    launch::ResolvedDeployment d = launch::load_deployment(args[0]);
    launch::override_dds(d, domain, backend);
    if (!keystore.empty()) launch::use_keystore(d, keystore);
    launch::check_security(d);  // before anything starts: a bad enclave would leave a component unable to join
    std::signal(SIGINT, [](int) { g_stop = true; });
    std::signal(SIGTERM, [](int) { g_stop = true; });
    return launch::supervise(d, o, g_stop, out);
  } catch (const ConfigError& e) {
    err << "duet launch: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet launch: " << e.what() << '\n';
    return 1;
  }
}

int deploy_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    DUET_THROW_UNLESS(ConfigError, args.size() >= 2 && (args[0] == "render" || args[0] == "status"),
                      "usage: duet deploy render FILE --out DIR | duet deploy status FILE");
    const launch::ResolvedDeployment d = launch::load_deployment(args[1]);
    if (args[0] == "render") {
      launch::RenderOptions o;
      for (std::size_t i = 2; i < args.size(); ++i) {
        DUET_THROW_UNLESS(ConfigError, i + 1 < args.size(), args[i], ": missing value");
        const std::string& a = args[i];
        const std::string& v = args[++i];
        if (a == "--out") o.out_dir = v;
        else if (a == "--bin-dir") o.bin_dir = v;
        else if (a == "--root") o.root = v;
        else if (a == "--image") o.image = v;
        else throw ConfigError("unknown option '" + a + "' (expected --out, --bin-dir, --root, --image)");
      }
      for (const std::string& f : launch::render(d, o)) out << f << '\n';
      return 0;
    }
    // status: every component's health, read over DDS from any machine of the network.
    double wait_s = 3;
    for (std::size_t i = 2; i + 1 < args.size(); i += 2)
      if (args[i] == "--wait") wait_s = cfg::parse_number(args[i], args[i + 1], 0, 3600);
    launch::ParticipantPool pool(d.enclave("launch"));
    std::vector<std::unique_ptr<mw::Subscriber<mw::ComponentHealth>>> subs;
    for (const auto& c : d.components)
      subs.push_back(std::make_unique<mw::Subscriber<mw::ComponentHealth>>(pool.get(c), c.health_topic, mw::command_qos()));
    std::vector<mw::ComponentHealth> last(subs.size());
    std::vector<bool> seen(subs.size(), false);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    while (std::chrono::steady_clock::now() < end) {
      for (std::size_t i = 0; i < subs.size(); ++i) {
        mw::ComponentHealth h;
        while (subs[i]->take(h)) {
          // A malformed health sample is shown as such, never printed raw (control bytes, NaN rates).
          if (const mw::SampleProblem p = mw::check_sample(h); p) {
            last[i] = {};
            last[i].state = "malformed";
            last[i].last_error = p.str();
          } else {
            last[i] = h;
          }
          seen[i] = true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    char line[512];
    std::snprintf(line, sizeof line, "%-14s %-12s %-17s %-9s %10s %10s %10s  %s\n", "instance", "host", "kind", "state", "rate Hz",
                  "p99 us", "rejected", "last error");
    out << line;
    int missing = 0;
    for (std::size_t i = 0; i < subs.size(); ++i) {
      const auto& c = d.components[i];
      const auto& h = last[i];
      if (!seen[i]) ++missing;
      std::snprintf(line, sizeof line, "%-14s %-12s %-17s %-9s %10.1f %10.1f %10llu  %s\n", c.instance.c_str(), c.host.c_str(),
                    c.kind.c_str(), seen[i] ? h.state.c_str() : "missing", h.measured_rate_hz, h.period_p99_us,
                    static_cast<unsigned long long>(h.commands_rejected), h.last_error.c_str());
      out << line;
    }
    return missing == 0 ? 0 : 1;
  } catch (const ConfigError& e) {
    err << "duet deploy: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "duet deploy: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace duet::cli
