// SPDX-License-Identifier: Apache-2.0
#pragma once
// Validation of received samples (issue #11, class 2): nothing that arrives on the wire is used before every
// size in it is consistent with the others and with the receiver's capacity, every number is finite (NaN never
// passes: each test is written so that NaN fails it), poses are unit dual quaternions within
// kWireUnitTolerance, and limits are ordered and positive. A check never allocates: the problem is written
// into a fixed buffer, so a receiver can validate every sample in its 1 kHz loop.
#include <cstddef>
#include <string>

#include "duet/dq/types.hpp"
#include "duet/mw/messages.hpp"

namespace duet::mw {

/// Unit dual quaternions on the wire: |‖P‖² − 1| and |P·D| at most this. Looser than dq::kUnitTolerance
/// (1e-9, for Duet's own products) so that a tracker sending ~7 significant digits is accepted.
inline constexpr double kWireUnitTolerance = 1e-6;
/// Most entries of a TaskStatus error list and of one primitive's value/reference (8 = a dual position).
inline constexpr std::size_t kMaxStatusErrors = 64;
/// Most extra frames (KinematicState::frames) a state may carry: an elbow, a wrist, points along a link.
inline constexpr std::size_t kMaxStateFrames = 8;
/// Longest string field accepted (names, reasons): longer ones are a malformed or hostile sample.
inline constexpr std::size_t kMaxStringLength = 4096;

/// The outcome of a check: empty when the sample is fine, otherwise one line naming the field, the value and
/// what was expected ("jacobian: 13 entries, expected 8 x 7 = 56").
class SampleProblem {
 public:
  bool ok() const { return text_[0] == '\0'; }
  explicit operator bool() const { return !ok(); }  ///< true when there is a problem
  const char* text() const { return text_; }
  std::string str() const { return text_; }
  /// printf-style; keeps the first problem set.
  void set(const char* format, ...) __attribute__((format(printf, 2, 3)));

 private:
  char text_[200]{};
};

/// A KinematicState from a subsystem with at most `max_joints` joints (the receiver's capacity): n =
/// qdot.size(); velocity_limits has n entries; jacobian 8n; lower/upper limits n each or both empty; q n entries
/// when a limit is finite, otherwise at most max_joints (a differential base's [x y phi] against two wheel rates);
/// joint_names n or empty; every number finite; pose unit; lower ≤ upper; 0 < velocity limit < ∞; at most
/// kMaxStateFrames frames, each named, with a unit pose and an 8n finite Jacobian.
/// `expected_subsystem` (if not null) must equal `subsystem`.
SampleProblem check_sample(const KinematicState& s, std::size_t max_joints = kMaxChainDof,
                           const char* expected_subsystem = nullptr);
/// hand always unit; wrist/elbow unit when present; arm_q at most `max_joints`, finite; arm_jacobian 8 ×
/// arm_q.size(), finite.
SampleProblem check_sample(const HumanState& s, std::size_t max_joints = kMaxChainDof);
/// qdot at most `max_joints` and finite (the command gate then checks size and limits for its subsystem).
SampleProblem check_sample(const JointVelocityCommand& c, std::size_t max_joints = kMaxBodyDof);
/// Every number finite, at most two wheel rates.
SampleProblem check_sample(const BaseOdometry& o);
/// state one of running|done|failed|stale, at most kMaxStatusErrors errors of at most 8 numbers each, all finite
/// (a NaN error never reads as success) and non-negative norms.
SampleProblem check_sample(const TaskStatus& s);
/// state one of configured|active|degraded|stopped|error|fault, rates and periods finite and non-negative.
SampleProblem check_sample(const ComponentHealth& h);
/// object_pose unit; grasp_wrenches 6 per grasp (at most kMaxWrenchGrasps grasps); internal 6 or empty, net 6; every
/// number finite.
SampleProblem check_sample(const Wrench& w);
/// name: a name (1..64 of [A-Za-z0-9_]), as task files write events.
SampleProblem check_sample(const TaskEvent& e);
inline constexpr std::size_t kMaxWrenchGrasps = 8;

}  // namespace duet::mw
