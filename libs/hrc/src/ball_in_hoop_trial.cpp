// SPDX-License-Identifier: Apache-2.0
#include "duet/hrc/ball_in_hoop_trial.hpp"

#include <cmath>

#include "duet/error.hpp"

namespace duet::hrc {

TrialScore score_trial(const std::vector<TrialSample>& samples, double t_open, const dq::DualQuaternion& x_task, const HoopGeometry& g) {
  DUET_THROW_UNLESS(ArgumentError, samples.size() >= 2, "score_trial: ", samples.size(), " samples, expected at least 2");
  for (std::size_t i = 1; i < samples.size(); ++i)
    DUET_THROW_UNLESS(ArgumentError, samples[i].t > samples[i - 1].t, "score_trial: sample ", i, " at t = ", samples[i].t,
                      " s does not follow ", samples[i - 1].t, " s");
  TrialScore s;
  s.opened = t_open >= 0;
  s.t_open = t_open;
  const double until = s.opened ? t_open : samples.back().t;
  bool stayed = true;
  double best = HUGE_VAL;
  std::size_t last = 0;  // the last sample at or before the opening
  for (std::size_t i = 0; i < samples.size() && samples[i].t <= until + 1e-9; ++i) {
    const TrialSample& m = samples[i];
    last = i;
    const double robot = ((m.x_H * dq::conj(x_task)).vec8() - m.x_R.vec8()).norm();
    if (robot < best) best = robot;  // NaN never improves it
    const Vector3d p_hd = dq::translation(m.x_R * x_task).vec3(), p_h = dq::translation(m.x_H).vec3();
    const double gap = (p_hd - p_h).norm();
    const bool inside = gap < g.d_coll;
    if (inside && s.t_enter < 0) {
      s.t_enter = m.t, s.entry_gap = gap;
      continue;
    }
    if (s.t_enter < 0) continue;
    if (!(gap <= s.farthest)) s.farthest = gap;  // NaN counts as the farthest
    if (!inside && stayed) stayed = false, s.t_left = m.t;
  }
  s.robot_error = std::isfinite(best) ? best : -1;
  s.robot_role = std::isfinite(best) && best < g.robot_tolerance;
  s.human_good = s.t_enter >= 0 && stayed;
  s.effective = s.robot_role && s.human_good;
  if (!s.opened) return s;
  // The drop: position at the opening, velocity from the two samples around it (the tracker's own rate).
  const std::size_t a = last > 0 ? last - 1 : 0, b = last > 0 ? last : 1;
  const Vector3d p0 = dq::translation(samples[last].x_H).vec3();
  const double dt = samples[b].t - samples[a].t;
  const Vector3d v = (dq::translation(samples[b].x_H).vec3() - dq::translation(samples[a].x_H).vec3()) / dt;
  const Vector3d hoop = dq::translation(samples[last].x_R).vec3();
  const double h = p0.z() - hoop.z();  // the ball above the hoop's plane
  if (!(h > 0)) return s;              // at or below the hoop (or NaN): it cannot fall in
  // z(t) = h + v_z t − ½ g t² = 0, the positive root.
  const double t_fall = (v.z() + std::sqrt(v.z() * v.z() + 2 * g.gravity * h)) / g.gravity;
  const Vector3d land = p0 + v * t_fall;
  s.miss = std::hypot(land.x() - hoop.x(), land.y() - hoop.y());
  s.accomplished = s.miss <= g.hoop_radius + g.ball_radius;
  return s;
}

}  // namespace duet::hrc
