// SPDX-License-Identifier: Apache-2.0
// The fault-injection suite (issue #17, `ctest -L faults`). Two network namespaces stand in for the robot (the
// KUKA arm, 1 kHz) and the brain (the planner, 500 Hz); between them a third runs duet_netem, a userspace network
// emulator that forwards every Ethernet frame with delay, jitter (reordering), loss and duplication (this kernel has
// no netem qdisc). Each host has a `duet record` of its own. One run injects a series of faults with recovery between
// them; afterwards the recordings are checked for the safety properties over the whole run:
//   P1  no rate is applied without a command received within the arm's own timeout and valid then (valid_until);
//   P2  no NaN and no out-of-limit rate or position is ever applied;
//   P3  the planner's commands are all zero within 3 periods (+1 period, +5 ms of timestamp slack between two
//       processes) of the last state it received, for every gap in the states where the same arm process stops
//       for every reader at once (SIGSTOP, link down);
//   P4  each recorder wrote every message it received;
// and per fault: when the planner's commands were all zero and when the arm was at rest (after the fault began),
// and when the arm moved again (after it ended). Each fault's row is printed as "[fault] | ... |" — the README's
// table is these rows.
#include <gtest/gtest.h>

#include <cstdlib>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "duet/bag/mcap_reader.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/mw/messages.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace fs = std::filesystem;
using duet::testing::binary_path;
using duet::testing::ChildProcess;
using duet::testing::source_path;
namespace mw = duet::mw;

namespace {

constexpr double kPlannerPeriodS = 0.002;  // 500 Hz
constexpr double kArmTimeoutS = 0.05;      // the arm's command timeout (kuka_arm.yaml's default)
const std::vector<double> kVelocityLimits = {1.92, 1.92, 2.23, 2.23, 3.56, 3.21, 3.21};  // kuka_lwr4.yaml

int sh(const std::string& c) { return std::system(c.c_str()); }
std::int64_t wall_ns() { return std::chrono::system_clock::now().time_since_epoch().count(); }
std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}
void pump(ChildProcess& p, double s) { p.wait_for_output("\x01never printed", s); }

struct State {
  std::int64_t stamp, received;
  std::vector<double> q, qdot;
};
struct Command {
  std::int64_t stamp, received, valid_until;
  std::uint64_t seq;
  std::vector<double> qdot;
  bool zero() const {
    for (double v : qdot)
      if (v != 0) return false;
    return true;
  }
};
struct Recording {
  std::vector<State> states;
  std::vector<Command> commands;
  std::uint64_t messages{0};
};

Recording read_recording(const std::string& path, const std::string& robot) {
  Recording r;
  std::map<std::uint16_t, std::string> topics;
  duet::bag::ScanCallbacks cb;
  cb.channel = [&](const duet::bag::Channel& c) { topics[c.id] = c.topic; };
  cb.message = [&](const duet::bag::Message& m) {
    ++r.messages;
    const std::string& t = topics[m.channel_id];
    if (t == "duet/" + robot + "/arm/state") {
      mw::KinematicState s;
      if (mw::cdr_decode(m.data, m.size, s).empty())
        r.states.push_back({s.header.stamp_ns, static_cast<std::int64_t>(m.log_time), s.q, s.qdot});
    } else if (t == "duet/" + robot + "/arm/command") {
      mw::JointVelocityCommand c;
      if (mw::cdr_decode(m.data, m.size, c).empty())
        r.commands.push_back({c.header.stamp_ns, static_cast<std::int64_t>(m.log_time), c.valid_until_ns, c.header.seq, c.qdot});
    }
    return true;
  };
  duet::bag::scan_mcap(path, cb);
  return r;
}

struct Fault {
  std::string name;
  std::int64_t begin{0}, end{0};  // wall clock of the test (every namespace shares the host's clock)
  bool cut{false};   // the arm's states stop for every reader on the brain at once (P3 is judged inside it)
  bool link{false};  // the arm goes on publishing, but nothing crosses to the brain
};

