// SPDX-License-Identifier: Apache-2.0
#pragma once
// C++ value types of the wire types in idl/duet/msg/duet_msgs.idl (same fields, same order). Components use
// these; only libs/middleware/backends/* see the vendors' generated types. Reusing one object per stream keeps
// publish/take allocation-free once its vectors and strings have reached their size.
#include <cstdint>
#include <string>
#include <vector>

#include "duet/dq/dual_quaternion.hpp"

namespace duet::mw {

struct DualQuaternion {
  double w{1}, x{0}, y{0}, z{0}, dw{0}, dx{0}, dy{0}, dz{0};
  static DualQuaternion from(const dq::DualQuaternion& q) {
    return {q.p.w, q.p.x, q.p.y, q.p.z, q.d.w, q.d.x, q.d.y, q.d.z};
  }
  dq::DualQuaternion to_dq() const { return {{w, x, y, z}, {dw, dx, dy, dz}}; }
  bool operator==(const DualQuaternion&) const = default;
};

struct Header {
  std::int64_t stamp_ns{0};
  std::string frame_id;
  std::uint64_t seq{0};
  bool operator==(const Header&) const = default;
};

/// A frame of a subsystem other than its tip (an elbow), in the same sample as the tip.
struct KinematicFrame {
  std::string name;
  DualQuaternion pose;           ///< w.r.t. the mount frame
  std::vector<double> jacobian;  ///< 8×n row-major over the subsystem's joints
  bool operator==(const KinematicFrame&) const = default;
};

struct KinematicState {
  Header header;
  std::string subsystem;
  DualQuaternion pose;
  std::vector<double> jacobian;  ///< 8×n row-major
  std::vector<double> q, qdot;
  std::vector<std::string> joint_names;
  std::vector<double> lower_limits, upper_limits, velocity_limits;
  std::uint64_t applied_cycle{0};  ///< planner cycle of the command in force when measured (0 = none yet)
  std::vector<KinematicFrame> frames;  ///< the frames the component file names (docs/constraints.md)
  bool operator==(const KinematicState&) const = default;
};

struct JointVelocityCommand {
  Header header;
  std::string target;
  std::vector<double> qdot;
  std::int64_t valid_until_ns{0};
  std::uint64_t cycle{0};        ///< planner cycle, common to every command of one step
  std::int64_t apply_at_ns{0};   ///< wall time it takes effect (the subsystem's first cycle at or after it); 0 = at once
  bool operator==(const JointVelocityCommand&) const = default;
};

struct BaseOdometry {
  Header header;
  double x{0}, y{0}, phi{0}, vx{0}, vy{0}, omega{0};
  std::vector<double> wheel_rates;
  bool operator==(const BaseOdometry&) const = default;
};

struct HumanState {
  Header header;
  DualQuaternion hand, wrist, elbow;
  bool has_wrist{false}, has_elbow{false};
  std::vector<double> arm_q, arm_jacobian;
  bool operator==(const HumanState&) const = default;
};

struct FesCommand {
  Header header;
  double elbow_flexion_angle{0};
  bool hand_open{false};
  std::int64_t valid_until_ns{0};
  bool operator==(const FesCommand&) const = default;
};

struct PrimitiveError {
  std::string name;
  double error_norm{0};
  std::vector<double> value, reference;  ///< u_m and u_d of the primitive
  bool operator==(const PrimitiveError&) const = default;
};

struct TaskStatus {
  Header header;
  std::string task, phase;
  std::uint32_t phase_index{0};
  std::string state, reason;
  std::vector<PrimitiveError> errors;
  DualQuaternion x_a, x_r;
  double compute_time_us{0};
  bool operator==(const TaskStatus&) const = default;
};

struct ComponentHealth {
  Header header;
  std::string instance, kind, state;
  double rate_hz{0}, measured_rate_hz{0}, period_p50_us{0}, period_p99_us{0}, period_max_us{0};
  std::uint64_t overruns{0}, cycles{0}, commands_accepted{0}, commands_rejected{0}, device_rejected{0};
  std::string last_error;
  bool operator==(const ComponentHealth&) const = default;
};

struct Wrench {
  Header header;
  std::string object;
  DualQuaternion object_pose;
  std::vector<std::string> grasps;
  std::vector<double> grasp_wrenches;  ///< 6 per grasp [f τ], on the object about its origin, world axes
  std::vector<double> internal, net;   ///< 6 each (internal empty unless two grasps)
  bool operator==(const Wrench&) const = default;
};

/// A named event for a running task (`duet task event NAME`, on duet/<robot>/<planner>/event).
struct TaskEvent {
  Header header;
  std::string name;
  bool operator==(const TaskEvent&) const = default;
};

/// Identifies a wire type across the backends.
enum class TypeId {
  kKinematicState,
  kJointVelocityCommand,
  kBaseOdometry,
  kHumanState,
  kFesCommand,
  kTaskStatus,
  kComponentHealth,
  kWrench,
  kTaskEvent
};

template <typename T>
struct TypeTraits;
#define DUET_MW_TYPE(T)                                            \
  template <>                                                      \
  struct TypeTraits<T> {                                           \
    static constexpr TypeId id = TypeId::k##T;                     \
    static constexpr const char* name = "duet::msg::" #T;          \
  };
DUET_MW_TYPE(KinematicState)
DUET_MW_TYPE(JointVelocityCommand)
DUET_MW_TYPE(BaseOdometry)
DUET_MW_TYPE(HumanState)
DUET_MW_TYPE(FesCommand)
DUET_MW_TYPE(TaskStatus)
DUET_MW_TYPE(ComponentHealth)
DUET_MW_TYPE(Wrench)
DUET_MW_TYPE(TaskEvent)
#undef DUET_MW_TYPE

/// "duet::msg::KinematicState" etc.
const char* type_name(TypeId id);
/// The TypeId of a registered type name; false when the name is not one of Duet's types.
bool type_from_name(const std::string& name, TypeId& id);

// Field lists shared by the backend converters (one X(field) per IDL member, in IDL order).
#define DUET_FIELDS_DualQuaternion(X) X(w) X(x) X(y) X(z) X(dw) X(dx) X(dy) X(dz)
#define DUET_FIELDS_Header(X) X(stamp_ns) X(frame_id) X(seq)
#define DUET_FIELDS_KinematicState(X) \
  X(header) X(subsystem) X(pose) X(jacobian) X(q) X(qdot) X(joint_names) X(lower_limits) X(upper_limits) X(velocity_limits) \
      X(applied_cycle) X(frames)
#define DUET_FIELDS_KinematicFrame(X) X(name) X(pose) X(jacobian)
#define DUET_FIELDS_JointVelocityCommand(X) X(header) X(target) X(qdot) X(valid_until_ns) X(cycle) X(apply_at_ns)
#define DUET_FIELDS_BaseOdometry(X) X(header) X(x) X(y) X(phi) X(vx) X(vy) X(omega) X(wheel_rates)
#define DUET_FIELDS_HumanState(X) \
  X(header) X(hand) X(wrist) X(elbow) X(has_wrist) X(has_elbow) X(arm_q) X(arm_jacobian)
#define DUET_FIELDS_FesCommand(X) X(header) X(elbow_flexion_angle) X(hand_open) X(valid_until_ns)
#define DUET_FIELDS_PrimitiveError(X) X(name) X(error_norm) X(value) X(reference)
#define DUET_FIELDS_ComponentHealth(X)                                                                            \
  X(header) X(instance) X(kind) X(state) X(rate_hz) X(measured_rate_hz) X(period_p50_us) X(period_p99_us)        \
      X(period_max_us) X(overruns) X(cycles) X(commands_accepted) X(commands_rejected) X(device_rejected) X(last_error)
#define DUET_FIELDS_TaskEvent(X) X(header) X(name)
#define DUET_FIELDS_Wrench(X) X(header) X(object) X(object_pose) X(grasps) X(grasp_wrenches) X(internal) X(net)
#define DUET_FIELDS_TaskStatus(X) \
  X(header) X(task) X(phase) X(phase_index) X(state) X(reason) X(errors) X(x_a) X(x_r) X(compute_time_us)

}  // namespace duet::mw
