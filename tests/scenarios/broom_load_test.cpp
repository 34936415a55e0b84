// SPDX-License-Identifier: Apache-2.0
// The grasp under load (examples 3.4-3.5 on a busy machine): the broom with the prioritized law over DDS while
// busy loops keep both cores occupied and a second broom robot runs beside it on another domain — every process at
// the components' own niceness. The measure is the pair's real relative translation, from the two arms' published
// states paired by stamp (the same tick of their aligned loops), not the planner's view of it: peak ‖p_r − p_r0‖
// over the sweep ≤ 1 mm in every one of 10 runs per vendor (rounds of two robots measured together).
// Runs alone (RUN_SERIAL): its busy loops must not slow other tests. Domains 78-79 and 88-89.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"

namespace {

using duet::dq::DualQuaternion;
using duet::testing::ChildProcess;

// The mounts of config/planner/broom_prioritized.yaml, as its 8 coefficients ([1,0,0,0, 0,0,±0.15,0]).
DualQuaternion mount(double dy) {
  duet::Vector8d v;
  v << 1, 0, 0, 0, 0, 0, dy, 0;
  return DualQuaternion::from_vec8(v);
}

// Both arms' states of one robot, kept by tick (stamp rounded to 0.25 ms), and the peak of the pair's drift. The sweep
// is found in the states themselves (KinematicState::applied_cycle, qdot): the reference is the last tick where both
// arms were seen at rest under no command, and the sweep runs from the first tick where either moves.
class PairWatch {
 public:
  PairWatch(duet::mw::Participant& p, const std::string& robot)
      : left_(p, "duet/" + robot + "/arm_left/state", qos()), right_(p, "duet/" + robot + "/arm_right/state", qos()) {
    left_.on_sample([this](const duet::mw::KinematicState& s) { add(s, true); });
    right_.on_sample([this](const duet::mw::KinematicState& s) { add(s, false); });
  }
  // Whether this watcher saw both arms at rest before the sweep and the sweep's first cycles: false when its own
  // subscriptions matched too late (discovery on a loaded machine), which says nothing about the robot.
  bool saw_start() {
    std::lock_guard<std::mutex> l(m_);
    const auto start = first_moving();
    return start && rest_before(*start) && first_moving_cycle_ <= kStartCycles;
  }
  // Peak over the paired ticks from the reference at rest to the end; pairs = ticks with both states.
  double peak_mm(std::size_t& pairs, double& at_s) {
    std::lock_guard<std::mutex> l(m_);
    pairs = 0;
    const auto start = first_moving();
    if (!start) return 0;
    const auto ref = rest_before(*start);
    if (!ref) return 0;
    const Eigen::Vector3d p0 = relative(left_x_.at(*ref).x, right_x_.at(*ref).x);
    double peak = 0;
    for (auto it = left_x_.find(*ref); it != left_x_.end(); ++it) {
      const auto r = right_x_.find(it->first);
      if (r == right_x_.end()) continue;
      const double d = (relative(it->second.x, r->second.x) - p0).norm();
      if (d > peak) peak = d, at_s = static_cast<double>(it->first - *start) * 250e-6;
      ++pairs;
    }
    return 1e3 * peak;
  }

  // The paired ticks within `half` ms of `at_s` (the sweep's time, as peak_mm gives it): the deviation and what each
  // arm ran — for a run over the bound, to tell one arm moving alone (different applied cycles, one speed 0) from both
  // moving together off the line.
  std::string around(double at_s, double half_ms) {
    std::lock_guard<std::mutex> l(m_);
    const auto start = first_moving();
    const auto ref = start ? rest_before(*start) : std::nullopt;
    if (!ref) return "";
    const Eigen::Vector3d p0 = relative(left_x_.at(*ref).x, right_x_.at(*ref).x);
    const std::int64_t mid = *start + static_cast<std::int64_t>(at_s / 250e-6), span = static_cast<std::int64_t>(half_ms * 4);
    std::string out;
    char line[200];
    for (auto it = left_x_.lower_bound(mid - span); it != left_x_.end() && it->first <= mid + span; ++it) {
      const auto r = right_x_.find(it->first);
      if (r == right_x_.end()) continue;
      std::snprintf(line, sizeof line, "  t %.4f s  deviation %.3f mm  left: cycle %llu |qdot| %.3f  right: cycle %llu |qdot| %.3f\n",
                    static_cast<double>(it->first - *start) * 250e-6, 1e3 * (relative(it->second.x, r->second.x) - p0).norm(),
                    static_cast<unsigned long long>(it->second.applied_cycle), it->second.speed,
                    static_cast<unsigned long long>(r->second.applied_cycle), r->second.speed);
      out += line;
    }
    return out;
  }

