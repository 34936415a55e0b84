// SPDX-License-Identifier: Apache-2.0
// `duet demo mobile_pouring`: the chapter-4 task run for real — every component and the planner as processes
// talking over DDS on this machine — watched from a DDS participant of its own, with a progress line per phase
// and per second, a final report and the figures.
#include "mobile_pouring_demo.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include "duet/dq/dual_quaternion.hpp"
#include "duet/error.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/launch/supervisor.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/scenarios/plot.hpp"
#include "duet/scenarios/pouring_report.hpp"
#include "duet/mw/topics.hpp"

namespace duet::cli {
namespace {

std::atomic<bool> g_stop{false};

Eigen::Vector3d position(const mw::DualQuaternion& x) { return dq::translation(x.to_dq()).vec3(); }

// u = vec4(p) of a position primitive → p.
Eigen::Vector3d position_of(const std::vector<double>& u) {
  return u.size() == 4 ? Eigen::Vector3d(u[1], u[2], u[3]) : Eigen::Vector3d::Constant(NAN);
}

std::string errors_line(const mw::TaskStatus& s) {
  std::string line;
  char buf[96];
  for (const mw::PrimitiveError& e : s.errors) {
    std::snprintf(buf, sizeof buf, "  |e| %s %.4f", e.name.c_str(), e.error_norm);
    line += buf;
  }
  return line;
}

}  // namespace

int mobile_pouring_demo(const PouringDemoOptions& o, std::ostream& out) {
  launch::ResolvedDeployment d = launch::load_deployment(o.deployment);
  launch::override_dds(d, o.domain, o.backend);
  const launch::ResolvedComponent* planner = nullptr;
  for (const auto& c : d.components)
    if (c.kind == "planner") planner = &c;
  DUET_THROW_UNLESS(ConfigError, planner, o.deployment, ": components: no planner to watch");
  const std::string robot = planner->robot_name;
  scen::make_report_dir(o.out_dir);

  mw::ParticipantOptions po;
  po.backend = mw::parse_backend(planner->backend);
  po.domain = planner->domain;
  auto participant = mw::Participant::create(po);
  const mw::Qos watch{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1, 0, 0};
  mw::Subscriber<mw::TaskStatus> status_sub(*participant, mw::topic(robot, planner->instance, "status"), mw::command_qos());
  mw::Subscriber<mw::BaseOdometry> base_sub(*participant, mw::topic(robot, "base", "odometry"), watch);
  mw::Subscriber<mw::HumanState> human_sub(*participant, mw::topic(robot, "human", "state"), watch);

  out << "Mobile pouring (sections 4.3-4.4, table 4): " << d.name << ", " << d.components.size()
      << " processes over DDS (" << planner->backend << ", domain " << planner->domain << ").\n"
      << "Component output: " << o.out_dir << "/launch.log\n";
  std::ofstream launch_log(o.out_dir + "/launch.log");
  launch::SupervisorOptions so;
  so.all_hosts = true;
  so.until_task_done = true;
  so.duration_s = o.timeout_s;
  std::atomic<bool> finished{false};
  int verdict = 1;
  g_stop = false;
  auto old_int = std::signal(SIGINT, [](int) { g_stop = true; });
  auto old_term = std::signal(SIGTERM, [](int) { g_stop = true; });
  std::thread supervisor([&] {
    try {
      verdict = launch::supervise(d, so, g_stop, launch_log);
    } catch (const std::exception& e) {
      launch_log << "supervisor: " << e.what() << '\n';
      verdict = 1;
    }
    finished = true;
  });

  std::vector<scen::PouringSample> samples;
  std::vector<scen::PhaseSummary> phases;
  mw::TaskStatus st;
  mw::BaseOdometry base;
  mw::HumanState human;
  bool have_status = false, have_base = false, have_human = false;
  std::int64_t t0 = 0;
  double next_line = 0;
  std::string final_state, final_reason, printed_state;
  char line[512];
  while (!finished) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    // Received samples are checked like everywhere else: a malformed one is not plotted or reported.
    if (mw::BaseOdometry b; base_sub.take_latest(b) && mw::check_sample(b).ok()) base = b, have_base = true;
    if (mw::HumanState h; human_sub.take_latest(h) && mw::check_sample(h).ok()) human = h, have_human = true;
    if (mw::TaskStatus s; !status_sub.take_latest(s) || !mw::check_sample(s).ok()) continue;
    else st = s;
    if (!have_status) t0 = st.header.stamp_ns, have_status = true;
    const double t = static_cast<double>(st.header.stamp_ns - t0) * 1e-9;
    final_state = st.state;
    final_reason = st.reason;
    if (st.state == "done" || st.state == "failed") {
      if (!phases.empty()) phases.back().end_s = t;
      continue;
    }
    if (phases.empty() || st.phase != phases.back().name) {
      if (!phases.empty()) phases.back().end_s = t;
      phases.push_back({st.phase, t, t, {}});
      std::snprintf(line, sizeof line, "[%6.2f s] phase %u '%s' started\n", t, st.phase_index + 1, st.phase.c_str());
      out << line << std::flush;
    }
    const Eigen::Vector3d hand = position(human.hand);
    if (t >= next_line || st.state != printed_state) {
      printed_state = st.state;
      std::snprintf(line, sizeof line, "[%6.2f s] %-18s %-8s base (%.2f, %.2f)  person's hand (%.2f, %.2f)", t,
                    st.phase.c_str(), st.state.c_str(), base.x, base.y, hand.x(), hand.y());
      out << line << errors_line(st) << (st.reason.empty() ? "" : "  — " + st.reason) << '\n' << std::flush;
      next_line = t + 1.0;
    }
    if (st.state != "running") continue;  // stale cycles carry no fresh x_a, x_r
    // The plots need this watcher's own view of the base and the person: no sample before both have arrived here
    // (the planner may see them before this process does).
    if (!have_base || !have_human) continue;
    phases.back().final_errors.clear();
    for (const auto& e : st.errors) phases.back().final_errors.emplace_back(e.name, e.error_norm);
    scen::PouringSample s;
    s.t = t;
    s.phase = static_cast<int>(st.phase_index);
    s.base_x = base.x, s.base_y = base.y, s.base_phi = base.phi;
    s.hand_x = hand.x(), s.hand_y = hand.y();
    s.p_a = position(st.x_a);
    s.p_r = position(st.x_r);
    if (st.errors.size() >= 1) s.e_a = st.errors[0].error_norm;
    if (st.errors.size() >= 2) s.e_r = st.errors[1].error_norm;
    if (st.phase_index == 0 && st.errors.size() == 2) {
      s.p_a_ref = position_of(st.errors[0].reference);
      s.p_r_ref = position_of(st.errors[1].reference);
    }
    samples.push_back(s);
  }
  supervisor.join();
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);

  out << "\nResult: " << (verdict == 0 ? "task complete" : "task FAILED") << (final_reason.empty() ? "" : " (" + final_reason + ")")
      << "\n\nphase                 duration [s]   final errors\n";
  for (const auto& p : phases) {
    std::snprintf(line, sizeof line, "%-21s %12.2f  ", p.name.c_str(), p.end_s - p.start_s);
    out << line;
    for (const auto& [name, e] : p.final_errors) {
      std::snprintf(line, sizeof line, " %s %.2e", name.c_str(), e);
      out << line;
    }
    out << '\n';
  }
  const std::vector<std::string> files = scen::write_pouring_report(samples, phases, o.out_dir);
  out << "\nwrote:";
  for (const std::string& f : files) out << ' ' << f;
  out << '\n';
  return verdict;
}

}  // namespace duet::cli
