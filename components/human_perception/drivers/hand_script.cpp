// SPDX-License-Identifier: Apache-2.0
#include "hand_script.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "duet/error.hpp"
#include "duet/kin/robot_description.hpp"

namespace duet::components {

HandScript::HandScript(const config::SimHumanSettings& s, const std::string& origin) {
  DUET_THROW_UNLESS(ConfigError, s.hand_speed() >= 0 && s.hand_speed() <= 3, origin, ": sim.hand_speed: ", s.hand_speed(),
                    ", expected 0..3 m/s");
  const double speed = s.hand_speed() > 0 ? s.hand_speed() : 0.1;
  for (int k = 0; k < s.hand_spots_size(); ++k) {
    const std::string f = "sim.hand_spots[" + std::to_string(k) + "]";
    const auto& spot = s.hand_spots(k);
    DUET_THROW_UNLESS(ConfigError, spot.pose_size() == 8, origin, ": ", f, ".pose: ", spot.pose_size(), " numbers, expected 8");
    DUET_THROW_UNLESS(ConfigError, std::isfinite(spot.hold_s()) && spot.hold_s() >= 0 && spot.hold_s() <= 3600, origin, ": ", f,
                      ".hold_s: ", spot.hold_s(), ", expected 0..3600 s");
    Spot sp;
    sp.pose = kin::frame_from_config(spot.pose(), origin, f + ".pose");
    sp.hold_s = spot.hold_s();
    if (!spots_.empty()) sp.travel_s = (dq::translation(sp.pose).vec3() - dq::translation(spots_.back().pose).vec3()).norm() / speed;
    spots_.push_back(sp);
  }
  if (!s.has_react()) return;
  const config::HandSpotReaction& r = s.react();
  DUET_THROW_UNLESS(ConfigError, !spots_.empty(), origin, ": sim.react: needs sim.hand_spots (a person who reacts moves between spots)");
  DUET_THROW_UNLESS(ConfigError, !r.planner().empty(), origin, ": sim.react.planner: missing (the planner whose status she watches)");
  DUET_THROW_UNLESS(ConfigError, r.error_below() > 0 && r.error_below() <= 0.5, origin, ": sim.react.error_below: ", r.error_below(),
                    ", expected 0 < e <= 0.5");
  DUET_THROW_UNLESS(ConfigError, r.for_s() >= 0 && r.for_s() <= 60, origin, ": sim.react.for_s: ", r.for_s(), ", expected 0..60 s");
  DUET_THROW_UNLESS(ConfigError, r.timeout_s() >= 0 && r.timeout_s() <= 3600, origin, ": sim.react.timeout_s: ", r.timeout_s(),
                    ", expected 0..3600 s (0: 30 s)");
  reacts_ = true;
  below_ = r.error_below();
  for_s_ = r.for_s();
  timeout_s_ = r.timeout_s() > 0 ? r.timeout_s() : 30.0;
}

// Whether she leaves spot k by `t`, and when: after its hold (timed); once the robot met it and the hold is over, or
// at the timeout (reacting).
bool HandScript::leave_due(double t, double& at) noexcept {
  const double arrive = arrival(), hold = spots_[k_].hold_s;
  if (!reacts_) {
    at = arrive + hold;
    return t >= at;
  }
  if (met_at_ >= 0) {
    at = std::max(arrive + hold, met_at_);
    if (t >= at) return true;
  }
  const double give_up = arrive + std::max(hold, timeout_s_);
  if (t < give_up) return false;
  at = give_up;
  ++timeouts_;
  return true;
}

dq::DualQuaternion HandScript::pose(double t) noexcept {
  for (double at = 0; k_ + 1 < spots_.size() && leave_due(t, at);) {
    leg_start_ = at;
    ++k_;
    below_since_ = met_at_ = -1;
  }
  if (k_ == 0 || t >= arrival()) return spots_[k_].pose;
  const Spot& a = spots_[k_ - 1];
  const double s = std::clamp((t - leg_start_) / std::max(arrival() - leg_start_, 1e-9), 0.0, 1.0);
  dq::Quaternion ra = a.pose.p, rb = spots_[k_].pose.p;
  if (ra.w * rb.w + ra.x * rb.x + ra.y * rb.y + ra.z * rb.z < 0) rb = -1.0 * rb;  // the same rotation, the short way
  const Vector3d pa = dq::translation(a.pose).vec3(), pb = dq::translation(spots_[k_].pose).vec3();
  const Eigen::Quaterniond q = Eigen::Quaterniond(ra.w, ra.x, ra.y, ra.z).slerp(s, Eigen::Quaterniond(rb.w, rb.x, rb.y, rb.z));
  return dq::from_rotation_translation({q.w(), q.x(), q.y(), q.z()}, dq::Quaternion::pure(pa + s * (pb - pa)));
}

void HandScript::observe(double t, const mw::TaskStatus& s) noexcept {
  if (!reacts_ || spots_.empty() || met_at_ >= 0) return;
  if (t < arrival()) {  // still on her way: what the robot does now says nothing about this spot
    below_since_ = -1;
    return;
  }
  if (s.state == "done") {
    met_at_ = t;
    return;
  }
  bool below = s.state == "running" && !s.errors.empty();
  for (const mw::PrimitiveError& p : s.errors) below = below && p.error_norm < below_;  // NaN is never below
  if (!below) {
    below_since_ = -1;
    return;
  }
  if (below_since_ < 0) below_since_ = t;
  if (t - below_since_ >= for_s_) met_at_ = t;
}

}  // namespace duet::components
