// SPDX-License-Identifier: Apache-2.0
#include "duet/ctrl/primitives.hpp"

#include "duet/error.hpp"
#include "duet/kin/task_jacobians.hpp"

namespace duet::ctrl {

VectorXt primitive_value(PrimitiveKind kind, const dq::DualQuaternion& x) {
  switch (kind) {
    case PrimitiveKind::kDualPosition: return x.vec8();
    case PrimitiveKind::kOrientation: return x.p.vec4();
    case PrimitiveKind::kPosition: return dq::translation(x).vec4();
    case PrimitiveKind::kDistance: {
      VectorXt v(1);
      v << dq::squared_norm(dq::translation(x));
      return v;
    }
  }
  return {};
}

MatrixXt primitive_jacobian(PrimitiveKind kind, const dq::DualQuaternion& x, const Jacobian8& J) {
  switch (kind) {
    case PrimitiveKind::kDualPosition: return J;
    case PrimitiveKind::kOrientation: return kin::rotation_jacobian(J);
    case PrimitiveKind::kPosition: return kin::translation_jacobian(J, x);
    case PrimitiveKind::kDistance: return kin::distance_jacobian(J, x);
  }
  return {};
}

VectorXt Task::input() const {
  VectorXt u = gain * error;
  if (feedforward.size() == u.size()) u += feedforward;
  return u;
}

Task make_task(PrimitiveKind kind, const dq::DualQuaternion& x, const Jacobian8& J, const dq::DualQuaternion& x_d,
               double gain) {
  Task t;
  t.J = primitive_jacobian(kind, x, J);
  t.error = primitive_value(kind, x_d) - primitive_value(kind, x);
  t.gain = gain;
  return t;
}

Task stack_tasks(std::initializer_list<const Task*> tasks) {
  int rows = 0, cols = -1;
  for (const Task* t : tasks) {
    rows += static_cast<int>(t->J.rows());
    DUET_THROW_UNLESS(ArgumentError, cols < 0 || cols == t->J.cols(), "stack_tasks: tasks have ", cols, " and ",
                      t->J.cols(), " columns");
    cols = static_cast<int>(t->J.cols());
  }
  DUET_THROW_UNLESS(ArgumentError, rows <= kMaxTaskRows, "stack_tasks: ", rows, " rows exceed kMaxTaskRows = ",
                    kMaxTaskRows);
  Task s;
  s.J.resize(rows, cols);
  s.error.resize(rows);
  s.gain = 1.0;  // gains are folded into the stacked error
  int r = 0;
  for (const Task* t : tasks) {
    const int m = static_cast<int>(t->J.rows());
    s.J.middleRows(r, m) = t->J;
    s.error.segment(r, m) = t->input();
    r += m;
  }
  return s;
}

}  // namespace duet::ctrl
