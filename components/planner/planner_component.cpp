// SPDX-License-Identifier: Apache-2.0
#include "planner_component.hpp"

#include <algorithm>
#include <chrono>
#include <thread>
#include <memory>
#include <vector>

#include "duet/mw/participant.hpp"
#include "duet/plan/planner.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/rt/health_reporter.hpp"
#include "duet/rt/log.hpp"
#include "duet/rt/periodic_loop.hpp"
#include "duet/rt/set_arrivals.hpp"
#include "duet/rt/sole_writer_guard.hpp"
#include "duet/rt/state_set_trigger.hpp"
#include "duet/rt/wakeup.hpp"
#include "duet/mw/topics.hpp"
#include "cycle_timeline.hpp"

namespace duet::components {
namespace {

struct Link {  // one subsystem's topics
  std::unique_ptr<mw::Subscriber<mw::KinematicState>> state;
  std::unique_ptr<mw::Publisher<mw::JointVelocityCommand>> command;
  std::unique_ptr<rt::SoleWriterGuard<mw::JointVelocityCommand>> commanders;  // one commander per subsystem
  std::unique_ptr<mw::Subscriber<mw::ComponentHealth>> health;  // its `fault` makes it stale
};

using FesPublishers = std::vector<std::unique_ptr<mw::Publisher<mw::FesCommand>>>;

void emit(const plan::Outputs& out, std::vector<Link>& links, FesPublishers& fes, mw::Publisher<mw::TaskStatus>& status,
          const std::string& me, CycleTimeline* timeline = nullptr) {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (out.commands[i].send) {
      links[i].command->publish(out.commands[i].msg);
      if (timeline) timeline->wrote(i, rt::mono_ns());
    }
  for (std::size_t f = 0; f < fes.size(); ++f)
    if (out.fes[f].send) fes[f]->publish(out.fes[f].msg);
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
    if (const std::string odd = g.liveliness_anomaly(); !odd.empty()) rt::log_info(me, "commander watch: " + odd);
    if (w == rt::WriterVerdict::kIntruded && g.last_count() != reported) {
      rt::log_warn(me, "a second commander appeared on " + g.topic() + " (" + std::to_string(g.last_count()) +
                           " live writers); the subsystems refuse its commands");
      reported = g.last_count();
    }
    in.states[i].live_writers = links[i].state->status().alive_writers;
  }
}

// A commander already at work is visible in its subsystems' states before DDS discovery shows its writer: their
// applied cycle advances while this planner, which has never commanded, listens. Discovery alone was not enough — in
// a clean-clone run a second planner saw the first's command writer 1 s after joining, past its settling, and
// commanded beside it. A restarted planner is not fooled by its predecessor: expired commands change no cycle.
void check_applied_cycles(std::vector<Link>& links, const plan::Inputs& in, plan::Planner& planner, plan::Outputs& out,
                          std::vector<std::int64_t>& first_applied) {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (!in.states[i].have) continue;
    const auto c = static_cast<std::int64_t>(in.states[i].msg.applied_cycle);
    if (first_applied[i] < 0) first_applied[i] = c;
    else if (c != first_applied[i])
      return planner.fail("another commander writes " + links[i].commanders->topic() + " ('" + planner.subsystems()[i] +
                              "' applies commands this planner never sent): refusing to command alongside it",
                          rt::wall_ns(), out);
  }
}

// How long a planner listens before its first command: DDS discovery of an existing commander takes tens of ms on a
// LAN. And never before it has heard every subsystem: their participants found is the proof that discovery has run
// (on a loaded machine it took longer than this window: a clean-clone run's second planner commanded before it saw
// the first).
constexpr std::int64_t kDiscoverySettleNs = 500000000;
constexpr std::int64_t kSettleLimitNs = 3000000000;

// The planner's DDS side: one participant and every endpoint on it. Rebuilt as a whole when discovery left a pair
// unmatched (see kRewireNs).
struct Wiring {
  std::unique_ptr<mw::Participant> participant;  // first: destroyed last
  std::vector<Link> links;
  std::vector<std::unique_ptr<mw::Subscriber<mw::HumanState>>> frames;
  FesPublishers fes;
  std::unique_ptr<mw::Publisher<mw::TaskStatus>> status;
  std::unique_ptr<rt::HealthReporter> health;
  std::unique_ptr<mw::Subscriber<mw::TaskEvent>> events;  // duet task event NAME
};

