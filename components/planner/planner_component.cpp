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
#include "duet/rt/state_set_trigger.hpp"
#include "duet/rt/wakeup.hpp"

namespace duet::components {
namespace {

struct Link {  // one subsystem's topics
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  std::unique_ptr<rt::SoleWriterGuard<mw::JointVelocityCommand>> commanders;  // one commander per subsystem
  std::unique_ptr<mw::Subscriber<mw::ComponentHealth>> health;  // its `fault` makes it stale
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

// One commander and one publisher per subsystem (issue #11, class 4): a newcomer commander refuses to command
// alongside an established one; a second state publisher makes the subsystem stale (plan::StateInput::live_writers).
void check_writers(std::vector<Link>& links, plan::Inputs& in, plan::Planner& planner, plan::Outputs& out, std::int64_t now,
                   std::int64_t commanding_since, const std::string& me, int& reported) {
  for (std::size_t i = 0; i < links.size(); ++i) {
    rt::SoleWriterGuard<mw::JointVelocityCommand>& g = *links[i].commanders;
    const rt::WriterVerdict w = g.check_commander(now, commanding_since);
    if (w == rt::WriterVerdict::kNewcomer)
      return planner.fail("another commander writes " + g.topic() + " (" + std::to_string(g.last_count()) +
                              " live writers): refusing to command alongside it", rt::wall_ns(), out);
    if (w == rt::WriterVerdict::kIntruded && g.last_count() != reported) {
      rt::log_warn(me, "a second commander appeared on " + g.topic() + " (" + std::to_string(g.last_count()) +
                           " live writers); the subsystems refuse its commands");
      reported = g.last_count();
    }
    in.states[i].live_writers = links[i].state->status().alive_writers;
  }
}

}  // namespace

// How long a planner listens before its first command (DDS discovery of an existing commander: tens of ms on a LAN).
constexpr std::int64_t kDiscoverySettleNs = 500000000;

int run_planner(const plan::PlannerSetup& setup, const std::atomic<bool>& stop) {
  plan::Planner planner(setup);
  const config::PlannerConfig& pc = planner.setup().planner;
  const std::string& me = pc.instance();
  auto participant = mw::Participant::create(rt::participant_options(pc.dds(), setup.origin));
  rt::PeriodicLoop loop(pc.rate_hz(), &stop);
  rt::Wakeup wakeup(&stop);
  const bool on_states = pc.trigger() == "states";
  rt::StateSetTrigger trigger(planner.subsystems().size(), loop.period_ns());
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
    links[i].health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(*participant, base + "health", mw::command_qos());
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
  mw::ComponentHealth health_in;
  const auto take_all = [&](std::int64_t now) {
    for (std::size_t i = 0; i < links.size(); ++i)
      while (links[i].state->take(state_in)) {
        in.offer_state(i, state_in, planner.subsystems()[i], now);
        trigger.arrived(i, now);
      }
    for (std::size_t f = 0; f < frames.size(); ++f)
      while (frames[f]->take(frame_in)) in.offer_frame(f, frame_in, now);
    for (std::size_t i = 0; i < links.size(); ++i)
      while (links[i].health->take(health_in)) in.offer_health(i, health_in);
  };
  rt::log_info(me, "waiting for " + std::to_string(links.size()) + " subsystem(s); task '" + setup.task.name() + "' with " +
                       std::to_string(setup.task.phases_size()) + " phase(s); cycle on " + pc.trigger());
  int reported = 1;  // commanders last reported
  // Discovery settles before the first command: a commander already on the domain is seen (and this planner
  // refuses) before this one has written anything (found by the fault suite: a planner started 1.6 s after another
  // commanded for 80 ms before its check ran, and the running one, still within its first 3 s, gave way too).
  const std::int64_t started = rt::mono_ns();
  std::int64_t commanding_since = 0;
  while (!stop && planner.verdict() < 0) {
    std::int64_t wake = 0;
    if (on_states) {
      for (wake = rt::mono_ns(), take_all(wake); !stop && !trigger.due(wake); wake = rt::mono_ns(), take_all(wake))
        wakeup.wait_until(trigger.deadline());
      trigger.started(wake);
      loop.mark_wake(wake);
    } else {
      wake = loop.wait_next();
      take_all(wake);
    }
    in.now_ns = wake;
    in.stamp_ns = rt::wall_ns();
    health.maybe_publish(wake, loop, 0, 0, "active", planner.last_reason());
    const bool settling = wake - started < kDiscoverySettleNs;
    const bool young = commanding_since == 0 || wake - commanding_since < rt::SoleWriterGuard<mw::JointVelocityCommand>::kEstablishNs;
    if (young || loop.cycles() % 50 == 1)  // one commander, one publisher each: every cycle until established
      check_writers(links, in, planner, out, wake, commanding_since, me, reported);
    if (settling || commanding_since == 0) {
      if (planner.verdict() >= 0) {  // refused before its first command: say so, write no command at all
        for (auto& c : out.commands) c.send = false;
        emit(out, links, status_pub, me);
        return planner.verdict();
      }
      if (settling) {
        loop.end_cycle(rt::mono_ns());
        continue;
      }
    }
    if (commanding_since == 0) commanding_since = wake;
    if (planner.verdict() < 0) {
      const auto t0 = rt::mono_ns();
      planner.step(in, out);
      out.status.compute_time_us = static_cast<double>(rt::mono_ns() - t0) / 1e3;
    }
    emit(out, links, status_pub, me);
    loop.end_cycle(rt::mono_ns());
  }
  planner.zero(rt::wall_ns(), out);
  emit(out, links, status_pub, me);
  return planner.verdict() < 0 ? 0 : planner.verdict();
}

}  // namespace duet::components
