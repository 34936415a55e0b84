// SPDX-License-Identifier: Apache-2.0
#include "duet/launch/supervisor.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <thread>

#include "child_process.hpp"
#include "duet/launch/roudi_service.hpp"
#include "duet/error.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/sample_check.hpp"

namespace duet::launch {
namespace {

using Clock = std::chrono::steady_clock;

const std::map<std::string, std::string> kBuildDirs = {{"duet_arm", "components/arm"},
                                                       {"duet_planner", "components/planner"},
                                                       {"duet_base_odometry", "components/base_odometry"},
                                                       {"duet_human_perception", "components/human_perception"},
                                                       {"duet_fri_emulator", "components/emulators"},
                                                       {"duet_kobuki_emulator", "components/emulators"},
                                                       {"duet_natnet_emulator", "components/emulators"},
                                                       {"duet_mujoco_world", "components/mujoco_world"}};

struct Child {
  const ResolvedComponent* spec{nullptr};
  pid_t pid{-1};
  int fd{-1};
  std::string partial;  // output not yet ended by a newline
  int restarts{0};
  bool up{false};
  bool ever_up{false};  // heard at least once, in any of its runs
  bool failed{false};
  Clock::time_point restart_at{}, started_at{};
  std::unique_ptr<mw::Subscriber<mw::ComponentHealth>> health;
};

// A component that keeps failing, or runs without ever being heard (its participant refused by DDS-Security, say),
// fails the launch even when nothing waited for it: "" when every required one came up.
std::string never_up(const std::vector<Child>& children, double up_timeout_s) {
  for (const Child& c : children) {
    if (c.spec->optional || c.up || c.ever_up || c.failed || (c.pid <= 0 && c.restart_at == Clock::time_point{})) continue;
    const double running = std::chrono::duration<double>(Clock::now() - c.started_at).count();
    if (c.restarts > 0 || running > up_timeout_s)
      return c.spec->instance + " never came up (" + std::to_string(c.restarts) + " restarts; not heard from in " +
             std::to_string(running) + " s)";
  }
  return "";
}

pid_t start(const ResolvedComponent& c, const std::string& exe, int& fd) {
  return detail::spawn_child({exe, c.config_path}, c.env, fd);
}

void pump(Child& c, std::ostream& out) { detail::pump_lines(c.fd, c.partial, c.spec->instance, out); }

}  // namespace

std::string find_executable(const std::string& exe, const std::string& bin_dir) {
  namespace fs = std::filesystem;
  if (!bin_dir.empty()) return (fs::path(bin_dir) / exe).string();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec).parent_path();
  if (fs::exists(self / exe)) return (self / exe).string();
  if (const auto it = kBuildDirs.find(exe); it != kBuildDirs.end()) {
    const fs::path p = self / ".." / ".." / it->second / exe;
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  }
  return exe;
}