std::unique_ptr<Wiring> wire(const plan::Planner& planner, std::int64_t period_ns, bool on_states, rt::Wakeup& wakeup,
                             rt::SetArrivals& arrivals, CycleTimeline* timeline) {
  const config::PlannerConfig& pc = planner.setup().planner;
  auto w = std::make_unique<Wiring>();
  w->participant = mw::Participant::create(rt::participant_options(pc.dds(), planner.setup().origin));
  mw::Participant& participant = *w->participant;
  w->links.resize(planner.subsystems().size());
  for (std::size_t i = 0; i < w->links.size(); ++i) {
    Link& l = w->links[i];
    const std::string base = mw::instance_prefix(pc.robot_name(), planner.subsystems()[i]);
    const auto& ref = pc.subsystems(static_cast<int>(i));
    const std::string topic = ref.state_topic().empty() ? "state" : ref.state_topic();
    // A subsystem with its own stale limit (a person at the tracker's rate) publishes slower than the planner runs:
    // its deadline and lease follow that limit, not the planner's period.
    const std::int64_t period = ref.stale_after_s() > 0 ? static_cast<std::int64_t>(ref.stale_after_s() * 1e9 / 3) : period_ns;
    l.state = std::make_unique<mw::Subscriber<mw::KinematicState>>(participant, base + topic, mw::state_qos(period));
    if (on_states || timeline)
      l.state->on_data([&wakeup, &arrivals, on_states, timeline, i] {
        if (timeline) timeline->arrived(i);
        if (on_states && arrivals.arrive(i)) wakeup.notify();  // the first of a cycle and the one completing the set
      });
    // With a liveliness lease, a dead planner stops counting as a commander after kCommandLeaseNs.
    mw::Qos cq = mw::command_qos();
    cq.liveliness_lease_ns = rt::kCommandLeaseNs;
    l.command = std::make_unique<mw::Publisher<mw::JointVelocityCommand>>(participant, base + "command", cq);
    l.commanders = std::make_unique<rt::SoleWriterGuard<mw::JointVelocityCommand>>(participant, base + "command", rt::mono_ns(),
                                                                                  rt::kCommandLeaseNs);
    l.health = std::make_unique<mw::Subscriber<mw::ComponentHealth>>(participant, base + "health", mw::command_qos());
  }
  // Frames named by `from` references. No deadline or lease: a tracker's rate is its own (10 Hz here), and the age
  // check is the planner's.
  for (const std::string& f : planner.frame_sources())
    w->frames.push_back(std::make_unique<mw::Subscriber<mw::HumanState>>(participant, mw::topic(pc.robot_name(), f, "state"),
                                                                        mw::Qos{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0}));
  // FES of the people an action commands (hand open at the end of algorithm 5.1's reaching).
  for (const std::string& f : planner.fes_targets())
    w->fes.push_back(std::make_unique<mw::Publisher<mw::FesCommand>>(participant, mw::topic(pc.robot_name(), f, "fes"), mw::command_qos()));
  mw::Qos eq = mw::command_reader_qos();
  w->events = std::make_unique<mw::Subscriber<mw::TaskEvent>>(participant, mw::topic(pc.robot_name(), pc.instance(), "event"), eq);
  w->status = std::make_unique<mw::Publisher<mw::TaskStatus>>(participant, mw::topic(pc.robot_name(), pc.instance(), "status"),
                                                             mw::command_qos());
  w->health = std::make_unique<rt::HealthReporter>(participant, mw::topic(pc.robot_name(), pc.instance(), "health"),
                                                   pc.instance(), "planner", pc.rate_hz());
  return w;
}

// Fast DDS 2.9 with DDS-Security sometimes leaves one pair of participants unmatched for good (seen here in ~1 of 6
// secure launches: every other subsystem's state arrives, one never does, for minutes). A planner that has heard
// from some subsystems but never from another this long after wiring builds its participant again — a new
// participant, new handshakes — at most kMaxRewires times. A subsystem that is simply not running costs a few
// rebuilds and a log line each.
constexpr std::int64_t kRewireNs = 5000000000;
constexpr int kMaxRewires = 3;
// How long a stopping planner waits for its subsystems to report that they applied its last (zero) commands.
constexpr std::int64_t kStopAckNs = 300000000;

}  // namespace