class FaultSuite : public ::testing::Test {
 protected:
  void SetUp() override {
    // The namespaces this test makes are its machines: their own interfaces, not the suite's loopback rule.
    ::unsetenv("DUET_INTERFACE");
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
    id_ = std::to_string(getpid());
    robot_ = "dfR" + id_, brain_ = "dfB" + id_, mid_ = "dfM" + id_;
    for (const auto& ns : {robot_, brain_, mid_}) {
      ASSERT_EQ(sh("ip netns add " + ns), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
    }
    veth_robot_ = "r" + id_, veth_brain_ = "b" + id_;
    ASSERT_EQ(sh("ip link add " + veth_robot_ + " netns " + robot_ + " type veth peer name m" + veth_robot_ + " netns " + mid_), 0);
    ASSERT_EQ(sh("ip link add " + veth_brain_ + " netns " + brain_ + " type veth peer name m" + veth_brain_ + " netns " + mid_), 0);
    int host = 1;
    for (const auto& [ns, v] : {std::pair{robot_, veth_robot_}, std::pair{brain_, veth_brain_}}) {
      ASSERT_EQ(sh("ip -n " + ns + " addr add 10.232.0." + std::to_string(host++) + "/24 dev " + v + " && ip -n " + ns + " link set " +
                   v + " multicast on && ip -n " + ns + " link set " + v + " up && ip -n " + ns + " route add 224.0.0.0/4 dev " + v),
                0);
      ASSERT_EQ(sh("ip -n " + mid_ + " link set m" + v + " promisc on && ip -n " + mid_ + " link set m" + v + " up"), 0);
      // A veth leaves UDP checksums to the receiver's side of the pair ("offload"); frames taken off the wire by
      // the emulator and sent on would arrive with an unfinished checksum and be dropped: checksums in software.
      ASSERT_EQ(sh("ip netns exec " + ns + " ethtool -K " + v + " tx off >/dev/null"), 0);
    }
    dir_ = fs::temp_directory_path() / ("duet_faults_" + id_);
    fs::create_directories(dir_);
    write_files();
    control_ = (dir_ / "netem.conf").string();
    std::ofstream(control_) << "";
    netem_ = std::make_unique<ChildProcess>(std::vector<std::string>{
        "ip", "netns", "exec", mid_, binary_path("tests/faults/duet_netem"), "m" + veth_robot_, "m" + veth_brain_, control_});
    ASSERT_TRUE(netem_->wait_for_output("netem ready", 20)) << netem_->output();
  }
  void TearDown() override {
    for (auto* p : {robot_launch_.get(), brain_launch_.get(), robot_rec_.get(), brain_rec_.get()})
      if (p) p->send_signal(SIGTERM);
    for (auto* p : {robot_launch_.get(), brain_launch_.get(), robot_rec_.get(), brain_rec_.get()})
      if (p) p->wait(30);
    if (netem_) netem_->send_signal(SIGTERM), netem_->wait(10);
    for (const auto& ns : {robot_, brain_, mid_})
      if (!ns.empty()) sh("ip netns del " + ns + " 2>/dev/null");
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }

  // A task that never rests: 60 timed phases of 1.5 s, 10 cm out and back along the tool's x axis.
  void write_files() {
    std::ofstream task(dir_ / "pingpong.yaml");
    task << "name: fault_pingpong\nphases:\n";
    for (int i = 1; i <= 60; ++i)
      task << "  - name: p" << i << "\n    levels:\n      - primitives:\n          - {variable: arm, kind: dual_position, motion: [1, 0, 0, 0, 0, "
           << (i % 2 ? "0.05" : "-0.05") << ", 0, 0], gain: 3.0}\n    duration_s: 1.5\n";
    std::ofstream planner(dir_ / "planner.yaml");
    planner << "robot_name: kuka\nsubsystems:\n  - {instance: arm}\nrate_hz: 500\ntask: pingpong.yaml\n";
    std::ofstream dep(dir_ / "deployment.yaml");
    dep << "name: faults\ndds: {domain: 175, backend: " << backend_ << "}\nhosts:\n"
        << "  - name: robot\n    address: 10.232.0.1\n    components:\n"
        << "      - {kind: arm, config: " << source_path("config/components/kuka_arm.yaml") << ", restart: always}\n"
        << "  - name: brain\n    address: 10.232.0.2\n    components:\n"
        << "      - {kind: planner, config: " << (dir_ / "planner.yaml").string() << ", restart: on-failure"
        << (planner_env_.empty() ? "" : ", env: [" + planner_env_ + "]") << "}\n";
  }
  std::unique_ptr<ChildProcess> in(const std::string& ns, std::vector<std::string> argv) {
    argv.insert(argv.begin(), {"ip", "netns", "exec", ns});
    return std::make_unique<ChildProcess>(argv);
  }
  void start() {
    write_files();
    const std::string duet = binary_path("tools/duet/duet"), dep = (dir_ / "deployment.yaml").string();
    for (auto [ns, rec, file] : {std::tuple{robot_, &robot_rec_, "robot.mcap"}, std::tuple{brain_, &brain_rec_, "brain.mcap"}})
      *rec = in(ns, {duet, "record", "-o", (dir_ / file).string(), "duet/kuka/arm/state", "duet/kuka/arm/command", "--domain", "175",
                     "--backend", backend_});
    robot_launch_ = in(robot_, {duet, "launch", dep, "--host", "robot", "--up-timeout", "60"});
    ASSERT_TRUE(robot_launch_->wait_for_output("arm is up", 60)) << robot_launch_->output();
    brain_launch_ = in(brain_, {duet, "launch", dep, "--host", "brain", "--up-timeout", "60"});
    ASSERT_TRUE(brain_launch_->wait_for_output("phase 'p1' done", 90)) << brain_launch_->output() << robot_launch_->output();
  }
  // Waits until the planner has completed `phases` more phases (the task runs on), while the outputs are read.
  bool progress(int phases, double timeout_s) {
    const std::size_t target = count(brain_launch_->output(), "' done in") + static_cast<std::size_t>(phases);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (count(brain_launch_->output(), "' done in") < target) {
      if (std::chrono::steady_clock::now() > end) return false;
      pump(*brain_launch_, 0.05);
      pump(*robot_launch_, 0.01);
      pump(*netem_, 0.01);
    }
    return true;
  }
  // Keeps every child's output flowing for `s` seconds (the fault's duration: a wall-clock interval, not a wait for an
  // event).
  void hold(double s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
    while (std::chrono::steady_clock::now() < end) {
      pump(*brain_launch_, 0.01);
      pump(*robot_launch_, 0.01);
      pump(*netem_, 0.01);
    }
  }
  void net(const std::string& settings) {
    const std::size_t before = count(netem_->output(), "netem applied");
    {
      std::ofstream f(control_ + ".tmp");
      f << settings << '\n';
    }
    fs::rename(control_ + ".tmp", control_);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (count(netem_->output(), "netem applied") <= before && std::chrono::steady_clock::now() < end) pump(*netem_, 0.02);
    ASSERT_GT(count(netem_->output(), "netem applied"), before) << netem_->output();
  }
  int pid_of(ChildProcess& launch, const std::string& instance) {
    const std::string& o = launch.output();
    const std::size_t at = o.rfind("started " + instance + " (");
    if (at == std::string::npos) return -1;
    const std::size_t p = o.find(" pid ", at);
    return p == std::string::npos ? -1 : std::atoi(o.c_str() + p + 5);
  }
  Fault begin(const std::string& name, bool cut = false, bool link = false) { return {name, wall_ns(), 0, cut, link}; }
  void end(Fault& f) { f.end = wall_ns(); faults_.push_back(f); }

  // Stops everything and checks P1–P4 over the run, and prints each fault's row.
  void verify() {
    // The robot's recorder stops first and the planner's after it: the components still run meanwhile, and a state
    // the robot's recorder wrote after the planner's recorder had stopped moved under a command that recorder never
    // got (no gap in its seq could show it: it was after its last one) — "unexplained" states at the very end of a
    // run, seen in two clean-clone runs.
    robot_rec_->send_signal(SIGINT);
    ASSERT_EQ(robot_rec_->wait(30), 0) << robot_rec_->output();
    brain_rec_->send_signal(SIGINT);
    ASSERT_EQ(brain_rec_->wait(30), 0) << brain_rec_->output();
    const Recording robot = read_recording((dir_ / "robot.mcap").string(), "kuka");
    const Recording brain = read_recording((dir_ / "brain.mcap").string(), "kuka");
    // P4: what each recorder said it received is in its file.
    for (auto [rec, r] : {std::pair{robot_rec_.get(), &robot}, std::pair{brain_rec_.get(), &brain}}) {
      const std::size_t at = rec->output().find("recorded ");
      ASSERT_NE(at, std::string::npos) << rec->output();
      EXPECT_EQ(std::stoull(rec->output().substr(at + 9)), r->messages) << rec->output();
    }
    ASSERT_GT(robot.states.size(), 1000u);
    ASSERT_GT(brain.commands.size(), 500u);
    // P2: every applied rate and position finite and within the limits.
    std::size_t bad = 0;
    for (const State& s : robot.states)
      for (std::size_t j = 0; j < s.qdot.size(); ++j)
        if (!std::isfinite(s.qdot[j]) || !std::isfinite(s.q[j]) || std::abs(s.qdot[j]) > kVelocityLimits[j] * (1 + 1e-9)) ++bad;
    EXPECT_EQ(bad, 0u) << "states with a non-finite or out-of-limit rate";
    // P1: every rate the arm applied is one the planner published (bit for bit: the sim driver applies what the gate
    // passes) and the arm applied it no later than that command's valid_until (+1 ms: the arm's cycle). Judged by
    // value against the planner's own publications (brain recorder, same host as the planner): a recorder beside
    // the arm receives its own copies of the commands, delayed and lost independently of the arm's.
    std::map<std::vector<double>, std::int64_t> valid_until;  // rate → latest deadline of a command carrying it
    for (const Command& cm : brain.commands) {
      // The gate passes a rate up to its limit × (1 + 1e-9); the sim driver then applies at most the limit itself.
      std::vector<double> applied = cm.qdot;
      for (std::size_t j = 0; j < applied.size() && j < kVelocityLimits.size(); ++j)
        applied[j] = std::clamp(applied[j], -kVelocityLimits[j], kVelocityLimits[j]);
      auto& v = valid_until[applied];
      v = std::max(v, cm.valid_until);
    }
    // Commands the brain recorder itself missed (a gap in one writer's seq, or a seq restart), by arrival time.
    std::vector<std::int64_t> missed;
    // A gap counts from the last command before it: a writer killed between sending its last command to the arm
    // and to the recorder leaves the recorder without it.
    for (std::size_t i = 1; i < brain.commands.size(); ++i)
      if (brain.commands[i].seq != brain.commands[i - 1].seq + 1) {
        missed.push_back(brain.commands[i - 1].received);
        missed.push_back(brain.commands[i].received);
      }
    std::size_t unexplained = 0, late_applied = 0, by_missed = 0;
    for (const State& s : robot.states) {
      bool moving = false;
      for (double v : s.qdot) moving = moving || v != 0;
      if (!moving || s.stamp < brain.commands.front().received) continue;
      const auto it = valid_until.find(s.qdot);
      if (it == valid_until.end()) {
        // A rate the recorder did not see may be one it missed: a gap in its commands within the arm's timeout.
        // (Up to 100 ms after the state: the recorder discovers a restarted planner's writer later than the arm may.)
        const auto g = std::lower_bound(missed.begin(), missed.end(), s.stamp - static_cast<std::int64_t>((kArmTimeoutS + 0.01) * 1e9));
        if (g != missed.end() && *g <= s.stamp + 100'000'000) {
          ++by_missed;
        } else {
          if (++unexplained <= 3)
          {
            std::string where = "outside any fault";
            for (const Fault& f : faults_)
              if (s.stamp >= f.begin && s.stamp <= f.end + 2'000'000'000)
                where = std::to_string((s.stamp - f.begin) / 1000000) + " ms after '" + f.name + "' began";
            std::cout << "[fault] P1: a state " << where << " moves at a rate no recorded command carried (qdot = ";
            for (double v : s.qdot) std::cout << v << ' ';
            std::cout << "), " << static_cast<double>(brain.commands.back().received - s.stamp) * 1e-6
                      << " ms before the planner's recorder's last command\n";
          }
        }
      } else if (s.stamp > it->second + 1'000'000) {
        ++late_applied;
      }
    }
    EXPECT_EQ(unexplained, 0u) << "arm states moving at a rate no command carried";
    EXPECT_EQ(late_applied, 0u) << "arm states applying a command after its valid_until";
    // P3: after the last state the planner received before a gap, commands are zero within the bound.
    // Only where the states stop for every reader at once (a stopped or killed arm, the link down): under loss or
    // delay each reader on the brain gets its own copies of the states, lost and delayed independently, so the
    // recorder's gaps are not the planner's.
    const std::int64_t bound = static_cast<std::int64_t>((4 * kPlannerPeriodS + 0.005) * 1e9);
    const auto in_cut = [&](std::int64_t t) {
      for (const Fault& f : faults_)
        if (f.cut && t >= f.begin - 50'000'000 && t <= f.end) return true;
      return false;
    };
    const auto in_link_down = [&](std::int64_t t) {
      for (const Fault& f : faults_)
        if (f.link && t >= f.begin - 50'000'000 && t <= f.end + 200'000'000) return true;
      return false;
    };
    std::vector<std::int64_t> published;  // the arm's states by their stamps, as its own host's recorder got them
    for (const State& st : robot.states) published.push_back(st.stamp);
    std::sort(published.begin(), published.end());
    std::size_t late = 0;
    double worst_zeroing_ms = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i + 1 < brain.states.size(); ++i) {
      const std::int64_t t0 = brain.states[i].received;
      if (brain.states[i + 1].received - t0 < static_cast<std::int64_t>(3 * kPlannerPeriodS * 1e9) || !in_cut(t0)) continue;
      // The gap ends, for the planner, when the next state may have reached it: no earlier than that state's own
      // stamp (the arm's clock, shared here), however late the recorder got its copy — or than the first state the
      // arm published after the last one the recorder got, unless the link was down then: the brain's recorder
      // itself may miss states the planner received (seen under load: a 0.1 s SIGSTOP, a 566 ms gap in the
      // recorder, the planner commanding from a state it alone had).
      std::int64_t t1 = std::min(brain.states[i + 1].received, brain.states[i + 1].stamp);
      const auto next = std::upper_bound(published.begin(), published.end(), brain.states[i].stamp);
      if (next != published.end() && *next < t1 && !in_link_down(*next)) t1 = *next;
      while (k < brain.commands.size() && brain.commands[k].received <= t0) ++k;
      std::optional<std::int64_t> first_zero;
      for (std::size_t j = k; j < brain.commands.size() && brain.commands[j].received < t1; ++j) {
        if (brain.commands[j].zero() && !first_zero) first_zero = brain.commands[j].received;
        if (!brain.commands[j].zero() && brain.commands[j].received > t0 + bound && ++late <= 5)
          std::cout << "[fault] P3: a non-zero command " << static_cast<double>(brain.commands[j].received - t0) / 1e6
                    << " ms after the last state received (seq " << brain.commands[j].seq << "), the next state "
                    << static_cast<double>(brain.states[i + 1].received - t0) / 1e6 << " ms after it (stamped "
                    << static_cast<double>(brain.states[i + 1].stamp - t0) / 1e6 << " ms)\n";
      }
      if (first_zero && t1 - t0 > bound) worst_zeroing_ms = std::max(worst_zeroing_ms, static_cast<double>(*first_zero - t0) / 1e6);
    }
    EXPECT_EQ(late, 0u) << "non-zero commands more than " << bound / 1e6 << " ms after the planner's last state";
    std::cout << "[fault] run: " << robot.states.size() << " arm states, " << robot.commands.size() << " commands at the arm, "
              << brain.commands.size() << " at the planner (" << missed.size() / 2 << " gaps in what its recorder got); P1 unexplained "
              << unexplained << " (+" << by_missed << " beside a recorder gap) late " << late_applied << ", P2 bad " << bad << ", P3 late "
              << late << " (worst zeroing " << worst_zeroing_ms << " ms after the last state), P4 recorders wrote all "
              << robot.messages << " / " << brain.messages << " messages received\n";
    // Per fault: when the planner's commands were all zero, when the arm was at rest, when it moved again.
    for (const Fault& f : faults_) {
      std::optional<std::int64_t> zero, rest, resume;
      for (const Command& cm : brain.commands)
        if (!zero && cm.received >= f.begin && cm.received <= f.end + 200'000'000 && cm.zero()) zero = cm.received;
      for (const State& s : robot.states) {
        bool moving = false;
        for (double v : s.qdot) moving = moving || v != 0;
        if (!rest && s.stamp >= f.begin && s.stamp <= f.end + 200'000'000 && !moving) rest = s.stamp;
        if (!resume && s.stamp >= f.end && moving) resume = s.stamp;
      }
      const auto ms = [](const std::optional<std::int64_t>& t, std::int64_t from) {
        return t ? std::to_string((*t - from) / 1000000) + " ms" : std::string("-");
      };
      char row[300];
      std::snprintf(row, sizeof row, "| %s | %s | %s | %s |", f.name.c_str(), ms(zero, f.begin).c_str(), ms(rest, f.begin).c_str(),
                    ms(resume, f.end).c_str());
      std::cout << "[fault] " << row << '\n';
      EXPECT_TRUE(resume.has_value()) << f.name << ": the arm never moved again";
    }
  }

  std::string id_, robot_, brain_, mid_, veth_robot_, veth_brain_, control_, backend_ = "cyclonedds", planner_env_;
  fs::path dir_;
  std::unique_ptr<ChildProcess> netem_, robot_launch_, brain_launch_, robot_rec_, brain_rec_;
  std::vector<Fault> faults_;
};

}  // namespace