 private:
  static constexpr std::uint64_t kStartCycles = 25;  // 50 ms of the planner's 500 Hz: the drift there is tiny
  struct Tick {
    DualQuaternion x;
    bool at_rest{true};
    std::uint64_t applied_cycle{0};  // the planner cycle whose command the arm ran at this tick
    double speed{0};                 // ‖q̇‖, rad/s
  };
  static Eigen::Vector3d relative(const DualQuaternion& xl, const DualQuaternion& xr) {
    return duet::dq::translation(duet::dq::conj(xr) * xl).vec3();
  }
  static duet::mw::Qos qos() {
    duet::mw::Qos q;
    q.reliability = duet::mw::Reliability::kBestEffort;
    q.depth = 10000;
    return q;
  }
  void add(const duet::mw::KinematicState& s, bool left) {
    const DualQuaternion x = mount(left ? 0.15 : -0.15) * s.pose.to_dq();
    const bool moving = std::any_of(s.qdot.begin(), s.qdot.end(), [](double v) { return v != 0; });
    std::lock_guard<std::mutex> l(m_);
    const std::int64_t tick = (s.header.stamp_ns + 125000) / 250000;
    double speed = 0;
    for (double v : s.qdot) speed += v * v;
    (left ? left_x_ : right_x_)[tick] = Tick{x, !moving && s.applied_cycle == 0, s.applied_cycle, std::sqrt(speed)};
    if (moving && (first_moving_tick_ == 0 || tick < first_moving_tick_)) first_moving_tick_ = tick, first_moving_cycle_ = s.applied_cycle;
  }
  std::optional<std::int64_t> first_moving() const {
    if (first_moving_tick_ == 0) return std::nullopt;
    return first_moving_tick_;
  }
  // The last tick before `start` with both arms seen, both at rest under no command.
  std::optional<std::int64_t> rest_before(std::int64_t start) const {
    for (auto it = std::make_reverse_iterator(left_x_.lower_bound(start)); it != left_x_.rend(); ++it) {
      const auto r = right_x_.find(it->first);
      if (r != right_x_.end() && it->second.at_rest && r->second.at_rest) return it->first;
    }
    return std::nullopt;
  }
  std::mutex m_;
  std::map<std::int64_t, Tick> left_x_, right_x_;
  std::int64_t first_moving_tick_{0};
  std::uint64_t first_moving_cycle_{0};
  duet::mw::Subscriber<duet::mw::KinematicState> left_, right_;
};

// DUET_LOAD_TEST_DUET names another build's `duet` (its components are found beside it): the same test on the code
// of an earlier commit, for a before/after comparison.
std::string duet_binary() {
  const char* other = std::getenv("DUET_LOAD_TEST_DUET");
  return other != nullptr && *other != 0 ? other : duet::testing::binary_path("tools/duet/duet");
}

std::vector<std::string> launch_args(const std::string& backend, int domain) {
  return {duet_binary(), "launch", duet::testing::source_path("deployments/broom_prioritized.yaml"),
          "--all-hosts", "--until-task-done", "--domain", std::to_string(domain), "--backend", backend};
}

class BroomUnderLoad : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(BroomUnderLoad, PrioritizedKeepsTheGraspWithinOneMillimetreOnABusyMachine) {
  const auto [backend, domain] = GetParam();
  // 10 observed runs: a run whose start this test's own reader missed (its subscriptions matched late on the loaded
  // machine) is still held to the bound over what it saw, but another run replaces it — at most kUnobserved of them.
  constexpr std::size_t kRuns = 10;
  constexpr int kUnobserved = 4;
  std::vector<double> peaks;
  int unobserved = 0;
  for (int round = 0; peaks.size() < kRuns && unobserved <= kUnobserved; ++round) {
    std::vector<std::unique_ptr<ChildProcess>> hogs;
    for (int h = 0; h < 3; ++h)  // bounded in time even if this test dies
      hogs.push_back(std::make_unique<ChildProcess>(std::vector<std::string>{"timeout", "60", "sh", "-c", "while :; do :; done"}));
    std::vector<std::unique_ptr<duet::mw::Participant>> parts;
    std::vector<std::unique_ptr<PairWatch>> watches;
    std::vector<std::unique_ptr<ChildProcess>> robots;
    for (int r = 0; r < 2; ++r) {
      duet::mw::ParticipantOptions o;
      o.backend = duet::mw::parse_backend(backend);
      o.domain = domain + r;
      parts.push_back(duet::mw::Participant::create(o));
      watches.push_back(std::make_unique<PairWatch>(*parts.back(), "broom"));
    }
    for (int r = 0; r < 2; ++r) robots.push_back(std::make_unique<ChildProcess>(launch_args(backend, domain + r)));
    for (int r = 0; r < 2; ++r) {
      const int rc = robots[static_cast<std::size_t>(r)]->wait(180);
      EXPECT_EQ(rc, 0) << robots[static_cast<std::size_t>(r)]->output();
      EXPECT_NE(robots[static_cast<std::size_t>(r)]->output().find("phase 'sweep' done"), std::string::npos)
          << robots[static_cast<std::size_t>(r)]->output();
    }
    for (auto& h : hogs) h->send_signal(SIGTERM);  // timeout passes it to its shell
    for (int r = 0; r < 2; ++r) {
      PairWatch& w = *watches[static_cast<std::size_t>(r)];
      std::size_t pairs = 0;
      double at = 0;
      const double peak = w.peak_mm(pairs, at);
      const bool seen = w.saw_start();
      std::printf("%s round %d robot %d: peak relative-translation deviation %.3f mm (at %.3f s) over %zu paired ticks%s\n", backend,
                  round + 1, r + 1, peak, at, pairs, seen ? "" : " — start not seen by this test, run replaced");
      EXPECT_LE(peak, 1.0) << backend << " round " << round + 1 << " robot " << r + 1 << "; the ticks around the peak:\n"
                           << w.around(at, 15) << "the launch said:\n" << robots[static_cast<std::size_t>(r)]->output();
      if (!seen) {
        ++unobserved;
        continue;
      }
      EXPECT_GT(pairs, 300u) << "too few paired states to judge the sweep (this test's reader lost them)";
      peaks.push_back(peak);
    }
  }
  ASSERT_LE(unobserved, kUnobserved) << "this test's reader missed the start of too many runs";
  ASSERT_GE(peaks.size(), kRuns);
  std::sort(peaks.begin(), peaks.end());
  std::printf("%s: %zu runs under load, peak deviation median %.3f mm, worst %.3f mm\n", backend, peaks.size(),
              peaks[peaks.size() / 2], peaks.back());
}

INSTANTIATE_TEST_SUITE_P(Vendors, BroomUnderLoad, ::testing::Values(std::make_pair("cyclonedds", 78), std::make_pair("fastdds", 88)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
