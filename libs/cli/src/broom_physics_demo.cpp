// SPDX-License-Identifier: Apache-2.0
// The thesis's argument for the prioritized law (examples 3.4-3.5) measured as a force: with the wrists held the
// relative and absolute tasks compete; the augmented law lets the relative pose of the hands drift, and on a rigid
// broom that drift is squeezing — internal force the welds carry. Each law's deployment runs for real (world, two
// arm components, planner, over DDS); this process records the broom's Wrench and the planner's x_r.
#include "broom_physics_demo.hpp"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "duet/cli/json_writer.hpp"
#include "duet/dq/dual_quaternion.hpp"
#include "duet/error.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/launch/supervisor.hpp"
#include "duet/mw/participant.hpp"
#include "duet/mw/sample_check.hpp"
#include "duet/scenarios/plot.hpp"
#include "duet/mw/topics.hpp"

namespace duet::cli {
namespace {

std::atomic<bool> g_stop{false};

struct WrenchSample {
  double t, f[3], tau[3], f_norm, tau_norm, net_z;
};
struct PoseSample {
  double t, dev_m, angle_rad;
};

struct LawResult {
  std::string law;
  int verdict{1};
  std::vector<WrenchSample> wrench;
  std::vector<PoseSample> pose;
  double peak_f{0}, rms_f{0}, peak_tau{0}, rms_tau{0}, peak_dev{0}, peak_angle{0};
  double peak_f_late{0};  // after the first 0.5 s: without the start transient (the rate command steps from 0)
};

double norm3(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

LawResult run_law(const BroomPhysicsOptions& o, const std::string& law, int domain, std::ostream& out) {
  LawResult r;
  r.law = law;
  const std::string path = o.source_dir + "/deployments/broom_mujoco_" + law + ".yaml";
  launch::ResolvedDeployment d = launch::load_deployment(path);
  launch::override_dds(d, domain, o.backend);
  const launch::ResolvedComponent* planner = nullptr;
  const launch::ResolvedComponent* world = nullptr;
  for (const auto& c : d.components) {
    if (c.kind == "planner") planner = &c;
    if (c.kind == "mujoco_world") world = &c;
  }
  DUET_THROW_UNLESS(ConfigError, planner && world, path, ": components: expected a planner and a mujoco_world");
  mw::ParticipantOptions po;
  po.backend = mw::parse_backend(planner->backend);
  po.domain = planner->domain;
  auto participant = mw::Participant::create(po);
  mw::Qos q{mw::Reliability::kBestEffort, mw::Durability::kVolatile, 1000, 0, 0};
  mw::Subscriber<mw::Wrench> wrench_sub(*participant, mw::topic(world->robot_name, world->instance, "broom/wrench"), q);
  mw::Qos sq = mw::command_qos();
  sq.depth = 1000;
  mw::Subscriber<mw::TaskStatus> status_sub(*participant, mw::topic(planner->robot_name, planner->instance, "status"), sq);
  std::mutex m;
  std::int64_t t0 = -1, t_end = -1;
  bool have0 = false;
  dq::DualQuaternion xr0;
  status_sub.on_sample([&](const mw::TaskStatus& s) {
    if (!mw::check_sample(s).ok()) return;
    std::lock_guard<std::mutex> l(m);
    if (s.state == "done" || s.state == "failed") {
      if (t_end < 0) t_end = s.header.stamp_ns;
      return;
    }
    if (s.state != "running") return;
    if (t0 < 0) t0 = s.header.stamp_ns;
    const dq::DualQuaternion xr = s.x_r.to_dq();
    if (!have0) xr0 = xr, have0 = true;
    const double dev = (dq::translation(xr).vec3() - dq::translation(xr0).vec3()).norm();
    const double angle = dq::rotation_angle(dq::conj(xr0).p * xr.p);
    r.pose.push_back({1e-9 * static_cast<double>(s.header.stamp_ns - t0), dev, std::min(angle, 2 * M_PI - angle)});
  });
  wrench_sub.on_sample([&](const mw::Wrench& w) {
    if (!mw::check_sample(w).ok() || w.internal.size() != 6) return;
    std::lock_guard<std::mutex> l(m);
    if (t0 < 0 || t_end >= 0) return;  // the task's time only
    WrenchSample s{1e-9 * static_cast<double>(w.header.stamp_ns - t0), {w.internal[0], w.internal[1], w.internal[2]},
                   {w.internal[3], w.internal[4], w.internal[5]}, 0, 0, w.net[2]};
    s.f_norm = norm3(s.f), s.tau_norm = norm3(s.tau);
    r.wrench.push_back(s);
  });
  out << "[" << law << "] " << d.name << ": " << d.components.size() << " processes (" << planner->backend << ", domain "
      << planner->domain << "), log " << o.out_dir << "/" << law << "_launch.log\n" << std::flush;
  std::ofstream log(o.out_dir + "/" + law + "_launch.log");
  launch::SupervisorOptions so;
  so.all_hosts = true;
  so.until_task_done = true;
  so.duration_s = o.timeout_s;
  try {
    r.verdict = launch::supervise(d, so, g_stop, log);
  } catch (const std::exception& e) {
    log << "supervisor: " << e.what() << '\n';
    r.verdict = 1;
  }
  std::lock_guard<std::mutex> l(m);
  wrench_sub.on_sample(nullptr);
  status_sub.on_sample(nullptr);
  double sf = 0, st = 0;
  for (const WrenchSample& s : r.wrench) {
    r.peak_f = std::max(r.peak_f, s.f_norm), r.peak_tau = std::max(r.peak_tau, s.tau_norm);
    if (s.t >= 0.5) r.peak_f_late = std::max(r.peak_f_late, s.f_norm);
    sf += s.f_norm * s.f_norm, st += s.tau_norm * s.tau_norm;
  }
  const double n = static_cast<double>(r.wrench.size());
  if (n > 0) r.rms_f = std::sqrt(sf / n), r.rms_tau = std::sqrt(st / n);
  for (const PoseSample& p : r.pose) r.peak_dev = std::max(r.peak_dev, p.dev_m), r.peak_angle = std::max(r.peak_angle, p.angle_rad);
  return r;
}

void write_csv(const LawResult& r, const std::string& dir) {
  std::ofstream w(dir + "/broom_mujoco_" + r.law + "_wrench.csv");
  w << "t_s,f_int_x,f_int_y,f_int_z,f_int_norm,tau_int_x,tau_int_y,tau_int_z,tau_int_norm,net_fz\n";
  char line[256];
  for (const WrenchSample& s : r.wrench) {
    std::snprintf(line, sizeof line, "%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", s.t, s.f[0], s.f[1], s.f[2], s.f_norm,
                  s.tau[0], s.tau[1], s.tau[2], s.tau_norm, s.net_z);
    w << line;
  }
  std::ofstream p(dir + "/broom_mujoco_" + r.law + "_relative.csv");
  p << "t_s,relative_translation_deviation_mm,relative_angle_deviation_deg\n";
  for (const PoseSample& s : r.pose) {
    std::snprintf(line, sizeof line, "%.4f,%.5f,%.6f\n", s.t, 1e3 * s.dev_m, s.angle_rad * 180 / M_PI);
    p << line;
  }
  DUET_THROW_UNLESS(Error, w.good() && p.good(), dir, ": cannot write the CSV files");
}

const char* kPlot = R"(set datafile separator ','
set terminal pngcairo size 900,520
set key top left
set grid
set xlabel 'time [s]'
set output dir.'/broom_mujoco_internal_force.png'
set title 'Internal (squeeze) force on the broom, MuJoCo (cf. figs. 26-29: the relative pose the laws keep)'
set ylabel 'internal force |f_int| [N]'
plot dir.'/broom_mujoco_augmented_wrench.csv' every ::1 using 1:5 with lines lw 2 title 'augmented (3.56)', \
     dir.'/broom_mujoco_prioritized_wrench.csv' every ::1 using 1:5 with lines lw 2 title 'prioritized (3.57)'
set output dir.'/broom_mujoco_internal_torque.png'
set title 'Internal torque on the broom, MuJoCo'
set ylabel 'internal torque |tau_int| [N m]'
plot dir.'/broom_mujoco_augmented_wrench.csv' every ::1 using 1:9 with lines lw 2 title 'augmented (3.56)', \
     dir.'/broom_mujoco_prioritized_wrench.csv' every ::1 using 1:9 with lines lw 2 title 'prioritized (3.57)'
set output dir.'/broom_mujoco_relative_translation.png'
set title 'Relative-translation deviation |p_r - p_r0| under physics (cf. fig. 29)'
set ylabel '[mm]'
plot dir.'/broom_mujoco_augmented_relative.csv' every ::1 using 1:2 with lines lw 2 title 'augmented', \
     dir.'/broom_mujoco_prioritized_relative.csv' every ::1 using 1:2 with lines lw 2 title 'prioritized'
)";

std::string law_json(const LawResult& r) {
  JsonObject j;
  j.add("completed", r.verdict == 0 ? "true" : "false");
  j.add("wrench_samples", static_cast<double>(r.wrench.size()));
  j.add("peak_internal_force_N", r.peak_f);
  j.add("rms_internal_force_N", r.rms_f);
  j.add("peak_internal_force_after_0_5_s_N", r.peak_f_late);
  j.add("peak_internal_torque_Nm", r.peak_tau);
  j.add("rms_internal_torque_Nm", r.rms_tau);
  j.add("peak_relative_translation_deviation_m", r.peak_dev);
  j.add("peak_relative_angle_deviation_rad", r.peak_angle);
  return j.str();
}

}  // namespace

int broom_physics_demo(const BroomPhysicsOptions& o, std::ostream& out) {
  scen::make_report_dir(o.out_dir);
  out << "Broom task (examples 3.4-3.5) under MuJoCo physics: two LWR 4 welded to a 1 m, 0.5 kg broom, wrists held,\n"
      << "the absolute pose turned by pi/8 about y in 4 s; the world measures the wrench each hand exerts on the broom.\n\n";
  g_stop = false;
  auto old_int = std::signal(SIGINT, [](int) { g_stop = true; });
  auto old_term = std::signal(SIGTERM, [](int) { g_stop = true; });
  const LawResult aug = run_law(o, "augmented", o.domain, out);
  const LawResult pri = run_law(o, "prioritized", o.domain < 0 ? -1 : o.domain + 1, out);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  char line[256];
  out << "\nlaw           done  samples  peak |f_int| [N]  (after 0.5 s)  RMS |f_int| [N]  peak |tau_int| [Nm]  RMS |tau_int| [Nm]  "
         "peak |dp_r| [mm]\n";
  for (const LawResult* r : {&aug, &pri}) {
    std::snprintf(line, sizeof line, "%-13s %-5s %7zu  %16.3f  %13.3f  %15.3f  %19.4f  %18.4f  %16.3f\n", r->law.c_str(),
                  r->verdict == 0 ? "yes" : "NO", r->wrench.size(), r->peak_f, r->peak_f_late, r->rms_f, r->peak_tau, r->rms_tau,
                  1e3 * r->peak_dev);
    out << line;
  }
  const double ratio_f = pri.peak_f > 0 ? aug.peak_f / pri.peak_f : 0, ratio_rms = pri.rms_f > 0 ? aug.rms_f / pri.rms_f : 0;
  std::snprintf(line, sizeof line, "\nratio augmented / prioritized: peak internal force %.1f, RMS %.1f, peak torque %.1f\n", ratio_f,
                ratio_rms, pri.peak_tau > 0 ? aug.peak_tau / pri.peak_tau : 0.0);
  out << line;
  for (const LawResult* r : {&aug, &pri}) write_csv(*r, o.out_dir);
  JsonObject s;
  s.add("scenario", "\"broom_mujoco\"");
  s.add("augmented", law_json(aug));
  s.add("prioritized", law_json(pri));
  s.add("ratio_peak_internal_force", ratio_f);
  s.add("ratio_rms_internal_force", ratio_rms);
  {
    std::ofstream j(o.out_dir + "/summary.json");
    j << s.str() << '\n';
    DUET_THROW_UNLESS(Error, j.good(), o.out_dir, "/summary.json: cannot write");
  }
  const auto files = scen::plot_with_gnuplot(o.out_dir, "broom_mujoco.gp", kPlot,
                                             {"broom_mujoco_internal_force.png", "broom_mujoco_internal_torque.png",
                                              "broom_mujoco_relative_translation.png"});
  out << "wrote: " << o.out_dir << "/summary.json " << o.out_dir << "/broom_mujoco_{augmented,prioritized}_{wrench,relative}.csv";
  for (const std::string& f : files) out << ' ' << f;
  out << '\n';
  return aug.verdict == 0 && pri.verdict == 0 ? 0 : 1;
}

}  // namespace duet::cli
