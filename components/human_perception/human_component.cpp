// SPDX-License-Identifier: Apache-2.0
// duet_human_perception CONFIG.yaml — publishes HumanState (hand, wrist, elbow; and the arm's q and Jacobian
// for the fes_arm driver) at the tracker's rate, and the hand as a subsystem (KinematicState with J_H) on .../hand_state;
// takes FesCommands on .../fes and joint-rate commands on .../command for the fes_arm driver.
#include <filesystem>
#include <iostream>
#include <memory>

#include "duet/error.hpp"
#include "duet/mw/participant.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/mw/topics.hpp"
#include "human_core.hpp"

namespace duet::components {

int run_human(const std::string& path) {
  auto& stop = rt::install_stop_signals();
  const config::HumanComponentConfig c = load_human_config(path);
  HumanCore core(c, path, std::filesystem::path(path).parent_path().string());
  auto p = mw::Participant::create(rt::participant_options(c.dds(), path));
  const std::string base = mw::instance_prefix(c.robot_name(), c.instance());
  rt::PeriodicLoop loop(c.rate_hz(), &stop);
  mw::Publisher<mw::HumanState> pub(*p, base + "state", mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::FesCommand> fes(*p, base + "fes", mw::command_reader_qos());
  // The person as a subsystem (thesis §5.2): the hand's pose and Jacobian on a topic of its own (`state` carries the
  // HumanState), and joint-rate commands for a modelled (FES-actuated) arm.
  mw::Publisher<mw::KinematicState> hand_pub(*p, base + "hand_state", mw::state_qos(loop.period_ns()));
  mw::Subscriber<mw::JointVelocityCommand> rates(*p, base + "command", mw::command_reader_qos());
  mw::JointVelocityCommand rate_in;
  rt::HealthReporter health(*p, base + "health", c.instance(), "human_perception", c.rate_hz());
  // A person who reacts watches the planner's progress (sim.react).
  std::unique_ptr<mw::Subscriber<mw::TaskStatus>> watched;
  if (!core.watched_planner().empty())
    watched = std::make_unique<mw::Subscriber<mw::TaskStatus>>(*p, mw::topic(c.robot_name(), core.watched_planner(), "status"),
                                                               mw::command_qos());
  mw::TaskStatus status_in;
  // A replayed log starts when its first reader has matched, so no sample of it is lost to discovery.
  mw::FesCommand incoming;
  mw::SampleInfo info;
  const bool wait_for_reader = c.driver() == "replay";
  bool activated = !wait_for_reader;
  if (activated) core.activate(rt::mono_now());
  rt::log_info(c.instance(), "active: driver " + (c.driver().empty() ? std::string("sim") : c.driver()) + " at " +
                                 std::to_string(c.rate_hz()) + " Hz, " + mw::backend_name(p->backend()) + " domain " +
                                 std::to_string(p->domain()) + ", state on " + base + "state");
  while (!stop) {
    const rt::MonoTime wake(loop.wait_next());
    const rt::WallTime now = rt::wall_now();
    if (!activated) {
      // The script starts when someone listens: to the person (HumanState) or to the hand as a subsystem.
      if (pub.status().matched_readers < 1 && hand_pub.status().matched_readers < 1) continue;
      core.activate(wake);
      activated = true;
    }
    while (fes.take(incoming, &info)) {
      const std::string warning = core.offer_fes(incoming, now, info.writer_id);
      if (!warning.empty()) rt::log_warn(c.instance(), warning);
      if (core.hand_changed()) rt::log_info(c.instance(), core.hand_open() ? "FES: hand open" : "FES: hand closed");
    }
    while (rates.take(rate_in, &info)) core.offer_rates(rate_in, now, info.writer_id);
    while (watched && watched->take(status_in))
      if (mw::check_sample(status_in).ok()) core.offer_status(status_in, wake);
    if (core.step(wake, now)) {
      pub.publish(core.state());
      hand_pub.publish(core.hand_state());
    }
    if (core.health_changed() || health.due(wake.ns)) health.set_device_rejected(core.device_rejected());
    health.report_driver(wake.ns, loop, core.driver_health(), core.health_changed(), core.accepted(), core.rejected(),
                         core.last_error(), c.instance());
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