int run_planner(const plan::PlannerSetup& setup, const std::atomic<bool>& stop) {
  plan::Planner planner(setup);
  const config::PlannerConfig& pc = planner.setup().planner;
  const std::string& me = pc.instance();
  rt::PeriodicLoop loop(pc.rate_hz(), &stop);
  rt::Wakeup wakeup(&stop);
  const bool on_states = pc.trigger() == "states";
  rt::StateSetTrigger trigger(planner.subsystems().size(), loop.period_ns());
  const std::unique_ptr<CycleTimeline> timeline = CycleTimeline::from_environment(planner.subsystems().size());
  rt::SetArrivals arrivals(planner.subsystems().size());
  std::unique_ptr<Wiring> w = wire(planner, loop.period_ns(), on_states, wakeup, arrivals, timeline.get());
  plan::Inputs in = planner.make_inputs();
  plan::Outputs out = planner.make_outputs();
  mw::KinematicState state_in;
  mw::HumanState frame_in;
  mw::ComponentHealth health_in;
  mw::TaskEvent event_in;
  const auto take_all = [&](std::int64_t now) {
    for (std::size_t i = 0; i < w->links.size(); ++i)
      while (w->links[i].state->take(state_in)) {
        in.offer_state(i, state_in, planner.subsystems()[i], now);
        trigger.arrived(i, now);
        arrivals.arrive(i);  // taken before a listener said so: still this cycle's
        if (timeline && in.states[i].have) timeline->taken(i, in.states[i].msg.header.stamp_ns);  // offer_state swapped it in
      }
    for (std::size_t f = 0; f < w->frames.size(); ++f)
      while (w->frames[f]->take(frame_in)) in.offer_frame(f, frame_in, now);
    for (std::size_t i = 0; i < w->links.size(); ++i)
      while (w->links[i].health->take(health_in)) in.offer_health(i, health_in);
    while (w->events->take(event_in)) {
      const mw::SampleProblem bad = mw::check_sample(event_in);
      if (bad) rt::log_warn(me, std::string("task event refused: ") + bad.text());
      else in.events.push_back(event_in.name);
    }
  };
  rt::log_info(me, "waiting for " + std::to_string(w->links.size()) + " subsystem(s); task '" + setup.task.name() + "' with " +
                       std::to_string(setup.task.phases_size()) + " phase(s); cycle on " + pc.trigger());
  int reported = 1;  // commanders last reported
  // Discovery settles before the first command: a commander already on the domain is seen (and this planner
  // refuses) before this one has written anything (found by the fault suite: a planner started 1.6 s after another
  // commanded for 80 ms before its check ran, and the running one, still within its first 3 s, gave way too).
  std::int64_t started = rt::mono_ns();
  std::int64_t heard_all_at = 0;  // the first cycle with a state from every subsystem
  std::int64_t commanding_since = 0;
  std::vector<std::int64_t> first_applied(w->links.size(), -1);  // per subsystem: the applied cycle first heard
  int rewires = 0;
  while (!stop && !planner.finished()) {
    std::int64_t wake = 0;
    if (on_states) {
      for (wake = rt::mono_ns(), take_all(wake); !stop && !trigger.due(wake); wake = rt::mono_ns(), take_all(wake))
        wakeup.wait_until(trigger.deadline());
      trigger.started(wake);
      arrivals.reset();
      loop.mark_wake(wake);
    } else {
      wake = loop.wait_next();
      take_all(wake);
    }
    in.now_ns = wake;
    in.stamp_ns = rt::wall_ns();
    if (rewires < kMaxRewires && wake - started > kRewireNs) {
      std::size_t heard = 0, silent = 0;
      for (std::size_t i = 0; i < in.states.size(); ++i) (in.states[i].have ? heard : silent) += 1;
      if (heard > 0 && silent > 0) {
        std::string names;
        for (std::size_t i = 0; i < in.states.size(); ++i)
          if (!in.states[i].have) names += (names.empty() ? "'" : ", '") + planner.subsystems()[i] + "'";
        ++rewires;
        std::string stalled;  // which handshakes never ended, where the vendor says (Fast DDS with security)
        for (const std::string& h : w->participant->unfinished_handshakes(kRewireNs / 2)) stalled += "; " + h;
        rt::log_warn(me, "no state from " + names + " " + std::to_string((wake - started) / 1000000000) + " s after joining the domain, "
                         "while the others' arrive: building this planner's participant again (" + std::to_string(rewires) +
                         "/" + std::to_string(kMaxRewires) + "; DDS discovery left a pair unmatched" +
                         (stalled.empty() ? std::string() : "; handshakes not finished: " + stalled.substr(2)) + ")");
        planner.zero(rt::wall_ns(), out);
        emit(out, w->links, w->fes, *w->status, me);
        w.reset();  // the old participant leaves before the new one joins: no second commander from this process
        w = wire(planner, loop.period_ns(), on_states, wakeup, arrivals, timeline.get());
        // What was heard belongs to the participant that heard it: a subsystem the old one heard and the new one
        // never does is just as unmatched (a CI run: arm_left heard before the rebuild, never after it, and its
        // carried-over state kept this rule from firing again for 240 s).
        in = planner.make_inputs();
        trigger = rt::StateSetTrigger(planner.subsystems().size(), loop.period_ns());
        arrivals.reset();
        started = rt::mono_ns();
        heard_all_at = 0;
        commanding_since = 0;
        first_applied.assign(w->links.size(), -1);
        reported = 1;
        loop.end_cycle(rt::mono_ns());
        continue;
      }
    }
    w->health->maybe_publish(wake, loop, 0, 0, "active", planner.last_reason());
    if (heard_all_at == 0 && std::all_of(in.states.begin(), in.states.end(), [](const auto& s) { return s.have; })) heard_all_at = wake;
    // At least kDiscoverySettleNs from joining, and until every subsystem has been heard (a subsystem never heard
    // does not hold the planner back for more than kSettleLimitNs: it then runs and reports what is stale).
    const bool settling = wake - started < kDiscoverySettleNs || (heard_all_at == 0 && wake - started < kSettleLimitNs);
    const bool young = commanding_since == 0 || wake - commanding_since < rt::SoleWriterGuard<mw::JointVelocityCommand>::kEstablishNs;
    if (young || loop.cycles() % 50 == 1)  // one commander, one publisher each: every cycle until established
      check_writers(w->links, in, planner, out, wake, commanding_since, me, reported);
    if (commanding_since == 0 && planner.state().cycle == 0) check_applied_cycles(w->links, in, planner, out, first_applied);
    if (settling || commanding_since == 0) {
      if (planner.finished()) {  // refused before its first command: say so, write no command at all
        for (auto& c : out.commands) c.send = false;
        emit(out, w->links, w->fes, *w->status, me);
        return plan::exit_code(planner.verdict());
      }
      if (settling) {
        loop.end_cycle(rt::mono_ns());
        continue;
      }
    }
    if (commanding_since == 0) commanding_since = wake;
    if (!planner.finished()) {
      const auto t0 = rt::mono_ns();
      planner.step(in, out);
      const auto t1 = rt::mono_ns();
      out.status.compute_time_us = static_cast<double>(t1 - t0) / 1e3;
      in.events.clear();
      if (timeline) {
        timeline->woke(wake);
        timeline->stepped(t1);
      }
    }
    emit(out, w->links, w->fes, *w->status, me, timeline.get());
    if (timeline) timeline->commit();
    loop.end_cycle(rt::mono_ns());
  }
  planner.zero(rt::wall_ns(), out);
  emit(out, w->links, w->fes, *w->status, me);
  // The stop is a reliable sample, but one whose writer leaves at once may never arrive (seen with Fast DDS under
  // load: one arm went on with its last motion until the command expired, 50 ms, while the other stopped). Stay on the
  // domain until every commanded subsystem reports the stop's cycle, or kStopAckNs.
  for (const std::int64_t until = rt::mono_ns() + kStopAckNs; rt::mono_ns() < until;) {
    take_all(rt::mono_ns());
    if (planner.applied_everywhere(in)) break;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(loop.period_ns(), 1000000)));  // a bounded poll
  }
  if (timeline) {
    try {
      timeline->write(planner.subsystems());
    } catch (const std::exception& e) {
      rt::log_warn(me, e.what());
    }
  }
  return plan::exit_code(planner.verdict());
}

}  // namespace duet::components
