// SPDX-License-Identifier: Apache-2.0
#include "duet/mw/sample_check.hpp"

#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace duet::mw {

void SampleProblem::set(const char* format, ...) {
  if (!ok()) return;
  va_list args;
  va_start(args, format);
  std::vsnprintf(text_, sizeof text_, format, args);
  va_end(args);
  if (text_[0] == '\0') std::snprintf(text_, sizeof text_, "malformed sample");
}

namespace {

// Each helper returns true when it found (and recorded) a problem. Comparisons are written as !(good) so that
// NaN fails them.
bool finite_all(SampleProblem& p, const char* field, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      p.set("%s[%zu]: %g, expected a finite number", field, i, v[i]);
      return true;
    }
  return false;
}

bool size_is(SampleProblem& p, const char* field, std::size_t got, std::size_t want, const char* why) {
  if (got == want) return false;
  p.set("%s: %zu entries, expected %zu (%s)", field, got, want, why);
  return true;
}

bool unit_pose(SampleProblem& p, const char* field, const DualQuaternion& q) {
  const double v[8] = {q.w, q.x, q.y, q.z, q.dw, q.dx, q.dy, q.dz};
  for (int i = 0; i < 8; ++i)
    if (!std::isfinite(v[i])) {
      p.set("%s: component %d is %g, expected a finite unit dual quaternion", field, i, v[i]);
      return true;
    }
  const double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
  const double pd = v[0] * v[4] + v[1] * v[5] + v[2] * v[6] + v[3] * v[7];
  if (!(std::abs(n2 - 1.0) <= kWireUnitTolerance && std::abs(pd) <= kWireUnitTolerance)) {
    p.set("%s: |P|^2 = %.9g, P.D = %.3g, expected a unit dual quaternion (within %g)", field, n2, pd,
          kWireUnitTolerance);
    return true;
  }
  return false;
}

bool string_ok(SampleProblem& p, const char* field, const std::string& s) {
  if (s.size() <= kMaxStringLength) return false;
  p.set("%s: %zu characters, expected at most %zu", field, s.size(), kMaxStringLength);
  return true;
}

bool header_ok(SampleProblem& p, const Header& h) { return string_ok(p, "header.frame_id", h.frame_id); }

bool finite_scalar(SampleProblem& p, const char* field, double v, bool non_negative = false) {
  if (std::isfinite(v) && (!non_negative || v >= 0)) return false;
  p.set("%s: %g, expected a finite%s number", field, v, non_negative ? " non-negative" : "");
  return true;
}

bool one_of(SampleProblem& p, const char* field, const std::string& v, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed)
    if (v == a) return false;
  char list[96] = "";
  for (const char* a : allowed) {
    if (list[0] != '\0') std::strncat(list, "|", sizeof list - std::strlen(list) - 1);
    std::strncat(list, a, sizeof list - std::strlen(list) - 1);
  }
  p.set("%s: '%.40s', expected %s", field, v.c_str(), list);
  return true;
}

// The extra frames of a state: few, named, each a unit pose with an 8 × n finite Jacobian over the same joints.
bool check_frames(SampleProblem& p, const std::vector<KinematicFrame>& frames, std::size_t n) {
  if (frames.size() > kMaxStateFrames) {
    p.set("frames: %zu, expected at most %zu", frames.size(), kMaxStateFrames);
    return true;
  }
  char field[48];
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const KinematicFrame& f = frames[k];
    std::snprintf(field, sizeof field, "frames[%zu].name", k);
    if (string_ok(p, field, f.name)) return true;
    if (f.name.empty()) {
      p.set("%s: empty, expected the frame's name", field);
      return true;
    }
    std::snprintf(field, sizeof field, "frames[%zu].jacobian", k);
    if (size_is(p, field, f.jacobian.size(), 8 * n, "8 x joints, row-major") || finite_all(p, field, f.jacobian)) return true;
    std::snprintf(field, sizeof field, "frames[%zu].pose", k);
    if (unit_pose(p, field, f.pose)) return true;
  }
  return false;
}

}  // namespace

