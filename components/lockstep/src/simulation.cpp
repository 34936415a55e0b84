// SPDX-License-Identifier: Apache-2.0
#include "duet/lockstep/simulation.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>

#include "arm_core.hpp"
#include "base_core.hpp"
#include "duet/error.hpp"
#include "duet/physics/world.hpp"
#include "duet/plan/planner.hpp"
#include "duet/rt/clock.hpp"
#include "duet/rt/dds_settings.hpp"
#include "duet/mw/topics.hpp"
#include "human_core.hpp"
#include "pipe.hpp"
#include "status_csv.hpp"
#include "taps.hpp"

namespace duet::lockstep {
namespace {

// Simulated clocks: the monotonic one starts at 1 s (0 is nobody's "now"), the wall one at 2026-01-01T00:00:00Z
// plus the monotonic time — fixed, so that stamps, recordings and CSVs are the same on every run.
constexpr std::int64_t kMonoOrigin = 1000000000;
constexpr std::int64_t kWallEpoch = 1767225600LL * 1000000000LL;
// The writer id every simulated publisher has (one commander per subsystem, as the gate expects).
constexpr std::uint64_t kSimWriter = 1;

std::int64_t period_of(double rate_hz) { return static_cast<std::int64_t>(std::llround(1e9 / rate_hz)); }

// A topic's subscribers in the simulation: one pipe each.
template <typename T>
struct Topic {
  std::string name;
  std::vector<Pipe<T>*> subscribers;
  int tap{-1};
};

// The component being simulated: its period, when it is next due, and how it runs one cycle.
struct Node {
  std::string instance, kind;
  std::int64_t period{0}, next{0};
  virtual ~Node() = default;
  virtual void cycle(std::int64_t now, std::int64_t wall) = 0;
};

struct Clock {
  std::int64_t delay{0};  // transport delay, ns
  Taps* taps{nullptr};
};

template <typename T>
void publish(Topic<T>& t, const T& v, std::int64_t now, std::int64_t wall, const Clock& c) {
  for (Pipe<T>* p : t.subscribers) p->push(now + c.delay, v);
  if (t.tap >= 0) c.taps->publish(t.tap, v, wall);
}

// A subsystem's ComponentHealth in the simulation: at once when its driver's level changes, else every 0.5 s of
// simulated time (as the processes report).
struct HealthOut {
  Topic<mw::ComponentHealth>* topic{nullptr};
  mw::ComponentHealth msg;
  std::int64_t last{-1};
  void maybe(bool changed, const rt::DriverHealth& d, std::uint64_t accepted, std::uint64_t rejected, std::int64_t now,
             std::int64_t wall, const Clock& c) {
    if (!changed && last >= 0 && now - last < 500000000) return;
    last = now;
    msg.header.stamp_ns = wall;
    ++msg.header.seq;
    msg.state = d.state();
    msg.last_error = d.status().is_ok() ? "" : d.status().reason;
    msg.commands_accepted = accepted;
    msg.commands_rejected = rejected;
    publish(*topic, msg, now, wall, c);
  }
};

struct ArmNode final : Node {
  components::ArmCore core;
  Pipe<mw::JointVelocityCommand> commands;
  Topic<mw::KinematicState>* state{nullptr};
  const Clock* clock{nullptr};
  HealthOut health;
  bool activated{false};
  ArmNode(const config::ArmComponentConfig& c, const std::string& path)
      : core(c, path, std::filesystem::path(path).parent_path().string()) {}
  void cycle(std::int64_t now, std::int64_t wall) override {
    if (!activated) core.activate(rt::MonoTime(now)), activated = true;
    while (const auto* c = commands.pop_due(now)) core.offer(*c, rt::WallTime(wall), kSimWriter);
    if (const mw::KinematicState* s = core.step(rt::MonoTime(now), rt::WallTime(wall))) publish(*state, *s, now, wall, *clock);
    health.maybe(core.health_changed(), core.driver_health(), core.gate().accepted(), core.rejected(), now, wall, *clock);
  }
};

struct BaseNode final : Node {
  components::BaseCore core;
  Pipe<mw::JointVelocityCommand> commands;
  Topic<mw::KinematicState>* state{nullptr};
  Topic<mw::BaseOdometry>* odometry{nullptr};
  const Clock* clock{nullptr};
  HealthOut health;
  bool activated{false};
  BaseNode(const config::BaseComponentConfig& c, const std::string& path) : core(c, path) {}
  void cycle(std::int64_t now, std::int64_t wall) override {
    if (!activated) core.activate(rt::MonoTime(now)), activated = true;
    while (const auto* c = commands.pop_due(now)) core.offer(*c, rt::WallTime(wall), kSimWriter);
    if (core.step(rt::MonoTime(now), rt::WallTime(wall))) {
      publish(*state, core.state(), now, wall, *clock);
      publish(*odometry, core.odometry(), now, wall, *clock);
    }
    health.maybe(core.health_changed(), core.driver_health(), core.gate().accepted(), core.rejected(), now, wall, *clock);
  }
};

// The physics world (issue #14) stepped in lockstep: its bus is a segment of this process's own (the `mujoco`
// drivers of the simulated components are pointed at it), its clock the simulated one — deterministic physics.
struct WorldNode final : Node {
  physics::World world;
  std::vector<mw::Wrench> wrenches;
  std::vector<Topic<mw::Wrench>*> topics;
  std::int64_t publish_period{0}, next_publish{0};
  const Clock* clock{nullptr};
  WorldNode(const std::string& path, const std::string& bus) : world(path, bus) {}
  void cycle(std::int64_t now, std::int64_t wall) override {
    world.step(now);
    if (now < next_publish || topics.empty()) return;
    next_publish = now + publish_period;
    world.wrenches(wall, wrenches);
    for (std::size_t i = 0; i < topics.size(); ++i) publish(*topics[i], wrenches[i], now, wall, *clock);
  }
};

struct HumanNode final : Node {
  components::HumanCore core;
  Pipe<mw::JointVelocityCommand> commands;  // θ̇_H for an fes_arm (the person as a subsystem of a planner)
  Pipe<mw::FesCommand> fes;
  Pipe<mw::TaskStatus> watched;  // the planner a person who reacts watches (sim.react)
  Topic<mw::HumanState>* state{nullptr};
  Topic<mw::KinematicState>* hand_state{nullptr};  // the person as a subsystem, as the process publishes it
  const Clock* clock{nullptr};
  HealthOut health;
  bool activated{false};
  HumanNode(const config::HumanComponentConfig& c, const std::string& path)
      : core(c, path, std::filesystem::path(path).parent_path().string()) {}
  void cycle(std::int64_t now, std::int64_t wall) override {
    if (!activated) core.activate(rt::MonoTime(now)), activated = true;  // the first cycle: kMonoOrigin
    while (const auto* c = commands.pop_due(now)) core.offer_rates(*c, rt::WallTime(wall), kSimWriter);
    while (const auto* f = fes.pop_due(now)) core.offer_fes(*f, rt::WallTime(wall), kSimWriter);
    while (const auto* s = watched.pop_due(now)) core.offer_status(*s, rt::MonoTime(now));
    if (core.step(rt::MonoTime(now), rt::WallTime(wall))) {
      publish(*state, core.state(), now, wall, *clock);
      publish(*hand_state, core.hand_state(), now, wall, *clock);
    }
    health.maybe(core.health_changed(), core.driver_health(), core.accepted(), core.rejected(), now, wall, *clock);
  }
};

struct PlannerNode final : Node {
  plan::Planner planner;
  plan::Inputs in;
  plan::Outputs out;
  std::vector<Pipe<mw::KinematicState>> states;
  std::vector<Pipe<mw::HumanState>> frames;
  std::vector<Pipe<mw::ComponentHealth>> health;
  std::vector<Topic<mw::JointVelocityCommand>*> commands;
  std::vector<Topic<mw::FesCommand>*> fes;
  Topic<mw::TaskStatus>* status{nullptr};
  const Clock* clock{nullptr};
  std::ostream* log{nullptr};
  std::unique_ptr<StatusCsv> csv;
  mw::KinematicState scratch_state;
  mw::HumanState scratch_frame;
  std::vector<std::pair<std::int64_t, std::string>> events;  // --event: (simulated instant, name), in time order
  std::size_t next_event{0};
  Topic<mw::TaskEvent>* event_topic{nullptr};  // recorded as `duet task event` would publish it
  mw::TaskEvent event_msg;
  explicit PlannerNode(plan::PlannerSetup s)
      : planner(std::move(s)), in(planner.make_inputs()), out(planner.make_outputs()),
        states(planner.subsystems().size()), frames(planner.frame_sources().size()), health(planner.subsystems().size()) {}
  void cycle(std::int64_t now, std::int64_t wall) override {
    if (planner.finished()) return;
    for (std::size_t i = 0; i < states.size(); ++i)
      while (const auto* s = states[i].pop_due(now)) {
        scratch_state = *s;
        in.offer_state(i, scratch_state, planner.subsystems()[i], now);
      }
    for (std::size_t i = 0; i < health.size(); ++i)
      while (const auto* h = health[i].pop_due(now)) in.offer_health(i, *h);
    for (std::size_t f = 0; f < frames.size(); ++f)
      while (const auto* s = frames[f].pop_due(now)) {
        scratch_frame = *s;
        in.offer_frame(f, scratch_frame, now);
      }
    raise_due_events(now, wall);
    in.now_ns = now;
    in.stamp_ns = wall;
    planner.step(in, out);
    in.events.clear();
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (out.commands[i].send) publish(*commands[i], out.commands[i].msg, now, wall, *clock);
    for (std::size_t f = 0; f < fes.size(); ++f)
      if (out.fes[f].send) publish(*fes[f], out.fes[f].msg, now, wall, *clock);
    if (out.status_due) {
      publish(*status, out.status, now, wall, *clock);
      if (csv) csv->write(static_cast<double>(now - kMonoOrigin) * 1e-9, out.status);
    }
    for (std::size_t l = 0; l < out.log_count; ++l) {
      static const char* level[] = {"INFO", "WARN", "ERROR"};
      char t[32];
      std::snprintf(t, sizeof t, "t=%9.3f", static_cast<double>(now - kMonoOrigin) * 1e-9);
      *log << "[sim] " << t << ' ' << level[static_cast<int>(out.log[l].level)] << ' ' << instance << ": " << out.log[l].text << '\n';
    }
  }
  void raise_due_events(std::int64_t now, std::int64_t wall) {
    for (; next_event < events.size() && events[next_event].first <= now; ++next_event) {
      in.events.push_back(events[next_event].second);
      event_msg.header.stamp_ns = wall;
      ++event_msg.header.seq;
      event_msg.name = events[next_event].second;
      publish(*event_topic, event_msg, now, wall, *clock);
    }
  }
};

template <typename T>
struct TopicTable {
  std::map<std::string, std::unique_ptr<Topic<T>>> topics;
  Topic<T>& get(const std::string& name, Taps* taps, const mw::Qos& qos) {
    auto& t = topics[name];
    if (!t) {
      t = std::make_unique<Topic<T>>();
      t->name = name;
      if (taps && taps->active()) t->tap = taps->template topic<T>(name, qos);
    }
    return *t;
  }
};

// Each --event to its planner (or every planner), on the simulated clock, in time order.
void attach_events(const std::vector<TimedEvent>& events, const std::vector<PlannerNode*>& planners, const std::string& path) {
  for (const TimedEvent& e : events) {
    bool found = false;
    for (PlannerNode* p : planners) {
      if (!e.planner.empty() && p->instance != e.planner) continue;
      found = true;
      p->events.emplace_back(kMonoOrigin + static_cast<std::int64_t>(std::llround(e.t_s * 1e9)), e.name);
    }
    DUET_THROW_UNLESS(ConfigError, found, "--event ", e.t_s, ":", e.planner.empty() ? "" : e.planner + "/", e.name, ": ",
                      e.planner.empty() ? std::string("the deployment has no planner") : "no planner '" + e.planner + "' in " + path);
  }
  for (PlannerNode* p : planners) std::stable_sort(p->events.begin(), p->events.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

void sleep_until_mono(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

SimResult run_simulation(const launch::ResolvedDeployment& d, const SimOptions& o, std::ostream& out) {
  DUET_THROW_UNLESS(ConfigError, o.delay_ticks >= 0 && o.delay_ticks <= 1000, "--delay-ticks: ", o.delay_ticks, ", expected 0..1000");
  DUET_THROW_UNLESS(ConfigError, o.duration_s > 0 && o.duration_s <= 86400, "--duration: ", o.duration_s, ", expected 0 < S <= 86400 s");
  std::unique_ptr<mw::Participant> dds;
  if (o.realtime && !d.components.empty()) {
    mw::ParticipantOptions po;
    po.backend = mw::parse_backend(d.components.front().backend);
    po.domain = d.components.front().domain;
    dds = mw::Participant::create(po);
  }
  Taps taps(o.record, std::move(dds));
  Clock clock;
  clock.taps = &taps;
  TopicTable<mw::KinematicState> state_topics;
  TopicTable<mw::HumanState> human_topics;
  TopicTable<mw::JointVelocityCommand> command_topics;
  TopicTable<mw::BaseOdometry> odom_topics;
  TopicTable<mw::TaskStatus> status_topics;
  TopicTable<mw::ComponentHealth> health_topics;
  TopicTable<mw::Wrench> wrench_topics;
  TopicTable<mw::FesCommand> fes_topics;
  TopicTable<mw::TaskEvent> event_topics;
  std::map<std::string, Pipe<mw::FesCommand>*> fes_inputs;
  // The world's segment name in this process (one world per deployment): never a live deployment's or another sim's.
  std::string world_bus;
  for (const launch::ResolvedComponent& c : d.components)
    if (c.kind == "mujoco_world") {
      DUET_THROW_UNLESS(ConfigError, world_bus.empty(), d.path, ": two mujoco_world components: duet sim runs one world");
      world_bus = "/duet.sim." + std::to_string(::getpid()) + "." + c.instance;
    }
  const auto check_driver = [&](const std::string& driver, const std::string& path) {
    DUET_THROW_UNLESS(ConfigError, driver.empty() || driver == "sim" || (driver == "mujoco" && !world_bus.empty()), path, ": driver: '",
                      driver, "': duet sim runs simulated drivers only (driver: sim, or mujoco with a mujoco_world in the deployment)");
  };
  std::vector<std::unique_ptr<Node>> nodes;
  std::map<std::string, Pipe<mw::JointVelocityCommand>*> command_inputs;  // topic → the subsystem's pipe
  std::vector<PlannerNode*> planners;
  std::vector<std::pair<std::string, HumanNode*>> watchers;  // (the status topic watched, the person)
  const auto reseed = [&](auto& sim) {
    if (o.has_seed) sim.set_seed(sim.seed() + o.seed);
  };
  const auto topic = [](const launch::ResolvedComponent& c, const char* what) {
    return mw::topic(c.robot_name, c.instance, what);
  };
  const mw::Qos status_qos = mw::command_qos();
  for (const launch::ResolvedComponent& c : d.components) {
    std::unique_ptr<Node> n;
    double rate = 0;
    if (c.kind == "arm" || c.kind == "torso") {
      config::ArmComponentConfig cfg = components::load_arm_config(c.config_path);
      check_driver(cfg.driver(), c.config_path);
      if (cfg.driver() == "mujoco") cfg.mutable_mujoco()->set_bus(world_bus);
      reseed(*cfg.mutable_sim());
      rate = cfg.rate_hz();
      auto a = std::make_unique<ArmNode>(cfg, c.config_path);
      a->state = &state_topics.get(topic(c, "state"), &taps, mw::state_qos(period_of(rate)));
      a->health.topic = &health_topics.get(topic(c, "health"), &taps, mw::command_qos());
      a->health.msg.instance = c.instance;
      a->health.msg.kind = c.kind;
      a->health.msg.rate_hz = rate;
      a->clock = &clock;
      command_inputs[topic(c, "command")] = &a->commands;
      n = std::move(a);
    } else if (c.kind == "base_odometry") {
      config::BaseComponentConfig cfg = components::load_base_config(c.config_path);
      check_driver(cfg.driver(), c.config_path);
      if (cfg.driver() == "mujoco") cfg.mutable_mujoco()->set_bus(world_bus);
      reseed(*cfg.mutable_sim());
      rate = cfg.rate_hz();
      auto b = std::make_unique<BaseNode>(cfg, c.config_path);
      b->state = &state_topics.get(topic(c, "state"), &taps, mw::state_qos(period_of(rate)));
      b->odometry = &odom_topics.get(topic(c, "odometry"), &taps, mw::state_qos(period_of(rate)));
      b->health.topic = &health_topics.get(topic(c, "health"), &taps, mw::command_qos());
      b->health.msg.instance = c.instance;
      b->health.msg.kind = c.kind;
      b->health.msg.rate_hz = rate;
      b->clock = &clock;
      command_inputs[topic(c, "command")] = &b->commands;
      n = std::move(b);
    } else if (c.kind == "mujoco_world") {
      auto w = std::make_unique<WorldNode>(c.config_path, world_bus);
      rate = 1.0 / w->world.timestep();
      w->publish_period = period_of(w->world.config().publish_rate_hz());
      w->world.wrenches(0, w->wrenches);
      for (const mw::Wrench& x : w->wrenches)
        w->topics.push_back(&wrench_topics.get(topic(c, (x.object + "/wrench").c_str()), &taps, mw::state_qos(w->publish_period)));
      w->clock = &clock;
      n = std::move(w);
    } else if (c.kind == "human_perception") {
      config::HumanComponentConfig cfg = components::load_human_config(c.config_path);
      DUET_THROW_UNLESS(ConfigError, cfg.driver() != "natnet", c.config_path, ": driver: 'natnet': a live tracker cannot "
                        "run on simulated time (duet sim runs the sim, replay and fes_arm people)");
      reseed(*cfg.mutable_sim());
      rate = cfg.rate_hz();
      auto h = std::make_unique<HumanNode>(cfg, c.config_path);
      h->state = &human_topics.get(topic(c, "state"), &taps, mw::state_qos(period_of(rate)));
      h->hand_state = &state_topics.get(topic(c, "hand_state"), &taps, mw::state_qos(period_of(rate)));
      h->health.topic = &health_topics.get(topic(c, "health"), &taps, mw::command_qos());
      h->health.msg.instance = c.instance;
      h->health.msg.kind = c.kind;
      h->health.msg.rate_hz = rate;
      h->clock = &clock;
      command_inputs[topic(c, "command")] = &h->commands;
      fes_inputs[topic(c, "fes")] = &h->fes;
      if (!h->core.watched_planner().empty()) watchers.emplace_back(mw::topic(c.robot_name, h->core.watched_planner(), "status"), h.get());
      n = std::move(h);
    } else if (c.kind == "planner") {
      auto p = std::make_unique<PlannerNode>(plan::load_planner(c.config_path));
      rate = p->planner.setup().planner.rate_hz();
      p->clock = &clock;
      p->log = &out;
      p->status = &status_topics.get(topic(c, "status"), &taps, status_qos);
      p->event_topic = &event_topics.get(topic(c, "event"), &taps, status_qos);
      if (!o.out_dir.empty()) {
        std::filesystem::create_directories(o.out_dir);
        p->csv = std::make_unique<StatusCsv>((std::filesystem::path(o.out_dir) / (c.instance + "_status.csv")).string());
      }
      planners.push_back(p.get());
      n = std::move(p);
    } else {
      throw ConfigError(d.path + ": component '" + c.instance + "': kind '" + c.kind + "' cannot be simulated");
    }
    n->instance = c.instance;
    n->kind = c.kind;
    n->period = period_of(rate);
    nodes.push_back(std::move(n));
  }
  // Wire each planner to the topics it reads and writes (as its process would subscribe and publish).
  for (PlannerNode* p : planners) {
    const std::string& robot = p->planner.setup().planner.robot_name();
    for (std::size_t i = 0; i < p->planner.subsystems().size(); ++i) {
      const std::string& s = p->planner.subsystems()[i];
      const std::string& own = p->planner.setup().planner.subsystems(static_cast<int>(i)).state_topic();
      const std::string state = mw::topic(robot, s, own.empty() ? "state" : own);
      auto it = state_topics.topics.find(state);
      DUET_THROW_UNLESS(ConfigError, it != state_topics.topics.end(), p->planner.setup().origin, ": subsystems[", i, "]: '", s,
                        "' is not a component of ", d.path, " (nothing would publish ", state, ")");
      it->second->subscribers.push_back(&p->states[i]);
      health_topics.topics.at(mw::topic(robot, s, "health"))->subscribers.push_back(&p->health[i]);
      auto& cmd = command_topics.get(mw::topic(robot, s, "command"), &taps, mw::command_qos());
      p->commands.push_back(&cmd);
      if (cmd.subscribers.empty()) cmd.subscribers.push_back(command_inputs.at(mw::topic(robot, s, "command")));
    }
    for (const std::string& f : p->planner.fes_targets()) {
      auto in = fes_inputs.find(mw::topic(robot, f, "fes"));
      DUET_THROW_UNLESS(ConfigError, in != fes_inputs.end(), p->planner.setup().origin, ": an action commands the FES of '", f,
                        "', which is not a human_perception component of ", d.path);
      auto& t = fes_topics.get(mw::topic(robot, f, "fes"), &taps, mw::command_qos());
      if (t.subscribers.empty()) t.subscribers.push_back(in->second);
      p->fes.push_back(&t);
    }
    for (std::size_t f = 0; f < p->planner.frame_sources().size(); ++f) {
      const std::string& s = p->planner.frame_sources()[f];
      auto it = human_topics.topics.find(mw::topic(robot, s, "state"));
      DUET_THROW_UNLESS(ConfigError, it != human_topics.topics.end(), p->planner.setup().origin, ": a `from` reference names '", s,
                        "', which is not a human_perception component of ", d.path);
      it->second->subscribers.push_back(&p->frames[f]);
    }
  }
  for (const auto& [status, person] : watchers) {
    auto it = status_topics.topics.find(status);
    DUET_THROW_UNLESS(ConfigError, it != status_topics.topics.end(), d.path, ": component '", person->instance, "' watches ", status,
                      " (sim.react.planner), which no planner of the deployment publishes");
    it->second->subscribers.push_back(&person->watched);
  }
  attach_events(o.events, planners, d.path);
  DUET_THROW_UNLESS(ConfigError, !o.until_task_done || !planners.empty(), d.path,
                    ": --until-task-done needs a planner component in the deployment");
  DUET_THROW_UNLESS(ConfigError, !nodes.empty(), d.path, ": no components to simulate");
  std::int64_t tick = nodes.front()->period;
  for (const auto& n : nodes) tick = std::min(tick, n->period);
  clock.delay = o.delay_ticks * tick;
  for (const auto& n : nodes) {
    n->next = kMonoOrigin;
    out << "[sim] " << n->instance << " (" << n->kind << ") every " << static_cast<double>(n->period) * 1e-6 << " ms\n";
  }
  out << "[sim] " << nodes.size() << " components in lockstep, tick " << static_cast<double>(tick) * 1e-6 << " ms, transport delay "
      << o.delay_ticks << " tick(s)" << (o.realtime ? ", paced to the wall clock and published on DDS" : "") << '\n'
      << std::flush;
  SimResult r;
  const auto wall0 = std::chrono::steady_clock::now();
  const std::int64_t mono0 = rt::mono_ns();
  const std::int64_t end = kMonoOrigin + static_cast<std::int64_t>(o.duration_s * 1e9);
  const std::int64_t wall_origin = o.realtime ? rt::wall_ns() - kMonoOrigin : kWallEpoch;
  std::int64_t now = kMonoOrigin;
  const auto all_done = [&] {
    if (planners.empty()) return false;
    for (PlannerNode* p : planners)
      if (!p->planner.finished()) return false;
    return true;
  };
  for (; now <= end && !all_done(); now += tick, ++r.ticks) {
    if (o.realtime) sleep_until_mono(mono0 + (now - kMonoOrigin));
    for (const auto& n : nodes)
      if (now >= n->next) {
        n->cycle(now, wall_origin + now);
        n->next += n->period;
      }
  }
  r.simulated_s = static_cast<double>(now - kMonoOrigin) * 1e-9;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (PlannerNode* p : planners)
    if (p->csv) p->csv->close();
  taps.close();
  int failed = 0, running = 0;
  for (PlannerNode* p : planners) {
    const plan::Verdict v = p->planner.verdict();
    if (v == plan::Verdict::kFailed) ++failed;
    if (v == plan::Verdict::kRunning) ++running;
    out << "[sim] task " << (v == plan::Verdict::kDone ? "done" : v == plan::Verdict::kFailed ? "FAILED" : "not finished") << ": "
        << p->instance << (v == plan::Verdict::kFailed ? " (" + p->planner.last_reason() + ")" : "") << '\n';
  }
  char line[160];
  std::snprintf(line, sizeof line, "[sim] %.3f s simulated in %.3f s wall (%.1fx real time, %llu ticks)\n", r.simulated_s, r.wall_s,
                r.simulated_s / std::max(r.wall_s, 1e-9), static_cast<unsigned long long>(r.ticks));
  out << line;
  if (failed) out << "[sim] FAILED: " << failed << " task(s) failed\n";
  else if (o.until_task_done && running) out << "[sim] FAILED: the task did not end within " << o.duration_s << " s of simulated time\n";
  r.exit_code = failed || (o.until_task_done && running) ? 1 : 0;
  out << std::flush;
  return r;
}

}  // namespace duet::lockstep
