// SPDX-License-Identifier: Apache-2.0
#include "planner_component.hpp"

#include <memory>
#include <vector>

#include "duet/mw/participant.hpp"
#include "duet/plan/planner.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/sole_writer_guard.hpp"
#include "duet/rt/wakeup.hpp"

namespace duet::components {
namespace {

struct Link {  // one subsystem's topics
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  std::unique_ptr<rt::SoleWriterGuard<mw::JointVelocityCommand>> commanders;  // one commander per subsystem
  bool fresh{false};  // a state arrived since the last cycle
};

void emit(const plan::Outputs& out, std::vector<Link>& links, mw::Publisher<mw::TaskStatus>& status, const std::string& me) {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (out.commands[i].send) links[i].command->publish(out.commands[i].msg);
  if (out.status_due) status.publish(out.status);
  for (std::size_t l = 0; l < out.log_count; ++l) {
    const plan::LogLine& line = out.log[l];
    if (line.level == plan::LogLevel::kError) rt::log_error(me, line.text);
    else if (line.level == plan::LogLevel::kWarn) rt::log_warn(me, line.text);
    else rt::log_info(me, line.text);
  }
}

}  // namespace

int run_planner(const plan::PlannerSetup& setup, const std::atomic<bool>& stop) {
  plan::Planner planner(setup);
  const config::PlannerConfig& pc = planner.setup().planner;
  const std::string& me = pc.instance();
  auto participant = mw::Participant::create(rt::participant_options(pc.dds(), setup.origin));
  rt::PeriodicLoop loop(pc.rate_hz(), &stop);
  rt::Wakeup wakeup(&stop);
  const bool on_states = pc.trigger() == "states";
  std::vector<Link> links(planner.subsystems().size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string base = "duet/" + pc.robot_name() + "/" + planner.subsystems()[i] + "/";
    links[i].state = std::make_unique<mw::Subscriber<mw::KinematicState>>(*participant, base + "state", mw::state_qos(loop.period_ns()));
    if (on_states) links[i].state->on_data([&wakeup] { wakeup.notify(); });
    // With a liveliness lease, a dead planner stops counting as a commander after kCommandLeaseNs.
    mw::Qos cq = mw::command_qos();
    cq.liveliness_lease_ns = rt::kCommandLeaseNs;
    links[i].command = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(*participant, base + "command", cq);
    links[i].commanders = std::make_unique<rt::SoleWriterGuard<mw::JointVelocityCommand>>(*participant, base + "command", rt::mono_ns());
  }
  // Frames named by `from` references. No deadline or lease: a tracker's rate is its own (10 Hz here), and the age
  // check is the planner's.
  std::vector<std::unique_ptr<mw::Subscriber<mw::HumanState>>> frames;
  for (const std::string& f : planner.frame_sources())
    frames.push_back(std::make_unique<mw::Subscriber<mw::HumanState>>(*participant, "duet/" + pc.robot_name() + "/" + f + "/state",
                                                                     mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0}));
  mw::Publisher<mw::TaskStatus> status_pub(*participant, "duet/" + pc.robot_name() + "/" + me + "/status", mw::command_qos());
  rt::HealthReporter health(*participant, "duet/" + pc.robot_name() + "/" + me + "/health", me, "planner", pc.rate_hz());
  plan::Inputs in = planner.make_inputs();
  plan::Outputs out = planner.make_outputs();
  mw::KinematicState state_in;
  mw::HumanState frame_in;
  const auto take_all = [&](std::int64_t now) {
    for (std::size_t i = 0; i < links.size(); ++i)
      while (links[i].state->take(state_in)) {
        in.offer_state(i, state_in, planner.subsystems()[i], now);
        links[i].fresh = true;
      }
    for (std::size_t f = 0; f < frames.size(); ++f)
      while (frames[f]->take(frame_in)) in.offer_frame(f, frame_in, now);
  };
  const auto all_fresh = [&] {
    for (const Link& l : links) if (!l.fresh) return false;
    return true;
  };
  std::uint64_t guard_cycle = 0;
  int reported_commanders = 1;
  rt::log_info(me, "waiting for " + std::to_string(links.size()) + " subsystem(s); task '" + setup.task.name() + "' with " +
                       std::to_string(setup.task.phases_size()) + " phase(s); cycle on " + pc.trigger());
  std::int64_t last = 0;
  while (!stop && planner.verdict() < 0) {
    std::int64_t wake;
    if (!on_states) {
      wake = loop.wait_next();
      take_all(wake);
    } else {
      // As soon as every subsystem has a new state, but not sooner than 0.9 period after the last cycle; at the
      // latest 1.5 periods after it (the timer fallback that lets a silent subsystem go stale).
      const std::int64_t earliest = last + loop.period_ns() * 9 / 10, latest = last + loop.period_ns() * 3 / 2;
      for (;;) {
        wake = rt::mono_ns();
        take_all(wake);
        if (stop || wake >= latest || (wake >= earliest && all_fresh())) break;
        wakeup.wait_until(all_fresh() ? earliest : latest);
      }
      loop.mark_wake(wake);
      last = wake;
    }
    for (Link& l : links) l.fresh = false;
    in.now_ns = wake;
    in.stamp_ns = rt::wall_ns();
    health.maybe_publish(wake, loop, 0, 0, "active", planner.last_reason());
    // One commander and one publisher per subsystem (issue #11, class 4), checked every 50 cycles.
    if (++guard_cycle % 50 == 1) {
      for (std::size_t i = 0; i < links.size(); ++i) {
        rt::SoleWriterGuard<mw::JointVelocityCommand>& g = *links[i].commanders;
        const rt::WriterVerdict w = g.check(wake);
        if (w == rt::WriterVerdict::kNewcomer) {
          planner.fail("another commander writes " + g.topic() + " (" + std::to_string(g.last_count()) +
                           " live writers): refusing to command alongside it", in.stamp_ns, out);
          break;
        }
        if (w == rt::WriterVerdict::kIntruded && g.last_count() != reported_commanders) {
          rt::log_warn(me, "a second commander appeared on " + g.topic() + " (" + std::to_string(g.last_count()) +
                               " live writers); the subsystems refuse its commands");
          reported_commanders = g.last_count();
        }
        in.states[i].live_writers = links[i].state->status().alive_writers;
      }
    }
    if (planner.verdict() < 0) {
      const auto t0 = rt::mono_ns();
      planner.step(in, out);
      out.status.compute_time_us = static_cast<double>(rt::mono_ns() - t0) / 1e3;
    }
    emit(out, links, status_pub, me);
    loop.end_cycle(rt::mono_ns());
  }
  planner.zero(rt::wall_ns(), out);
  out.status_due = false;
  out.log_count = 0;
  emit(out, links, status_pub, me);
  return planner.verdict() < 0 ? 0 : planner.verdict();
}

}  // namespace duet::components