SampleProblem check_sample(const KinematicState& s, std::size_t max_joints, const char* expected_subsystem) {
  SampleProblem p;
  const std::size_t n = s.qdot.size();
  if (header_ok(p, s.header) || string_ok(p, "subsystem", s.subsystem)) return p;
  if (expected_subsystem != nullptr && s.subsystem != expected_subsystem) {
    p.set("subsystem: '%.40s', expected '%.40s' (the instance of this topic)", s.subsystem.c_str(), expected_subsystem);
    return p;
  }
  if (n > max_joints) {
    p.set("qdot: %zu joints, expected at most %zu", n, max_joints);
    return p;
  }
  // q is the configuration, which may have more coordinates than qdot (a differential base: [x y phi] against two
  // wheel rates); with position limits it has one entry per joint.
  if (s.q.size() > max_joints) {
    p.set("q: %zu entries, expected at most %zu", s.q.size(), max_joints);
    return p;
  }
  if (size_is(p, "jacobian", s.jacobian.size(), 8 * n, "8 x joints, row-major") ||
      size_is(p, "velocity_limits", s.velocity_limits.size(), n, "one per joint"))
    return p;
  if (!(s.lower_limits.empty() && s.upper_limits.empty()) &&
      (size_is(p, "lower_limits", s.lower_limits.size(), n, "one per joint, or none") ||
       size_is(p, "upper_limits", s.upper_limits.size(), n, "one per joint, or none")))
    return p;
  // Limits that bound something (a finite entry) are applied to q: then q must have one entry per joint, or the
  // limits would silently not be applied. (A base sends ±inf limits for its wheels and [x y phi] as q.)
  bool bounded = false;
  for (std::size_t i = 0; i < s.lower_limits.size(); ++i)
    bounded = bounded || std::isfinite(s.lower_limits[i]) || std::isfinite(s.upper_limits[i]);
  if (bounded && size_is(p, "q", s.q.size(), n, "one per joint, with finite position limits")) return p;
  if (!s.joint_names.empty() && size_is(p, "joint_names", s.joint_names.size(), n, "one per joint, or none")) return p;
  for (std::size_t i = 0; i < s.joint_names.size(); ++i)
    if (s.joint_names[i].size() > kMaxStringLength) {
      p.set("joint_names[%zu]: %zu characters, expected at most %zu", i, s.joint_names[i].size(), kMaxStringLength);
      return p;
    }
  if (unit_pose(p, "pose", s.pose) || finite_all(p, "jacobian", s.jacobian) || finite_all(p, "q", s.q) ||
      finite_all(p, "qdot", s.qdot))
    return p;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = s.velocity_limits[i];
    if (!(std::isfinite(v) && v > 0)) {
      p.set("velocity_limits[%zu]: %g, expected a finite positive number", i, v);
      return p;
    }
  }
  // Position limits may be infinite (a continuous joint), never NaN, and lower ≤ upper.
  for (std::size_t i = 0; i < s.lower_limits.size(); ++i) {
    const double lo = s.lower_limits[i], hi = s.upper_limits[i];
    if (!(lo <= hi) || std::isnan(lo) || std::isnan(hi) || lo == HUGE_VAL || hi == -HUGE_VAL) {
      p.set("lower_limits[%zu], upper_limits[%zu]: [%g, %g], expected lower <= upper", i, i, lo, hi);
      return p;
    }
  }
  check_frames(p, s.frames, n);
  return p;
}

SampleProblem check_sample(const HumanState& s, std::size_t max_joints) {
  SampleProblem p;
  if (header_ok(p, s.header) || unit_pose(p, "hand", s.hand)) return p;
  if (s.has_wrist && unit_pose(p, "wrist", s.wrist)) return p;
  if (s.has_elbow && unit_pose(p, "elbow", s.elbow)) return p;
  if (s.arm_q.size() > max_joints) {
    p.set("arm_q: %zu joints, expected at most %zu", s.arm_q.size(), max_joints);
    return p;
  }
  if (size_is(p, "arm_jacobian", s.arm_jacobian.size(), 8 * s.arm_q.size(), "8 x arm joints, row-major") ||
      finite_all(p, "arm_q", s.arm_q) || finite_all(p, "arm_jacobian", s.arm_jacobian))
    return p;
  return p;
}

SampleProblem check_sample(const JointVelocityCommand& c, std::size_t max_joints) {
  SampleProblem p;
  if (header_ok(p, c.header) || string_ok(p, "target", c.target)) return p;
  if (c.qdot.size() > max_joints) {
    p.set("qdot: %zu entries, expected at most %zu", c.qdot.size(), max_joints);
    return p;
  }
  finite_all(p, "qdot", c.qdot);
  return p;
}