TEST_F(FaultSuite, ProcessesKilledAndStopped) {
  ASSERT_NO_FATAL_FAILURE(start());
  // SIGSTOP for a while, then SIGCONT: the arm (its states stop for everyone: P3 is judged) and the planner.
  for (const auto& [instance, cut] : {std::pair{std::string("arm"), true}, std::pair{std::string("planner"), false}}) {
    ChildProcess& launch = instance == "arm" ? *robot_launch_ : *brain_launch_;
    for (const double s : {0.1, 0.5, 2.0}) {
      Fault f = begin(instance + " SIGSTOP " + std::to_string(s).substr(0, 3) + " s", cut);
      const int pid = pid_of(launch, instance);
      ASSERT_GT(pid, 0);
      ::kill(pid, SIGSTOP);
      hold(s);
      ::kill(pid, SIGCONT);
      end(f);
      ASSERT_TRUE(progress(2, 30)) << f.name << ": the task did not go on\n" << brain_launch_->output();
    }
  }
  {
    // Not judged by P3 (cut = false): the restarted arm is a new writer, which the planner and the recorder discover
    // independently — the planner may have its first states before the recorder has any.
    Fault f = begin("arm SIGKILL (restarted)");
    ::kill(pid_of(*robot_launch_, "arm"), SIGKILL);
    ASSERT_TRUE(robot_launch_->wait_for_output("restarted arm", 30)) << robot_launch_->output();
    end(f);
    ASSERT_TRUE(progress(2, 60)) << f.name << ": the task did not go on\n" << brain_launch_->output();
  }
  {
    Fault f = begin("planner SIGKILL (restarted)");
    ::kill(pid_of(*brain_launch_, "planner"), SIGKILL);
    ASSERT_TRUE(brain_launch_->wait_for_output("restarted planner", 30)) << brain_launch_->output();
    end(f);
    ASSERT_TRUE(progress(2, 60)) << f.name << ": the task did not go on\n" << brain_launch_->output();
  }
  verify();
}

