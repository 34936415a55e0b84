// SPDX-License-Identifier: Apache-2.0
#include "ball_in_hoop_demo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "duet/bag/mcap_reader.hpp"
#include "duet/cfg/yaml_proto.hpp"
#include "duet/config/calibration.pb.h"
#include "duet/error.hpp"
#include "duet/hrc/ball_in_hoop_trial.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/lockstep/simulation.hpp"
#include "duet/mw/cdr.hpp"
#include "duet/scenarios/plot.hpp"
#include "duet/mw/topics.hpp"

namespace duet::cli {
namespace {

namespace fs = std::filesystem;

// One simulated subject's FES response (§5.5.4: five healthy volunteers, each responding differently), one
// parameter per mechanism of drivers/fes_forearm.hpp. Uniform on these ranges, seeded by --seed. Sources (docs/hrc.md,
// "The simulated FES subject"): the thesis for what exists (flexion only, coarse joint control, the zone left for
// good, the tracker); the ranges are assumed — none was fitted to a figure.
struct Subject {
  double flexion_gain;       // rad/s per unit activation   U[0.8, 3.5]    (muscle strength)
  double relaxation_rate;    // 1/s                          U[0.1, 0.8]    (passive extension)
  double extension_friction; // rad/s                        U[0.05, 0.4]   (the forearm on the surface)
  double dead_time_s;        // s                            U[0.05, 0.35]
  double max_stimulation;    // the tolerable stimulation    U[0.4, 1.0]    (saturation)
  double recruitment;        // threshold of the stimulation U[0.05, 0.25]  (dead zone)
  double fatigue_per_s;      // within a trial               U[0, 0.03] per s of activation
  double fatigue_per_trial;  // across trials                U[0, 0.03] of the gain per trial
  double involuntary_std;    // rad/s, in the plane          U[0, 0.6]
  double out_of_plane_std;   // rad/sqrt(s), off the plane   U[0, 0.08]
  double tracker_noise;      // m                            U[0.0003, 0.0015]
  double dropout_chance;     // per trial                    U[0, 0.3]      (a marker lost for 0.2-1 s)
};

Subject draw_subject(std::mt19937_64& rng) {
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Subject s;
  s.flexion_gain = u(0.8, 3.5);
  s.relaxation_rate = u(0.1, 0.8);
  s.dead_time_s = u(0.05, 0.35);
  s.max_stimulation = u(0.4, 1.0);
  s.fatigue_per_s = u(0.0, 0.03);
  s.fatigue_per_trial = u(0.0, 0.03);
  s.involuntary_std = u(0.0, 0.6);
  s.tracker_noise = u(0.0003, 0.0015);
  s.extension_friction = u(0.05, 0.4);
  s.recruitment = u(0.05, 0.25);
  s.out_of_plane_std = u(0.0, 0.08);
  s.dropout_chance = u(0.0, 0.3);
  return s;
}

// What one trial's recording says: the hand and the hoop at every tracker sample, the opening, and for the time
// responses the elbow angle and its commanded rate.
struct Recorded {
  std::vector<hrc::TrialSample> samples;
  std::vector<std::pair<double, double>> elbow, rate;
  double t_open{-1};
};

Recorded read_trial(const std::string& mcap, const std::string& robot) {
  Recorded r;
  std::map<std::uint16_t, std::string> topics;
  const std::string hand = mw::topic(robot, "human", "hand_state"), arm = mw::topic(robot, "arm_right", "state"),
                    fes = mw::topic(robot, "human", "fes"), command = mw::topic(robot, "human", "command");
  mw::KinematicState k;
  mw::FesCommand f;
  mw::JointVelocityCommand c;
  dq::DualQuaternion x_r = dq::DualQuaternion::identity();
  bool have_r = false;
  double t0 = -1;
  const auto at = [&](std::uint64_t ns) { return static_cast<double>(ns) * 1e-9 - t0; };
  bag::ScanCallbacks cb;
  cb.channel = [&](const bag::Channel& ch) { topics[ch.id] = ch.topic; };
  cb.message = [&](const bag::Message& m) {
    const std::string& t = topics[m.channel_id];
    if (t0 < 0) t0 = static_cast<double>(m.log_time) * 1e-9;
    if (t == arm && cdr_decode(m.data, m.size, k).empty()) x_r = k.pose.to_dq(), have_r = true;
    if (t == hand && cdr_decode(m.data, m.size, k).empty()) {
      const double s = at(m.log_time);
      if (!k.q.empty()) r.elbow.emplace_back(s, k.q[0]);
      if (have_r && (r.samples.empty() || s > r.samples.back().t)) r.samples.push_back({s, k.pose.to_dq(), x_r});
    }
    if (t == fes && cdr_decode(m.data, m.size, f).empty() && f.hand_open && r.t_open < 0) r.t_open = at(m.log_time);
    if (t == command && cdr_decode(m.data, m.size, c).empty() && !c.qdot.empty()) r.rate.emplace_back(at(m.log_time), c.qdot[0]);
    return true;
  };
  const bag::ScanResult s = bag::scan_mcap(mcap, cb);
  DUET_THROW_UNLESS(Error, s.complete, mcap, ": the trial's recording is incomplete (", s.stopped, ")");
  return r;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

const char* kPlots = R"GP(set terminal pngcairo size 1100,420 font ",10" noenhanced
set datafile separator ","
set datafile columnheaders
set key outside right
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set yrange [0:*]
set output dir."/fig53_54_outcomes.png"
set title "Ball in the hoop: per subject (figs. 53-54)"
set xlabel "subject"
set ylabel "trials"
plot dir."/subjects.csv" using 2:xtic(1) title "N_r robot fulfils its role", '' using 3 title "N_H human good", \
     '' using 4 title "effective cooperations", '' using 5 title "accomplished"
set output dir."/fig55_success_rates.png"
set title "Success rate (fig. 55)"
set ylabel "rate"
set yrange [0:1.05]
plot dir."/subjects.csv" using 6:xtic(1) title "accomplished among effective cooperations", '' using 7 title "accomplished / max(N_r, N_H)"
set style data lines
set yrange [*:*]
set output dir."/fig52_time_responses.png"
unset title
set multiplot layout 1,3 title "One trial (fig. 52)"
set key inside top right
set xlabel "t [s]"
set ylabel "elbow angle [deg]"
plot dir."/fig52.csv" using 1:2 title "theta_H" lw 2, '' using 1:($5*100) title "hand open (x100)" lw 1
set ylabel "task error"
plot dir."/fig52.csv" using 1:3 title "|vec(x_R* x_H - x_task)|" lw 2
set ylabel "commanded elbow rate [rad/s]"
plot dir."/fig52.csv" using 1:4 title "theta_H rate (FES set-point)" lw 2
unset multiplot
)GP";

}  // namespace

int ball_in_hoop_demo(const BallInHoopBatchOptions& o, std::ostream& out) {
  DUET_THROW_UNLESS(ConfigError, o.subjects >= 1 && o.subjects <= 100, "--subjects: ", o.subjects, ", expected 1..100");
  DUET_THROW_UNLESS(ConfigError, o.trials >= 1 && o.trials <= 1000, "--trials: ", o.trials, ", expected 1..1000");
  const fs::path src = fs::absolute(o.source_dir);
  const fs::path dir = fs::absolute(o.out_dir);
  scen::make_report_dir(dir.string());
  fs::create_directories(dir / "trials");
  const std::string calibration = (src / "config/calibration/ball_in_hoop.yaml").string();
  config::BallInHoopCalibrationFile cal;
  cfg::load_yaml_file(calibration, cal);
  const dq::DualQuaternion x_task = kin::frame_from_config(cal.x_task(), calibration, "x_task");
  hrc::HoopGeometry hoop;
  hoop.d_coll = 0.05;        // config/tasks/hrc_ball_in_hoop.yaml
  hoop.hoop_radius = 0.045;  // a miniature basketball hoop, 9 cm across
  std::mt19937_64 rng(o.seed);
  std::ofstream trials_csv(dir / "trials.csv");
  trials_csv << "subject,trial,flexion_gain,relaxation_rate,dead_time_s,max_stimulation,extension_friction,return_limit_rad,"
                "recruitment_threshold,dropout,initial_angle,opened,t_open_s,t_enter_s,"
                "robot_error,miss_m,accomplished,robot_role,human_good,effective\n";
  struct Counts {
    int n_r{0}, n_h{0}, effective{0}, accomplished{0}, accomplished_effective{0};
  };
  std::vector<Counts> counts(static_cast<std::size_t>(o.subjects));
  const auto wall0 = std::chrono::steady_clock::now();
  out << "Ball in the hoop (thesis §5.5.4, algorithm 5.1): " << o.subjects << " simulated subject(s) x " << o.trials
      << " trial(s) under duet sim, each recorded and scored with table 7 (d_coll " << hoop.d_coll << " m, hoop radius "
      << hoop.hoop_radius << " m, ball radius " << hoop.ball_radius << " m)\n";
  bool fig52_written = false;
  for (int s = 0; s < o.subjects; ++s) {
    const Subject sub = draw_subject(rng);
    const auto t_subject = std::chrono::steady_clock::now();
    for (int k = 0; k < o.trials; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "s%02d_t%02d", s + 1, k + 1);
      const fs::path td = dir / "trials" / name;
      fs::create_directories(td);
      const double initial = std::uniform_real_distribution<double>(0.05, 0.4)(rng);
      const double gain = sub.flexion_gain * std::max(0.2, 1.0 - sub.fatigue_per_trial * k);
      const auto seed = static_cast<std::uint32_t>(rng() % 1000000);
      // The tracker losing the ball's marker for a while (the thesis's tracker lost it for good after the drop).
      std::string dropout;
      if (std::uniform_real_distribution<double>(0, 1)(rng) < sub.dropout_chance)
        dropout = ", dropouts: [{at_s: " + fmt(std::uniform_real_distribution<double>(1, 10)(rng)) +
                  ", for_s: " + fmt(std::uniform_real_distribution<double>(0.2, 1.0)(rng)) + "}]";
      std::ofstream(td / "person.yaml")
          << "# Subject " << s + 1 << ", trial " << k + 1 << " (written by duet demo ball_in_hoop)\n"
          << "instance: human\nrobot_name: hoap3\nframe_id: world\nrate_hz: 10\ndriver: fes_arm\nfes_arm:\n"
          << "  calibration: " << calibration << "\n  initial_angle: " << fmt(initial) << "\n  kp: 4\n  ki: 2\n"
          << "  flexion_gain: " << fmt(gain) << "\n  relaxation_rate: " << fmt(sub.relaxation_rate) << "\n  max_stimulation: "
          << fmt(sub.max_stimulation) << "\n  dead_time_s: " << fmt(sub.dead_time_s) << "\n  fatigue_per_s: " << fmt(sub.fatigue_per_s)
          << "\n  involuntary_std: " << fmt(sub.involuntary_std) << "\n  extension_friction: " << fmt(sub.extension_friction)
          << "\n  recruitment_threshold: " << fmt(sub.recruitment) << "\n  out_of_plane_std: " << fmt(sub.out_of_plane_std)
          << "\n  seed: " << seed << "\ntracker: {noise_std: " << fmt(sub.tracker_noise) << ", seed: " << seed + 1 << dropout << "}\n";
      std::ofstream(td / "deployment.yaml")
          << "name: ball_in_hoop_" << name << "\ndds: {domain: 61, backend: cyclonedds}\nhosts:\n  - name: robot\n    components:\n"
          << "      - {kind: arm, config: " << (src / "config/components/hrc/arm_right_hoop.yaml").string() << "}\n"
          << "      - {kind: human_perception, config: " << (td / "person.yaml").string() << "}\n"
          << "      - {kind: planner, config: " << (src / "config/planner/hrc_ball_in_hoop.yaml").string()
          << ", after: [arm_right, human], restart: \"no\"}\n";
      lockstep::SimOptions so;
      so.until_task_done = true;
      so.duration_s = 40;
      so.record = (td / "trial.mcap").string();
      std::ostringstream log;
      const lockstep::SimResult res = lockstep::run_simulation(launch::load_deployment((td / "deployment.yaml").string()), so, log);
      std::ofstream(td / "sim.log") << log.str();
      const Recorded rec = read_trial(so.record, "hoap3");
      const hrc::TrialScore sc = rec.samples.size() >= 2 ? hrc::score_trial(rec.samples, rec.t_open, x_task, hoop) : hrc::TrialScore{};
      Counts& c = counts[static_cast<std::size_t>(s)];
      c.n_r += sc.robot_role;
      c.n_h += sc.human_good;
      c.effective += sc.effective;
      c.accomplished += sc.accomplished;
      c.accomplished_effective += sc.accomplished && sc.effective;
      trials_csv << s + 1 << ',' << k + 1 << ',' << fmt(gain) << ',' << fmt(sub.relaxation_rate) << ',' << fmt(sub.dead_time_s) << ','
                 << fmt(sub.max_stimulation) << ',' << fmt(sub.extension_friction) << ',' << fmt(sub.extension_friction / sub.relaxation_rate)
                 << ',' << fmt(sub.recruitment) << ',' << (dropout.empty() ? 0 : 1) << ',' << fmt(initial) << ',' << sc.opened << ',' << fmt(sc.t_open) << ','
                 << fmt(sc.t_enter) << ',' << fmt(sc.robot_error) << ',' << fmt(sc.miss) << ',' << sc.accomplished << ','
                 << sc.robot_role << ',' << sc.human_good << ',' << sc.effective << '\n';
      (void)res;
      // Fig. 52: the first accomplished trial's time responses.
      if (!fig52_written && sc.accomplished) {
        fig52_written = true;
        std::ofstream f(dir / "fig52.csv");
        f << "t_s,elbow_deg,task_error,elbow_rate_cmd,hand_open\n";
        std::size_t ri = 0;
        for (std::size_t i = 0; i < rec.samples.size() && i < rec.elbow.size(); ++i) {
          const hrc::TrialSample& m = rec.samples[i];
          while (ri + 1 < rec.rate.size() && rec.rate[ri + 1].first <= m.t) ++ri;
          const double err = ((dq::conj(m.x_R) * m.x_H).vec8() - x_task.vec8()).norm();
          f << fmt(m.t) << ',' << fmt(rec.elbow[i].second * 180 / M_PI) << ',' << fmt(err) << ','
            << fmt(rec.rate.empty() ? 0.0 : rec.rate[ri].second) << ',' << (sc.opened && m.t >= sc.t_open ? 1 : 0) << '\n';
        }
        out << "  fig. 52 from subject " << s + 1 << ", trial " << k + 1 << " (hand opened at " << fmt(sc.t_open) << " s)\n";
      }
      fs::remove(so.record);  // the scores and the CSVs are kept; a trial's recording is 1-2 MB
    }
    const Counts& c = counts[static_cast<std::size_t>(s)];
    out << "  subject " << s + 1 << ": " << o.trials << " trials in "
        << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_subject).count()) << " s — N_r " << c.n_r << ", N_H "
        << c.n_h << ", effective " << c.effective << ", accomplished " << c.accomplished << '\n' << std::flush;
  }
  // The table, subjects.csv, summary.json.
  std::ofstream subjects_csv(dir / "subjects.csv");
  subjects_csv << "subject,N_r,N_H,effective,accomplished,rate_effective,rate_best_agent\n";
  std::ofstream json(dir / "summary.json");
  json << "{\n  \"subjects\": " << o.subjects << ",\n  \"trials_per_subject\": " << o.trials << ",\n  \"seed\": " << o.seed
       << ",\n  \"per_subject\": [\n";
  char line[256];
  out << "\nsubject   N_r   N_H   effective   accomplished   acc|effective   acc/max(N_r,N_H)\n";
  int higher = 0, lower = 0, compared = 0, robot_better = 0, robot_not_worse = 0, all_effective = 0, all_acc_effective = 0;
  double sum_eff = 0, sum_best = 0;
  for (int s = 0; s < o.subjects; ++s) {
    const Counts& c = counts[static_cast<std::size_t>(s)];
    robot_better += c.n_r > c.n_h;
    robot_not_worse += c.n_r >= c.n_h;
    all_effective += c.effective;
    all_acc_effective += c.accomplished_effective;
    const int best = std::max(c.n_r, c.n_h);
    // Fig. 55's first rate: the trials accomplished among those with effective cooperation; its second: all the
    // accomplished ones over the better agent's count.
    const double re = c.effective > 0 ? static_cast<double>(c.accomplished_effective) / c.effective : NAN;
    const double rb = best > 0 ? static_cast<double>(c.accomplished) / best : NAN;
    std::snprintf(line, sizeof line, "%7d %5d %5d %11d %14d %15s %18s\n", s + 1, c.n_r, c.n_h, c.effective, c.accomplished,
                  std::isfinite(re) ? fmt(re).c_str() : "-", std::isfinite(rb) ? fmt(rb).c_str() : "-");
    out << line;
    subjects_csv << s + 1 << ',' << c.n_r << ',' << c.n_h << ',' << c.effective << ',' << c.accomplished << ','
                 << (std::isfinite(re) ? fmt(re) : "0") << ',' << (std::isfinite(rb) ? fmt(rb) : "0") << '\n';
    json << "    {\"subject\": " << s + 1 << ", \"N_r\": " << c.n_r << ", \"N_H\": " << c.n_h << ", \"effective\": " << c.effective
         << ", \"accomplished\": " << c.accomplished << ", \"rate_effective\": " << (std::isfinite(re) ? fmt(re) : "null")
         << ", \"rate_best_agent\": " << (std::isfinite(rb) ? fmt(rb) : "null") << "}" << (s + 1 < o.subjects ? "," : "") << "\n";
    if (std::isfinite(re) && std::isfinite(rb)) {
      ++compared;
      higher += re > rb;
      lower += re < rb;
      sum_eff += re;
      sum_best += rb;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  json << "  ],\n  \"subjects_robot_better\": " << robot_better << ",\n  \"effective_cooperations\": " << all_effective
       << ",\n  \"accomplished_among_effective\": " << all_acc_effective
       << ",\n  \"subjects_with_higher_rate_under_effective_cooperation\": " << higher << ",\n  \"subjects_compared\": " << compared
       << ",\n  \"mean_rate_effective\": " << (compared ? fmt(sum_eff / compared) : "null") << ",\n  \"mean_rate_best_agent\": "
       << (compared ? fmt(sum_best / compared) : "null") << ",\n  \"wall_s\": " << fmt(wall) << "\n}\n";
  // The thesis's three findings, as its text states them (§5.5.4.1), beside what these subjects gave.
  out << "\nThe thesis (§5.5.4.1), and here:\n"
      << "  fig. 53: the robot performed better than the FES arm for every subject but one (subject 2). Here: N_r > N_H for "
      << robot_better << " of " << o.subjects << " subjects (N_r >= N_H for " << robot_not_worse << ").\n"
      << "  fig. 54: with effective cooperation the accomplished trials come close to the effective ones. Here: "
      << all_acc_effective << " of " << all_effective << " effective cooperations accomplished.\n"
      << "  fig. 55: the success rate is higher with effective cooperation than against the best agent alone. Here: higher for "
      << higher << " of " << compared << " subjects, lower for " << lower
      << (compared ? ", mean " + fmt(sum_eff / compared) + " against " + fmt(sum_best / compared) : std::string()) << ".\n"
      << o.subjects * o.trials << " trials in " << fmt(wall) << " s.\n";
  trials_csv.close();
  subjects_csv.close();
  json.close();
  std::vector<std::string> pngs{"fig53_54_outcomes.png", "fig55_success_rates.png"};
  if (fig52_written) pngs.push_back("fig52_time_responses.png");
  for (const std::string& f : scen::plot_with_gnuplot(dir.string(), "plots.gp", kPlots, pngs)) out << "  " << f << '\n';
  out << "  " << (dir / "subjects.csv").string() << "\n  " << (dir / "trials.csv").string() << "\n  " << (dir / "summary.json").string()
      << '\n';
  return 0;
}

}  // namespace duet::cli
