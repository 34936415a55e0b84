// SPDX-License-Identifier: Apache-2.0
// duet_human_perception CONFIG.yaml — publishes HumanState (hand, wrist, elbow; and the arm's q and Jacobian
// for the fes_arm driver) at the tracker's rate; takes FesCommands on .../fes for the fes_arm driver.
#include <filesystem>
#include <iostream>

#include "duet/cfg/yaml_proto.hpp"
#include "duet/error.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/command_gate.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/rate.hpp"
#include "human_driver.hpp"

namespace duet::components {

config::HumanComponentConfig load_human_config(const std::string& path) {
  config::HumanComponentConfig c;
  cfg::load_yaml_file(path, c);
  if (c.instance().empty()) c.set_instance("human");
  DUET_THROW_UNLESS(ConfigError, !c.robot_name().empty(), path, ": robot_name: missing (the robot's name in topics)");
  cfg::check_name(c.instance(), path, "instance");
  cfg::check_name(c.robot_name(), path, "robot_name");
  if (c.frame_id().empty()) c.set_frame_id("world");
  c.set_rate_hz(rt::resolve_rate_hz(c.has_rate_hz(), c.rate_hz(), 10, path, 2000));
  if (c.command_timeout_s() == 0) c.set_command_timeout_s(0.5);
  return c;
}

int run_human(const std::string& path) {
  auto& stop = rt::install_stop_signals();
  const config::HumanComponentConfig c = load_human_config(path);
  auto driver = make_human_driver(c, path, std::filesystem::path(path).parent_path().string());
  auto p = mw::Participant::create(rt::participant_options(c.dds(), path));
  const std::string base = "duet/" + c.robot_name() + "/" + c.instance() + "/";
  rt::PeriodicLoop loop(c.rate_hz(), &stop);
  mw::Publisher<mw::HumanState> pub(*p, base + "state", mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::FesCommand> fes(*p, base + "fes", mw::command_reader_qos());
  rt::HealthReporter health(*p, base + "health", c.instance(), "human_perception", c.rate_hz());
  mw::HumanState s;
  s.header.frame_id = c.frame_id();
  mw::FesCommand cmd, incoming;
  mw::SampleInfo info;
  // One commander of the person's muscles (issue #11, class 4), as the command gate does for an arm: the writer of
  // the first accepted FesCommand owns the stream until it has been silent for 1 s.
  std::uint64_t fes_owner = 0;
  bool fes_owned = false;
  std::int64_t fes_owner_last = 0;
  std::int64_t cmd_until = 0;
  std::uint64_t accepted = 0, rejected = 0;
  std::string last_error;
  // A replayed log starts when its first reader has matched, so no sample of it is lost to discovery.
  const bool wait_for_reader = c.driver() == "replay";
  std::int64_t t0 = wait_for_reader ? -1 : rt::mono_ns();
  rt::log_info(c.instance(), "active: driver " + (c.driver().empty() ? std::string("sim") : c.driver()) + " at " +
                                 std::to_string(c.rate_hz()) + " Hz, " + mw::backend_name(p->backend()) + " domain " +
                                 std::to_string(p->domain()) + ", state on " + base + "state");
  while (!stop) {
    const std::int64_t wake = loop.wait_next();
    const std::int64_t now = rt::wall_ns();
    if (t0 < 0) {
      if (pub.status().matched_readers < 1) continue;
      t0 = wake;
    }
    const double t = static_cast<double>(wake - t0) * 1e-9;
    while (fes.take(incoming, &info)) {
      if (fes_owned && info.writer_id != fes_owner && now - fes_owner_last > rt::CommandGate::kOwnerReleaseNs) fes_owned = false;
      if (fes_owned && info.writer_id != fes_owner) {
        ++rejected;
        last_error = "FesCommand " + std::to_string(incoming.header.seq) +
                     " rejected: from a second commander — the owner's command goes on";
        if (rejected % 1000 == 1) rt::log_warn(c.instance(), last_error);
        continue;
      }
      cmd = incoming;
      if (cmd.valid_until_ns >= now && std::isfinite(cmd.elbow_flexion_angle)) {
        ++accepted;
        fes_owned = true;
        fes_owner = info.writer_id;
        fes_owner_last = now;
        cmd_until = std::min(cmd.valid_until_ns, now + static_cast<std::int64_t>(c.command_timeout_s() * 1e9));
      } else {
        ++rejected;
        cmd_until = 0;
        last_error = "FesCommand " + std::to_string(cmd.header.seq) + " rejected: " +
                     (std::isfinite(cmd.elbow_flexion_angle) ? "past its validity deadline" : "not finite") + " — stimulation off";
        rt::log_warn(c.instance(), last_error);
      }
    }
    driver->command(t, cmd, now <= cmd_until);
    if (driver->read(t, s)) {
      s.header.stamp_ns = now;
      ++s.header.seq;
      pub.publish(s);
    }
    health.maybe_publish(wake, loop, accepted, rejected, "active", last_error);
    loop.end_cycle(rt::mono_ns());
  }
  return 0;
}

}  // namespace duet::components

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: duet_human_perception CONFIG.yaml\n";
    return 2;
  }
  try {
    return duet::components::run_human(argv[1]);
  } catch (const duet::ConfigError& e) {
    std::cerr << "duet_human_perception: " << e.what() << '\n';
    return 2;
  } catch (const duet::ModelError& e) {
    std::cerr << "duet_human_perception: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "duet_human_perception: " << e.what() << '\n';
    return 1;
  }
}
