// SPDX-License-Identifier: Apache-2.0
// duet_mujoco_world CONFIG.yaml [--print-mjcf] — the physics world of a deployment (issue #14): owns one MuJoCo model
// (libs/physics/world.hpp), steps it at its timestep paced by the wall clock, serves each simulated subsystem's
// joints to its `mujoco` driver on this host and DDS domain (the world bus), and publishes each held object's pose
// and grasp wrenches on duet/<robot>/<instance>/<object>/wrench and its health like a component. Exit 2 on a bad
// world file or scene (file and element named), 1 on a runtime failure, 0 after SIGINT/SIGTERM.
#include <cstring>
#include <iostream>

#include <mujoco/mujoco.h>

#include "duet/error.hpp"
#include "duet/mw/participant.hpp"
#include "duet/physics/world.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/mw/topics.hpp"

namespace duet::components {
namespace {

int run(const std::string& path, bool print_mjcf) {
  auto& stop = rt::install_stop_signals();
  const config::WorldConfig c = physics::load_world_config(path);
  const mw::ParticipantOptions po = rt::participant_options(c.dds(), path);
  if (print_mjcf) {
    physics::World w(path, "");
    std::cout << w.robot_mjcf();
    return 0;
  }
  physics::World world(path, physics::bus_name(po.domain, c.instance()));
  world.bus()->beat(rt::mono_ns());
  auto p = mw::Participant::create(po);
  const std::string base = mw::instance_prefix(c.robot_name(), c.instance());
  rt::PeriodicLoop loop(c.realtime_factor() / c.timestep_s(), &stop);
  std::vector<mw::Wrench> wrenches;
  world.wrenches(rt::wall_ns(), wrenches);
  std::vector<std::unique_ptr<mw::Publisher<mw::Wrench>>> pubs;
  const std::int64_t publish_period = static_cast<std::int64_t>(1e9 / c.publish_rate_hz());
  for (const mw::Wrench& w : wrenches)
    pubs.push_back(std::make_unique<mw::Publisher<mw::Wrench>>(*p, base + w.object + "/wrench", mw::state_qos(publish_period)));
  rt::HealthReporter health(*p, base + "health", c.instance(), "world", c.realtime_factor() / c.timestep_s());
  rt::log_info(c.instance(), "MuJoCo " + std::string(mj_versionString()) + " world of " + std::to_string(c.subsystems_size()) +
                                 " subsystems and " + std::to_string(wrenches.size()) + " held objects, step " +
                                 std::to_string(c.timestep_s() * 1e3) + " ms; bus " + physics::bus_name(po.domain, c.instance()) +
                                 ", " + mw::backend_name(p->backend()) + " domain " + std::to_string(p->domain()));
  std::int64_t next_publish = 0;
  const std::int64_t t0 = rt::mono_ns();
  std::uint64_t instabilities = 0;
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    world.step(wake);
    if (wake >= next_publish) {
      next_publish = wake + publish_period;
      world.wrenches(rt::wall_ns(), wrenches);
      for (std::size_t i = 0; i < wrenches.size(); ++i) pubs[i]->publish(wrenches[i]);
    }
    if (world.instabilities() != instabilities) {
      instabilities = world.instabilities();
      rt::log_warn(c.instance(), "MuJoCo flagged an unstable step at t = " + std::to_string(world.time()) + " s (state reset)");
    }
    if (health.due(wake)) {
      const double wall = 1e-9 * static_cast<double>(wake - t0);
      char line[200];
      std::snprintf(line, sizeof line, "t %.2f s, real-time factor %.3f, unstable steps %llu", world.time(),
                    wall > 0 ? world.time() / wall : 0.0, static_cast<unsigned long long>(instabilities));
      health.maybe_publish(wake, loop, 0, world.refused(), instabilities ? "degraded" : "active", line);
    }
    loop.end_cycle(rt::mono_ns());
  }
  return 0;
}

}  // namespace
}  // namespace duet::components

int main(int argc, char** argv) {
  const bool print = argc == 3 && std::strcmp(argv[2], "--print-mjcf") == 0;
  if (argc != 2 && !print) {
    std::cerr << "usage: duet_mujoco_world CONFIG.yaml [--print-mjcf]   (the physics world of a deployment; DUET_DDS/DUET_DOMAIN)\n";
    return 2;
  }
  try {
    return duet::components::run(argv[1], print);
  } catch (const duet::ConfigError& e) {
    std::cerr << "duet_mujoco_world: " << e.what() << '\n';
    return 2;
  } catch (const duet::ModelError& e) {
    std::cerr << "duet_mujoco_world: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet_mujoco_world: " << e.what() << '\n';
    return 1;
  }
}