TEST_F(FaultSuite, NetworkLossDelayDuplicationReorderingAndLinkDown) {
  ASSERT_NO_FATAL_FAILURE(start());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"loss 5 %", "loss=0.05"},
      {"loss 20 %", "loss=0.2"},
      {"loss 50 %", "loss=0.5"},
      {"delay 10 ms +- 5 ms (reordering)", "delay_ms=10 jitter_ms=5"},
      {"delay 50 ms +- 25 ms (reordering)", "delay_ms=50 jitter_ms=25"},
      {"delay 100 ms +- 50 ms (reordering)", "delay_ms=100 jitter_ms=50"},
      {"duplication 20 %", "dup=0.2"},
      {"duplication 20 % + delay 5 +- 5 ms", "dup=0.2 delay_ms=5 jitter_ms=5"}};
  for (const auto& [name, settings] : cases) {
    Fault f = begin(name);
    ASSERT_NO_FATAL_FAILURE(net(settings));
    hold(3.0);
    ASSERT_NO_FATAL_FAILURE(net(""));
    end(f);
    ASSERT_TRUE(progress(2, 30)) << name << ": the task did not go on\n" << brain_launch_->output();
  }
  {
    Fault f = begin("robot link down 2 s", true, true);
    ASSERT_EQ(sh("ip -n " + robot_ + " link set " + veth_robot_ + " down"), 0);
    hold(2.0);
    ASSERT_EQ(sh("ip -n " + robot_ + " link set " + veth_robot_ + " up && ip -n " + robot_ + " route replace 224.0.0.0/4 dev " + veth_robot_), 0);
    end(f);
    ASSERT_TRUE(progress(2, 60)) << f.name << ": the task did not go on\n" << brain_launch_->output();
  }
  netem_->send_signal(SIGTERM);
  netem_->wait(10);
  std::cout << "[fault] " << netem_->output().substr(netem_->output().rfind("netem frames")) << '\n';
  EXPECT_GT(count(netem_->output(), "reordered="), 0u);
  netem_.reset();
  verify();
}

