// SPDX-License-Identifier: Apache-2.0
// Scenario broom (examples 3.4-3.5) over DDS: two LWR 4 components and the planner; the absolute pose turns by
// π/8 about y while the grasp (relative pose) is held, wrists held so that the tasks compete — once with the
// augmented law, once with the prioritized law. The test watches the planner's TaskStatus (x_r) and asserts that
// the prioritized law's peak relative-translation deviation is at least 10× smaller than the augmented one's.
// On each vendor. Domains 50-53.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/mw/participant.hpp"
#include "duet/testing/paths.hpp"
#include "duet/testing/process.hpp"
#include "lockstep.hpp"

namespace {

struct Peak {
  double translation_m{0};
  std::size_t samples{0};
  bool done{false};
  std::uint64_t first_seq{0};  // of the first running status seen: the peak is from p0 only if the start was seen
};

// Runs one deployment to completion and returns the peak ‖p_r − p_r0‖ seen in its TaskStatus stream.
Peak run(const std::string& law, const std::string& backend, int domain) {
  duet::mw::ParticipantOptions o;
  o.backend = duet::mw::parse_backend(backend);
  o.domain = domain;
  auto p = duet::mw::Participant::create(o);
  duet::mw::Qos q = duet::mw::command_qos();
  q.depth = 1000;
  duet::mw::Subscriber<duet::mw::TaskStatus> sub(*p, "duet/broom/planner/status", q);
  std::mutex m;
  Peak peak;
  bool have0 = false;
  Eigen::Vector3d p0;
  sub.on_sample([&](const duet::mw::TaskStatus& s) {
    std::lock_guard<std::mutex> l(m);
    if (s.state == "done") peak.done = true;
    if (s.state != "running") return;
    const Eigen::Vector3d pr = duet::dq::translation(s.x_r.to_dq()).vec3();
    if (!have0) p0 = pr, have0 = true, peak.first_seq = s.header.seq;
    peak.translation_m = std::max(peak.translation_m, (pr - p0).norm());
    ++peak.samples;
  });
  const auto r = duet::testing::run_process(
      {duet::testing::binary_path("tools/duet/duet"), "launch", duet::testing::source_path("deployments/broom_" + law + ".yaml"),
       "--all-hosts", "--until-task-done", "--domain", std::to_string(domain), "--backend", backend},
      "", 120);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("phase 'sweep' done"), std::string::npos) << r.out;
  duet::testing::expect_lockstep_agrees(duet::testing::source_path("deployments/broom_" + law + ".yaml"), r.out, "broom_" + law + backend);
  std::lock_guard<std::mutex> l(m);
  return peak;
}

class Broom : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(Broom, PrioritizedKeepsTheGraspTenTimesBetterThanAugmented_Examples3_4_3_5) {
  const auto [backend, domain] = GetParam();
  // The deviation is measured from the first running status this test receives; when a loaded machine lets the
  // test's reader match the planner's status writer only after the sweep has begun (seen once with Fast DDS in a
  // clean-clone CI run: 0.03 mm "augmented"), that run did not see its start and is run again (at most twice).
  const auto measured = [&](const std::string& law, int dom) {
    Peak p = run(law, backend, dom);
    for (int again = 0; again < 2 && p.first_seq > 10; ++again) {
      std::printf("%s %s: first status seen was #%llu, not the start: running it again\n", backend, law.c_str(),
                  static_cast<unsigned long long>(p.first_seq));
      p = run(law, backend, dom);
    }
    EXPECT_LE(p.first_seq, 10u) << law << ": the test never saw the start of the sweep";
    return p;
  };
  const Peak aug = measured("augmented", domain);
  const Peak pri = measured("prioritized", domain + 1);
  // TaskStatus is reliable keep-last 1: a loaded machine delivers fewer of the ~100 statuses of the 4 s sweep (43
  // seen once under ctest -j2); 20 still show a 58 mm against a 0.1 mm peak.
  ASSERT_GT(aug.samples, 20u);
  ASSERT_GT(pri.samples, 20u);
  std::printf("%s: peak relative-translation deviation augmented %.2f mm (%zu samples from #%llu), prioritized %.3f mm "
              "(%zu samples from #%llu, %.0fx)\n",
              backend, 1e3 * aug.translation_m, aug.samples, static_cast<unsigned long long>(aug.first_seq), 1e3 * pri.translation_m,
              pri.samples, static_cast<unsigned long long>(pri.first_seq), aug.translation_m / pri.translation_m);
  EXPECT_GT(aug.translation_m, 0.005) << "the augmented law should give up part of the grasp";
  EXPECT_GE(aug.translation_m, 10 * pri.translation_m);
}

INSTANTIATE_TEST_SUITE_P(Vendors, Broom, ::testing::Values(std::make_pair("cyclonedds", 50), std::make_pair("fastdds", 52)),
                         [](const auto& i) { return std::string(i.param.first); });

}  // namespace
