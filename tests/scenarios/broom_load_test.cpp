// SPDX-License-Identifier: Apache-2.0
// The grasp under load (examples 3.4-3.5 on a busy machine): the broom with the prioritized law over DDS while
// busy loops keep both cores occupied and a second broom robot runs beside it on another domain — every process at
// the components' own niceness. The measure is the pair's real relative translation, from the two arms' published
// states paired by stamp (the same tick of their aligned loops), not the planner's view of it: peak ‖p_r − p_r0‖
// over the sweep ≤ 1 mm in every one of 10 runs per vendor (5 rounds of two robots measured together).
// Runs alone (RUN_SERIAL): its busy loops must not slow other tests. Domains 78-79 and 88-89.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>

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

// Both arms' states of one robot, kept by tick (stamp rounded to 0.25 ms), and the peak of the pair's drift.
class PairWatch {
 public:
  PairWatch(duet::mw::Participant& p, const std::string& robot)
      : left_(p, "duet/" + robot + "/arm_left/state", qos()), right_(p, "duet/" + robot + "/arm_right/state", qos()),
        cmd_(p, "duet/" + robot + "/arm_left/command", cmd_qos()) {
    left_.on_sample([this](const duet::mw::KinematicState& s) { add(s, true); });
    right_.on_sample([this](const duet::mw::KinematicState& s) { add(s, false); });
    cmd_.on_sample([this](const duet::mw::JointVelocityCommand& c) {
      std::lock_guard<std::mutex> l(m_);
      const bool moving = std::any_of(c.qdot.begin(), c.qdot.end(), [](double v) { return v != 0; });
      if (moving && first_cmd_ == 0) first_cmd_ = c.header.stamp_ns, first_cycle_ = c.cycle;
      if (moving) last_cmd_ = c.valid_until_ns;
    });
  }
  // Peak over the ticks from the first moving command to the last one; pairs = ticks with both states.
  // The planner cycle of the first moving command seen: small when this watcher saw the start of the sweep.
  std::uint64_t first_cycle() {
    std::lock_guard<std::mutex> l(m_);
    return first_cycle_;
  }
  double peak_mm(std::size_t& pairs, double& at_s) {
    std::lock_guard<std::mutex> l(m_);
    pairs = 0;
    double peak = 0;
    bool have0 = false;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    for (const auto& [tick, xl] : left_x_) {
      const auto r = right_x_.find(tick);
      if (r == right_x_.end() || first_cmd_ == 0 || tick * 250000 < first_cmd_ - 250000 || tick * 250000 > last_cmd_) continue;
      const Eigen::Vector3d p = duet::dq::translation(duet::dq::conj(r->second) * xl).vec3();
      if (!have0) p0 = p, have0 = true;
      if ((p - p0).norm() > peak) at_s = static_cast<double>(tick * 250000 - first_cmd_) * 1e-9;
      peak = std::max(peak, (p - p0).norm());
      ++pairs;
    }
    return 1e3 * peak;
  }

 private:
  static duet::mw::Qos qos() {
    duet::mw::Qos q;
    q.reliability = duet::mw::Reliability::kBestEffort;
    q.depth = 10000;
    return q;
  }
  static duet::mw::Qos cmd_qos() {
    duet::mw::Qos q = duet::mw::command_qos();
    q.depth = 10000;
    return q;
  }
  void add(const duet::mw::KinematicState& s, bool left) {
    const DualQuaternion x = mount(left ? 0.15 : -0.15) * s.pose.to_dq();
    std::lock_guard<std::mutex> l(m_);
    (left ? left_x_ : right_x_)[(s.header.stamp_ns + 125000) / 250000] = x;
  }
  std::mutex m_;
  std::map<std::int64_t, DualQuaternion> left_x_, right_x_;
  std::int64_t first_cmd_{0}, last_cmd_{0};
  std::uint64_t first_cycle_{0};
  duet::mw::Subscriber<duet::mw::KinematicState> left_, right_;
  duet::mw::Subscriber<duet::mw::JointVelocityCommand> cmd_;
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
  constexpr int kRounds = 5;
  std::vector<double> peaks;
  for (int round = 0; round < kRounds; ++round) {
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
      std::size_t pairs = 0;
      double at = 0;
      const double peak = watches[static_cast<std::size_t>(r)]->peak_mm(pairs, at);
      std::printf("%s round %d robot %d: peak relative-translation deviation %.3f mm (at %.3f s) over %zu paired ticks\n", backend,
                  round + 1, r + 1, peak, at, pairs);
      EXPECT_GT(pairs, 300u) << "too few paired states to judge the sweep (this test's reader lost them)";
      EXPECT_LE(watches[static_cast<std::size_t>(r)]->first_cycle(), 5u) << "this test did not see the start of the sweep";
      EXPECT_LE(peak, 1.0) << backend << " round " << round + 1 << " robot " << r + 1;
      peaks.push_back(peak);
    }
  }
  std::sort(peaks.begin(), peaks.end());
  std::printf("%s: %zu runs under load, peak deviation median %.3f mm, worst %.3f mm\n", backend, peaks.size(),
              peaks[peaks.size() / 2], peaks.back());
}

INSTANTIATE_TEST_SUITE_P(Vendors, BroomUnderLoad, ::testing::Values(std::make_pair("cyclonedds", 78), std::make_pair("fastdds", 88)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