int supervise(const ResolvedDeployment& d, const SupervisorOptions& o, const std::atomic<bool>& stop, std::ostream& out) {
  DUET_THROW_UNLESS(ConfigError, o.all_hosts || !o.host.empty(), "duet launch: give --host NAME or --all-hosts");
  if (!o.all_hosts)
    DUET_THROW_UNLESS(ConfigError, std::find(d.hosts.begin(), d.hosts.end(), o.host) != d.hosts.end(), d.path, ": no host '",
                      o.host, "'");
  const std::vector<ResolvedComponent> specs = components_of(d, o.all_hosts ? "" : o.host);
  // One participant per (backend, domain) to watch the health topics: that is how "up" is decided.
  // Health topics decide when a component is up.
  auto watchers = std::make_unique<ParticipantPool>(d.enclave("launch"));
  std::vector<Child> children(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    children[i].spec = &specs[i];
    children[i].health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(watchers->get(specs[i]), specs[i].health_topic,
                                                                                mw::command_qos());
  }
  // Health readers of components on other hosts, by instance.
  std::map<std::string, std::pair<const ResolvedComponent*, std::unique_ptr<mw::Subscriber<mw::ComponentHealth>>>> remote;
  // Fast DDS 2.9 with DDS-Security sometimes leaves one pair of participants unmatched for good (the launcher and
  // one component, seen here once in ~10 secure launches): the watchers are built again, new participants and new
  // handshakes, when a running component has not been heard from for a third of the up timeout.
  const auto rewatch = [&] {
    for (Child& c : children) c.health.reset();
    for (auto& [name, r] : remote) r.second.reset();
    watchers = std::make_unique<ParticipantPool>(d.enclave("launch"));
    for (Child& c : children)
      c.health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(watchers->get(*c.spec), c.spec->health_topic, mw::command_qos());
    for (auto& [name, r] : remote)
      r.second = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(watchers->get(*r.first), r.first->health_topic, mw::command_qos());
  };
  const auto t_start = Clock::now();
  const auto log = [&](const std::string& s) { out << "[launch] " << s << '\n' << std::flush; };
  const auto launch = [&](Child& c) {
    c.pid = start(*c.spec, find_executable(c.spec->executable, o.bin_dir), c.fd);
    c.up = false;
    c.started_at = Clock::now();
    log("started " + c.spec->instance + " (" + c.spec->kind + ", " + c.spec->backend + " domain " + std::to_string(c.spec->domain) +
        ") pid " + std::to_string(c.pid));
  };
  const auto stop_all = [&] {
    for (auto it = children.rbegin(); it != children.rend(); ++it) {  // reverse start order
      if (it->pid <= 0) continue;
      kill(it->pid, SIGTERM);
      const auto deadline = Clock::now() + std::chrono::seconds(5);
      int st = 0;
      while (waitpid(it->pid, &st, WNOHANG) == 0) {
        pump(*it, out);
        if (Clock::now() > deadline) {
          kill(it->pid, SIGKILL);
          waitpid(it->pid, &st, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      pump(*it, out);
      log("stopped " + it->spec->instance);
      it->pid = -1;
    }
  };
  std::string failure;
  int task_verdict = -1;
  check_shared_memory(d);
  RoudiService roudi;  // declared before the children are started, destroyed after they are stopped
  if (needs_roudi(d, o.all_hosts ? "" : o.host)) failure = roudi.start(kRoudiService, o.up_timeout_s, out);
  if (o.until_task_done)
    DUET_THROW_UNLESS(ConfigError,
                      std::any_of(specs.begin(), specs.end(), [](const auto& c) { return c.kind == "planner"; }),
                      d.path, ": --until-task-done needs a planner component on the launched host(s)");
  // Start in dependency order: each waits for the components it comes after to be up — on this host, or on
  // another host of the deployment (seen through its health topic over the network).
  for (Child& c : children) {
    if (!failure.empty()) break;
    for (const std::string& dep : c.spec->after) {
      Child* local = nullptr;
      for (Child& other : children)
        if (other.spec->instance == dep) local = &other;
      bool* up = local ? &local->up : nullptr;
      bool remote_up = false;
      std::string where;
      if (!local) {
        const auto it = std::find_if(d.components.begin(), d.components.end(), [&](const auto& x) { return x.instance == dep; });
        if (it == d.components.end()) continue;  // validated at load time
        auto& r = remote[dep];
        if (!r.second) r = {&*it, std::make_unique<mw::Subscriber<mw::ComponentHealth>>(watchers->get(*it), it->health_topic, mw::command_qos())};
        up = &remote_up;
        where = " (on host " + it->host + ")";
      }
      const auto reader = [&]() { return local ? local->health.get() : remote[dep].second.get(); };
      const auto begun = Clock::now();
      const auto deadline = begun + std::chrono::duration<double>(o.up_timeout_s);
      auto next_rewatch = begun + std::chrono::duration<double>(o.up_timeout_s / 3);
      mw::ComponentHealth h;
      while (!*up && !stop && Clock::now() < deadline) {
        for (Child& p : children) pump(p, out);
        if (std::string why = roudi.poll(out); !why.empty()) {  // while the host's components still come up, too
          failure = std::move(why);
          break;
        }
        if (local && local->pid > 0) {  // a dependency that exited before it was up fails the launch now, saying how
          int st = 0;
          if (waitpid(local->pid, &st, WNOHANG) == local->pid) {
            pump(*local, out);
            local->pid = -1;
            local->failed = true;
            failure = dep + " " + detail::how_it_ended(st) + " before it was up";
            break;
          }
        }
        if (local && local->pid > 0 && Clock::now() >= next_rewatch) {
          log(dep + " runs but has not been heard from in " +
              std::to_string(std::chrono::duration<double>(Clock::now() - begun).count()) + " s: joining the domain again");
          rewatch();
          next_rewatch = Clock::now() + std::chrono::duration<double>(o.up_timeout_s / 3);
        }
        mw::Subscriber<mw::ComponentHealth>* sub = reader();
        if (sub->wait_for_data(20000000) && sub->take(h) && mw::check_sample(h).ok()) {  // a malformed one proves nothing
          *up = true;
          if (local) local->ever_up = true;
          log(dep + " is up" + where);
        }
      }
      if (!failure.empty()) break;
      if (!*up && !stop) failure = dep + where + " did not publish its health within " + std::to_string(o.up_timeout_s) + " s";
    }
    if (!failure.empty() || stop) break;
    launch(c);
  }
  // Supervise.
  while (failure.empty() && !stop && task_verdict < 0) {
    if (o.duration_s >= 0 && std::chrono::duration<double>(Clock::now() - t_start).count() >= o.duration_s) break;
    if (std::string why = roudi.poll(out); !why.empty()) {
      failure = std::move(why);
      break;
    }
    for (Child& c : children) {
      pump(c, out);
      mw::ComponentHealth h;
      while (c.health->take(h))
        if (!c.up && mw::check_sample(h).ok()) {
          c.up = c.ever_up = true;
          log(c.spec->instance + " is up");
        }
      if (c.pid > 0) {
        int st = 0;
        if (waitpid(c.pid, &st, WNOHANG) == c.pid) {
          pump(c, out);
          const bool clean = WIFEXITED(st) && WEXITSTATUS(st) == 0;
          const std::string how = detail::how_it_ended(st);
          c.pid = -1;
          if (o.until_task_done && c.spec->kind == "planner") {
            task_verdict = clean ? 0 : 1;
            log(std::string("task ") + (clean ? "done" : "FAILED") + ": planner " + how);
            if (!clean) failure = "the task failed (planner " + how + ")";
            break;
          }
          // Status 2 is a configuration error (or a refused duplicate): running it again cannot help.
          const bool config_error = WIFEXITED(st) && WEXITSTATUS(st) == 2;
          const bool again = !config_error && (c.spec->restart == "always" || (c.spec->restart == "on-failure" && !clean));
          if (again && c.restarts < o.max_restarts) {
            const double backoff = std::min(8.0, 0.5 * static_cast<double>(1 << c.restarts));
            c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(backoff));
            ++c.restarts;
            log(c.spec->instance + " " + how + "; restart " + std::to_string(c.restarts) + "/" + std::to_string(o.max_restarts) +
                " in " + std::to_string(backoff) + " s");
          } else if (!clean || again) {
            c.failed = true;
            log(c.spec->instance + " " + how + " and has failed for good");
            if (!c.spec->optional) failure = c.spec->instance + " " + how + (again ? " after " + std::to_string(c.restarts) + " restarts" : "");
          } else {
            log(c.spec->instance + " " + how);
          }
        }
      } else if (!c.failed && c.restart_at != Clock::time_point{} && Clock::now() >= c.restart_at) {
        c.restart_at = {};
        launch(c);
        log("restarted " + c.spec->instance);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (failure.empty() && !stop) failure = never_up(children, o.up_timeout_s);
  stop_all();
  roudi.stop(out);
  if (!failure.empty()) {
    log("FAILED: " + failure);
    return 1;
  }
  return 0;
}

}  // namespace duet::launch