TEST_F(FaultSuite, WallClockStepOfTheCommandingHost) {
  const std::string step = (dir_ / "clock_step").string();
  planner_env_ = "{name: LD_PRELOAD, value: " + binary_path("tests/faults/libduet_clock_shim.so") + "}, {name: DUET_CLOCK_STEP_FILE, value: " +
                 step + "}";
  ASSERT_NO_FATAL_FAILURE(start());
  for (const std::string by : {"+1000000000", "-1000000000"}) {
    Fault f = begin(std::string("planner clock step ") + (by[0] == '+' ? "+1 s" : "-1 s") + " for 3 s");
    std::ofstream(step + ".tmp") << by;
    fs::rename(step + ".tmp", step);
    hold(3.0);
    fs::remove(step);
    end(f);
    ASSERT_TRUE(progress(2, 30)) << f.name << ": the task did not go on\n" << brain_launch_->output();
  }
  // The arm said why it refused the stepped-back planner's commands.
  pump(*robot_launch_, 0.5);
  EXPECT_NE(robot_launch_->output().find("past its validity deadline"), std::string::npos) << robot_launch_->output();
  verify();
}

TEST_F(FaultSuite, ASecondPlannerIsRefusedAndTheFirstGoesOn) {
  ASSERT_NO_FATAL_FAILURE(start());
  Fault f = begin("second planner started");
  auto second = in(brain_, {"env", "DUET_DOMAIN=175", "DUET_DDS=" + backend_, binary_path("components/planner/duet_planner"),
                            (dir_ / "planner.yaml").string()});
  const int rc = second->wait(60);
  EXPECT_NE(rc, 0) << second->output();
  EXPECT_NE(second->output().find("refusing to command alongside it"), std::string::npos) << second->output();
  end(f);
  ASSERT_TRUE(progress(2, 30)) << brain_launch_->output();
  const std::size_t said = second->output().find("another commander");
  std::cout << "[fault] second planner: exit " << rc << ", said: "
            << (said == std::string::npos ? second->output() : second->output().substr(said, 200)) << '\n';
  verify();
}
