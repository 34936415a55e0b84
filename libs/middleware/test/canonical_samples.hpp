// SPDX-License-Identifier: Apache-2.0
#pragma once
// Deterministic samples for the conformance suite: the subscriber rebuilds the expected sample from the
// sequence number and compares bit-exact dumps. The content cycles through the hard cases: empty strings and
// sequences, long UTF-8 strings, a 64-DOF Jacobian (512 doubles), ±0.0, denormals, ±inf, NaN payloads.
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "duet/mw/messages.hpp"

namespace duet::mw::test {

inline double special(std::uint64_t seq, std::size_t i) {
  switch ((seq + i) % 9) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return 4.9406564584124654e-324;  // smallest denormal
    case 3: return -2.2250738585072009e-308; // largest negative denormal
    case 4: return std::bit_cast<double>(std::uint64_t{0x7ff4000000000123});  // signalling NaN with a payload
    case 5: return std::bit_cast<double>(std::uint64_t{0xfff8000000000abc});  // negative quiet NaN, payload
    case 6: return std::numeric_limits<double>::infinity();
    case 7: return 1e300;
    default: return -1.0 / 3.0;
  }
}

inline std::vector<double> doubles(std::uint64_t seq, std::size_t n, double scale) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = seq % 4 == 3 ? special(seq, i) : scale * std::sin(static_cast<double>(seq * 31 + i));
  return v;
}

inline Header header(std::uint64_t seq) {
  Header h;
  h.stamp_ns = 1700000000000000000LL + static_cast<std::int64_t>(seq) * 1000000;
  h.frame_id = seq % 4 == 1 ? "" : (seq % 4 == 2 ? std::string(300, 'x') + "ü→ε" : "world");
  h.seq = seq;
  return h;
}

inline DualQuaternion dq(std::uint64_t seq) {
  const double a = 0.01 * static_cast<double>(seq);
  return {std::cos(a), 0.0, std::sin(a), 0.0, seq % 4 == 3 ? -0.0 : 0.1 * a, 0.2, -0.3, 0.0};
}

inline std::size_t dof(std::uint64_t seq) { return seq % 4 == 1 ? 0 : (seq % 4 == 2 ? 64 : 7); }

inline KinematicState kinematic_state(std::uint64_t seq) {
  KinematicState s;
  s.header = header(seq);
  s.subsystem = "arm_left";
  s.pose = dq(seq);
  const std::size_t n = dof(seq);
  s.jacobian = doubles(seq, 8 * n, 1.0);
  s.q = doubles(seq + 1, n, 3.0);
  s.qdot = doubles(seq + 2, n, 1.0);
  for (std::size_t i = 0; i < n; ++i) s.joint_names.push_back("joint_" + std::to_string(i) + (i % 3 ? "" : "_ß"));
  s.lower_limits = doubles(seq + 3, n, -2.9);
  s.upper_limits = doubles(seq + 4, n, 2.9);
  s.velocity_limits = doubles(seq + 5, n, 1.9);
  s.applied_cycle = seq * 3;
  // 0, 1 or 2 extra frames (an elbow, a point on a forearm), so that empty and filled sequences of structs both travel.
  for (std::size_t k = 0; k < seq % 3; ++k)
    s.frames.push_back({k == 0 ? "elbow" : "forearm_ß", dq(seq + 7 + k), doubles(seq + 8 + k, 8 * n, 0.7)});
  return s;
}

inline JointVelocityCommand joint_velocity_command(std::uint64_t seq) {
  return {header(seq), "arm_right", doubles(seq, dof(seq), 0.5), 1700000000000000000LL + static_cast<std::int64_t>(seq)};
}
inline BaseOdometry base_odometry(std::uint64_t seq) {
  const auto v = doubles(seq, 6, 2.0);
  return {header(seq), v[0], v[1], v[2], v[3], v[4], v[5], doubles(seq, seq % 2 ? 2 : 0, 4.0)};
}
inline HumanState human_state(std::uint64_t seq) {
  return {header(seq), dq(seq), dq(seq + 1), dq(seq + 2), seq % 2 == 0, seq % 3 == 0, doubles(seq, seq % 2, 1.0),
          doubles(seq, 8 * (seq % 2), 1.0)};
}
inline FesCommand fes_command(std::uint64_t seq) {
  return {header(seq), doubles(seq, 1, 1.5)[0], seq % 2 == 1, 1700000000000000000LL + static_cast<std::int64_t>(seq)};
}
inline TaskStatus task_status(std::uint64_t seq) {
  TaskStatus t;
  t.header = header(seq);
  t.task = "mobile_pouring";
  t.phase = seq % 2 ? "reaching" : "filling the glass";
  t.phase_index = static_cast<std::uint32_t>(seq % 3);
  t.state = "running";
  t.reason = seq % 4 == 2 ? std::string(2000, 'r') : "";
  for (std::size_t i = 0; i < seq % 4; ++i)
    t.errors.push_back({"primitive_" + std::to_string(i), doubles(seq, 4, 1.0)[i], doubles(seq + i, i + 1, 2.0), doubles(seq, 4, 3.0)});
  t.x_a = dq(seq);
  t.x_r = dq(seq + 7);
  t.compute_time_us = 12.5;
  return t;
}

inline ComponentHealth component_health(std::uint64_t seq) {
  ComponentHealth h;
  h.header = header(seq);
  h.instance = "arm_left";
  h.kind = "arm";
  h.state = seq % 2 ? "active" : "configured";
  const auto v = doubles(seq, 5, 1000.0);
  h.rate_hz = v[0], h.measured_rate_hz = v[1], h.period_p50_us = v[2], h.period_p99_us = v[3], h.period_max_us = v[4];
  h.overruns = seq, h.cycles = 1000 * seq, h.commands_accepted = 7 * seq, h.commands_rejected = seq % 3, h.device_rejected = seq % 5;
  h.last_error = seq % 4 == 2 ? "arm_left: command rejected: qdot has 6 entries, expected 7" : "";
  return h;
}

inline Wrench wrench(std::uint64_t seq) {
  Wrench w;
  w.header = header(seq);
  w.object = "broom";
  w.object_pose = dq(seq);
  const std::size_t n = seq % 3;  // 0, 1 or 2 grasps
  for (std::size_t i = 0; i < n; ++i) w.grasps.push_back(i ? "arm_right" : "arm_left");
  w.grasp_wrenches = doubles(seq, 6 * n, 20.0);
  w.internal = doubles(seq + 1, n == 2 ? 6 : 0, 5.0);
  w.net = doubles(seq + 2, 6, 10.0);
  return w;
}

inline TaskEvent task_event(std::uint64_t seq) {
  TaskEvent e;
  e.header = header(seq);
  e.name = seq % 2 ? "grasp" : "release_" + std::to_string(seq);
  return e;
}

}  // namespace duet::mw::test