SampleProblem check_sample(const BaseOdometry& o) {
  SampleProblem p;
  if (header_ok(p, o.header) || finite_scalar(p, "x", o.x) || finite_scalar(p, "y", o.y) ||
      finite_scalar(p, "phi", o.phi) || finite_scalar(p, "vx", o.vx) || finite_scalar(p, "vy", o.vy) ||
      finite_scalar(p, "omega", o.omega))
    return p;
  if (o.wheel_rates.size() > 2) {
    p.set("wheel_rates: %zu entries, expected 2 (differential base) or none", o.wheel_rates.size());
    return p;
  }
  finite_all(p, "wheel_rates", o.wheel_rates);
  return p;
}

SampleProblem check_sample(const TaskStatus& s) {
  SampleProblem p;
  if (header_ok(p, s.header) || string_ok(p, "task", s.task) || string_ok(p, "phase", s.phase) ||
      string_ok(p, "reason", s.reason) || one_of(p, "state", s.state, {"running", "done", "failed", "stale"}))
    return p;
  if (s.errors.size() > kMaxStatusErrors) {
    p.set("errors: %zu entries, expected at most %zu", s.errors.size(), kMaxStatusErrors);
    return p;
  }
  for (std::size_t i = 0; i < s.errors.size(); ++i) {
    const PrimitiveError& e = s.errors[i];
    if (string_ok(p, "errors[].name", e.name)) return p;
    if (!(std::isfinite(e.error_norm) && e.error_norm >= 0)) {
      p.set("errors[%zu].error_norm: %g, expected a finite non-negative number", i, e.error_norm);
      return p;
    }
    if (e.value.size() > 8 || e.reference.size() > 8) {
      p.set("errors[%zu]: value/reference with %zu/%zu entries, expected at most 8", i, e.value.size(), e.reference.size());
      return p;
    }
    if (finite_all(p, "errors[].value", e.value) || finite_all(p, "errors[].reference", e.reference)) return p;
  }
  finite_scalar(p, "compute_time_us", s.compute_time_us, true);
  return p;
}

SampleProblem check_sample(const ComponentHealth& h) {
  SampleProblem p;
  if (header_ok(p, h.header) || string_ok(p, "instance", h.instance) || string_ok(p, "kind", h.kind) ||
      string_ok(p, "last_error", h.last_error) ||
      one_of(p, "state", h.state, {"configured", "active", "degraded", "stopped", "error", "fault"}))
    return p;
  if (finite_scalar(p, "rate_hz", h.rate_hz, true) || finite_scalar(p, "measured_rate_hz", h.measured_rate_hz, true) ||
      finite_scalar(p, "period_p50_us", h.period_p50_us, true) || finite_scalar(p, "period_p99_us", h.period_p99_us, true) ||
      finite_scalar(p, "period_max_us", h.period_max_us, true))
    return p;
  return p;
}

SampleProblem check_sample(const TaskEvent& e) {
  SampleProblem p;
  bool ok = !e.name.empty() && e.name.size() <= 64;
  for (const char c : e.name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok) p.set("name: '%.64s' (%zu bytes), expected 1..64 of [A-Za-z0-9_]", e.name.c_str(), e.name.size());
  return p;
}

SampleProblem check_sample(const Wrench& w) {
  SampleProblem p;
  if (header_ok(p, w.header) || string_ok(p, "object", w.object) || unit_pose(p, "object_pose", w.object_pose)) return p;
  if (w.grasps.size() > kMaxWrenchGrasps) {
    p.set("grasps: %zu entries, expected at most %zu", w.grasps.size(), kMaxWrenchGrasps);
    return p;
  }
  for (const std::string& g : w.grasps)
    if (string_ok(p, "grasps[]", g)) return p;
  if (size_is(p, "grasp_wrenches", w.grasp_wrenches.size(), 6 * w.grasps.size(), "6 per grasp") ||
      finite_all(p, "grasp_wrenches", w.grasp_wrenches) || size_is(p, "net", w.net.size(), 6, "[f τ]") ||
      finite_all(p, "net", w.net) || finite_all(p, "internal", w.internal))
    return p;
  if (!w.internal.empty() && size_is(p, "internal", w.internal.size(), 6, "[f τ] or empty")) return p;
  return p;
}

}  // namespace duet::mw
