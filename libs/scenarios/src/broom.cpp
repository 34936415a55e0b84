// SPDX-License-Identifier: Apache-2.0
#include "duet/scenarios/broom.hpp"
#include "duet/scenarios/plot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "duet/dq/decompositional.hpp"
#include "duet/error.hpp"

namespace duet::scen {

using dq::DualQuaternion;

void default_broom_configuration(VectorXq& q_left, VectorXq& q_right) {
  // Both hands in front of the torso at about chest height, each palm turned towards the other, elbows bent:
  // a well-conditioned two-handed grasp (picked among random grasps near a symmetric one as one where the
  // wrist-held variant shows the augmented/prioritized contrast clearly; see README "Broom demo").
  q_left.resize(7);
  q_right.resize(7);
  q_left << 0.46, 1.08, 0.0, -1.01, 0.26, 0.78, 0.27;
  q_right << -0.35, 0.21, -0.43, -1.74, 0.04, 1.16, -0.20;
}

BroomRun run_broom(const BroomOptions& o, BroomLaw law) {
  const kin::WholeBody body = kin::load_body(o.body_file);
  kin::BodyConfiguration c;
  c.left = o.q_left;
  c.right = o.q_right;
  if (c.left.size() == 0 && c.right.size() == 0) default_broom_configuration(c.left, c.right);
  DUET_THROW_UNLESS(ConfigError, body.base_dof() == 0 && body.torso_dof() == 0, o.body_file,
                    ": the broom task expects two arms on a fixed torso (no base, no torso joints)");
  kin::BodyKinematics k;
  body.evaluate(c, k);
  const DualQuaternion x_r0 = k.x_r, x_a0 = k.x_a;
  const DualQuaternion motion = dq::dq_of({std::cos(std::numbers::pi / 16), 0, std::sin(std::numbers::pi / 16), 0});
  const DualQuaternion targets[2] = {dq::dec_mul(x_a0, motion), x_a0};
  const dq::Quaternion p_r0 = dq::translation(x_r0);

  ctrl::SolverOptions options;  // pseudo-inverse, as in the thesis
  BroomRun run;
  run.law = law;
  const int n1 = body.left().dof();
  int step = 0;
  for (const DualQuaternion& x_ad : targets) {
    for (int s = 0; s < o.steps_per_phase; ++s, ++step) {
      body.evaluate(c, k);
      BroomSample sample;
      sample.step = step;
      sample.x_r = k.x_r.vec8();
      sample.x_a = k.x_a.vec8();
      sample.x_a_desired = x_ad.vec8();
      const dq::Quaternion p_r = dq::translation(k.x_r);
      sample.relative_translation = p_r.vec3();
      sample.relative_angle = dq::rotation_angle(k.x_r);
      sample.translation_deviation_xyz = (p_r - p_r0).vec3();
      sample.translation_deviation = sample.translation_deviation_xyz.norm();
      // Angle of the rotation between the desired and measured relative orientations (short way round).
      const double a = dq::rotation_angle(dq::conj(x_r0.p) * k.x_r.p);
      sample.angle_deviation = std::min(a, 2 * std::numbers::pi - a);
      sample.absolute_error = (x_ad.vec8() - k.x_a.vec8()).norm();
      run.peak_translation_deviation = std::max(run.peak_translation_deviation, sample.translation_deviation);
      run.peak_angle_deviation = std::max(run.peak_angle_deviation, sample.angle_deviation);
      run.final_absolute_error = sample.absolute_error;
      run.samples.push_back(sample);

      Jacobian8 J_a = o.thesis_absolute_jacobian ? kin::absolute_pose_jacobian_thesis(k.x1, k.J1, k.x2, k.J2) : k.J_a;
      Jacobian8 J_r = k.J_r;
      for (int j = o.active_joints_per_arm; j < n1; ++j) {  // held joints: their columns leave both tasks
        J_a.col(j).setZero();
        J_r.col(j).setZero();
        J_a.col(n1 + j).setZero();
        J_r.col(n1 + j).setZero();
      }
      const ctrl::Task rel = ctrl::make_task(ctrl::PrimitiveKind::kDualPosition, k.x_r, J_r, x_r0, o.gain);
      const ctrl::Task abs = ctrl::make_task(ctrl::PrimitiveKind::kDualPosition, k.x_a, J_a, x_ad, o.gain);
      ctrl::SolveResult r;
      if (law == BroomLaw::kAugmented) {
        const ctrl::Task stacked[] = {ctrl::stack_tasks({&abs, &rel})};  // (3.56): J_task = [J_a; J_r]
        r = ctrl::solve(stacked, options);
      } else {
        const ctrl::Task levels[] = {rel, abs};  // example 3.3: relative first
        r = ctrl::solve(levels, options);
      }
      DUET_DEMAND(r.status != ctrl::SolveStatus::kInvalid);
      c.left += r.dq.head(n1);
      c.right += r.dq.tail(body.right().dof());
    }
  }
  return run;
}

namespace {

const char* law_name(BroomLaw l) { return l == BroomLaw::kAugmented ? "augmented" : "prioritized"; }

std::string write_csv(const BroomRun& run, const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / (std::string("broom_") + law_name(run.law) + ".csv");
  std::ofstream out(p);
  DUET_THROW_UNLESS(Error, out.good(), p.string(), ": cannot write");
  out << "step";
  for (const char* v : {"xr", "xa", "xad"})
    for (int i = 0; i < 8; ++i) out << ',' << v << i;
  out << ",pr_x,pr_y,pr_z,rel_angle_deg,dev_x_mm,dev_y_mm,dev_z_mm,dev_mm,dev_angle_deg,abs_error\n";
  out.precision(12);
  const double deg = 180.0 / std::numbers::pi;
  for (const BroomSample& s : run.samples) {
    out << s.step;
    for (const Vector8d* v : {&s.x_r, &s.x_a, &s.x_a_desired})
      for (int i = 0; i < 8; ++i) out << ',' << (*v)[i];
    out << ',' << s.relative_translation.x() << ',' << s.relative_translation.y() << ',' << s.relative_translation.z()
        << ',' << s.relative_angle * deg << ',' << 1e3 * s.translation_deviation_xyz.x() << ','
        << 1e3 * s.translation_deviation_xyz.y() << ',' << 1e3 * s.translation_deviation_xyz.z() << ','
        << 1e3 * s.translation_deviation << ',' << s.angle_deviation * deg << ',' << s.absolute_error << '\n';
  }
  return p.string();
}

// Column numbers (1-based) in the CSV: step=1, xr0..7 = 2..9, xa0..7 = 10..17, xad0..7 = 18..25,
// pr_x..z = 26..28, rel_angle = 29, dev_x..z = 30..32, dev = 33, dev_angle = 34, abs_error = 35.
const char* kGnuplot = R"(set datafile separator ','
set terminal pngcairo size 1400,900 font 'sans,10'
aug = dir.'/broom_augmented.csv'
pri = dir.'/broom_prioritized.csv'
set key bottom right
set output dir.'/fig26_relative_dq.png'
set multiplot layout 2,4 title 'Fig. 26 — coefficients of x_r (green: augmented, black: prioritized)'
do for [i=0:7] { set title sprintf('x_r[%d]', i); plot aug u 1:(column(2+i)) w l lw 2 lc rgb '#2ca02c' t 'augmented', pri u 1:(column(2+i)) w l lw 2 lc rgb 'black' t 'prioritized' }
unset multiplot
set output dir.'/fig27_absolute_dq.png'
set multiplot layout 2,4 title 'Fig. 27 — coefficients of x_a (red dashed: reference)'
do for [i=0:7] { set title sprintf('x_a[%d]', i); plot aug u 1:(column(18+i)) w l dt 2 lw 2 lc rgb 'red' t 'reference', aug u 1:(column(10+i)) w l lw 2 lc rgb '#2ca02c' t 'augmented', pri u 1:(column(10+i)) w l lw 2 lc rgb 'black' t 'prioritized' }
unset multiplot
set terminal pngcairo size 900,500 font 'sans,10'
set output dir.'/fig28_relative_angle.png'
set title 'Fig. 28 — deviation of the angle between the hands'
set xlabel 'step'; set ylabel 'deg'
plot aug u 1:34 w l lw 2 lc rgb '#2ca02c' t 'augmented', pri u 1:34 w l lw 2 lc rgb 'black' t 'prioritized'
set output dir.'/fig29_relative_translation.png'
set terminal pngcairo size 1400,450 font 'sans,10'
set ylabel 'mm'
set multiplot layout 1,3 title 'Fig. 29 — deviation of the relative translation (mm)'
do for [i=0:2] { set title sprintf('%s axis', i==0?'x':(i==1?'y':'z')); plot aug u 1:(column(30+i)) w l lw 2 lc rgb '#2ca02c' t 'augmented', pri u 1:(column(30+i)) w l lw 2 lc rgb 'black' t 'prioritized' }
unset multiplot
)";

}  // namespace

std::vector<std::string> write_broom_report(const BroomRun& augmented, const BroomRun& prioritized,
                                            const std::string& dir) {
  make_report_dir(dir);
  std::vector<std::string> files = {write_csv(augmented, dir), write_csv(prioritized, dir)};
  for (std::string& f : plot_with_gnuplot(dir, "broom_plots.gp", kGnuplot,
                                          {"fig26_relative_dq.png", "fig27_absolute_dq.png", "fig28_relative_angle.png",
                                           "fig29_relative_translation.png"}))
    files.push_back(std::move(f));
  return files;
}

}  // namespace duet::scen
