// SPDX-License-Identifier: Apache-2.0
// duet.Robot and the task Jacobians: any robot or body file Duet loads (D-H, MDH, URDF), its forward kinematics
// and pose Jacobian — one configuration, or a batch of N as an (N × n) array looped in C++ without the GIL —
// and the cooperative dual task-space of two arms (x_r, x_a, J_r and the exact J_a).
#include <chrono>
#include <cmath>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "duet/kin/cdts.hpp"
#include "duet/kin/robot_description.hpp"
#include "duet/kin/serial_chain.hpp"
#include "duet/kin/task_jacobians.hpp"
#include "duet/kin/whole_body.hpp"

namespace py = pybind11;

namespace duet::python {
namespace {

// An axis as given, checked: finite, non-zero, normalised (a line needs a unit direction).
Vector3d unit_axis(const Vector3d& a) {
  DUET_THROW_UNLESS(ArgumentError, a.allFinite() && a.norm() > 1e-9, "axis: [", a.x(), ", ", a.y(), ", ", a.z(), "], expected a finite non-zero vector");
  return a.normalized();
}


using dq::DualQuaternion;
using Matrix8X = Eigen::Matrix<double, 8, Eigen::Dynamic>;
using RowsQ = py::array_t<double, py::array::c_style | py::array::forcecast>;

Matrix8X dense(const Jacobian8& J) { return J; }

// The configurations of a batch: a 2-D array with one row of `dof` joint values per configuration.
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> rows_of(const RowsQ& Q, int dof,
                                                                                                   const char* what) {
  if (Q.ndim() != 2 || Q.shape(1) != dof)
    throw py::value_error(std::string(what) + ": expected an (N × " + std::to_string(dof) + ") array of configurations, got " +
                          std::to_string(Q.ndim()) + " dimensions" + (Q.ndim() == 2 ? " of width " + std::to_string(Q.shape(1)) : ""));
  return {Q.data(), Q.shape(0), Q.shape(1)};
}

py::array_t<double> fkm_batch(const kin::SerialChain& c, const RowsQ& Q) {
  const auto rows = rows_of(Q, c.dof(), "fkm_batch");
  py::array_t<double> out({static_cast<py::ssize_t>(rows.rows()), static_cast<py::ssize_t>(8)});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release unlocked;
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      const Eigen::VectorXd q = rows.row(i).transpose();
      Eigen::Map<Eigen::Matrix<double, 8, 1>>(o + 8 * i) = c.fkm(q).vec8();
    }
  }
  return out;
}

// Poses (N × 8) and pose Jacobians (N × 8 × n) of a batch, one forward pass each.
py::tuple fkm_and_jacobian_batch(const kin::SerialChain& c, const RowsQ& Q) {
  const auto rows = rows_of(Q, c.dof(), "fkm_and_jacobian_batch");
  const auto n = static_cast<py::ssize_t>(c.dof()), N = static_cast<py::ssize_t>(rows.rows());
  py::array_t<double> X({N, static_cast<py::ssize_t>(8)}), J({N, static_cast<py::ssize_t>(8), n});
  double* x = X.mutable_data();
  double* j = J.mutable_data();
  {
    py::gil_scoped_release unlocked;
    DualQuaternion xi;
    Jacobian8 Ji;
    VectorXq q(c.dof());  // fixed capacity: no allocation per row
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      q = rows.row(i).transpose();
      c.fkm_and_jacobian(q, xi, Ji);
      Eigen::Map<Eigen::Matrix<double, 8, 1>>(x + 8 * i) = xi.vec8();
      Eigen::Map<Eigen::Matrix<double, 8, Eigen::Dynamic, Eigen::RowMajor>>(j + 8 * n * i, 8, n) = Ji;
    }
  }
  return py::make_tuple(X, J);
}

// One configuration's pose and Jacobian in one call (half the crossings of fkm + pose_jacobian).
py::tuple fkm_and_jacobian(const kin::SerialChain& c, const Eigen::VectorXd& q) {
  DUET_THROW_UNLESS(ArgumentError, q.size() == c.dof(), "q: ", q.size(), " values, expected ", c.dof());
  DualQuaternion x;
  Jacobian8 J;
  c.fkm_and_jacobian(q, x, J);
  return py::make_tuple(x, dense(J));
}

// The same computation looped in C++ (for the benchmark beside the Python calls): ns per configuration.
double native_fkm_and_jacobian_ns(const kin::SerialChain& c, const Eigen::VectorXd& q, int n) {
  DUET_THROW_UNLESS(ArgumentError, q.size() == c.dof() && n > 0, "q: ", q.size(), " values (expected ", c.dof(), "), n: ", n);
  py::gil_scoped_release unlocked;
  VectorXq v = q;
  DualQuaternion x;
  Jacobian8 J;
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    v[0] = q[0] + 1e-9 * (i & 1);  // not hoisted out of the loop
    c.fkm_and_jacobian(v, x, J);
    sink += x.p.w + J(0, 0);
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
  asm volatile("" : : "g"(sink) : "memory");  // the results are used: the loop is not optimised away
  return ns;
}

py::dict cdts(const DualQuaternion& x1, const Matrix8X& J1, const DualQuaternion& x2, const Matrix8X& J2) {
  if (J1.cols() != J2.cols())
    throw py::value_error("cdts: J1 has " + std::to_string(J1.cols()) + " columns, J2 " + std::to_string(J2.cols()) +
                          ": both over one joint vector (embed each arm's columns, zeros for the other's)");
  if (J1.cols() > kMaxBodyDof) throw py::value_error("cdts: more than " + std::to_string(kMaxBodyDof) + " joints");
  kin::CdtsState s;
  kin::cooperative_task_space(x1, Jacobian8(J1), x2, Jacobian8(J2), s);
  py::dict d;
  d["x_r"] = s.x_r;
  d["x_a"] = s.x_a;
  d["J_r"] = dense(s.J_r);
  d["J_a"] = dense(s.J_a);
  return d;
}

// A whole body evaluated at one configuration: the arms' poses and the cooperative variables with their
// Jacobians over ν = [base inputs; torso; left; right].
py::dict evaluate_body(const kin::WholeBody& b, const Eigen::Vector3d& base, const Eigen::VectorXd& torso, const Eigen::VectorXd& left,
                       const Eigen::VectorXd& right) {
  const auto sized = [](const Eigen::VectorXd& v, int n, const char* what) {
    if (v.size() != n) throw py::value_error(std::string(what) + ": " + std::to_string(v.size()) + " values, expected " + std::to_string(n));
    return VectorXq(v);
  };
  kin::BodyConfiguration c;
  c.base = base;
  c.torso = sized(torso, b.torso_dof(), "torso");
  c.left = sized(left, b.left().dof(), "left");
  c.right = sized(right, b.right().dof(), "right");
  kin::BodyKinematics k;
  b.evaluate(c, k);
  py::dict d;
  d["x1"] = k.x1, d["x2"] = k.x2, d["x_r"] = k.x_r, d["x_a"] = k.x_a;
  d["J1"] = dense(k.J1), d["J2"] = dense(k.J2), d["J_r"] = dense(k.J_r), d["J_a"] = dense(k.J_a);
  return d;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<kin::SerialChain>(m, "Robot", "A serial chain loaded from a Duet robot or body file (D-H, MDH, URDF).")
      .def_property_readonly("name", &kin::SerialChain::name)
      .def_property_readonly("dof", &kin::SerialChain::dof)
      .def_property_readonly("joint_names", &kin::SerialChain::joint_names)
      .def_property_readonly("lower_limits", [](const kin::SerialChain& c) { return Eigen::VectorXd(c.lower_limits()); })
      .def_property_readonly("upper_limits", [](const kin::SerialChain& c) { return Eigen::VectorXd(c.upper_limits()); })
      .def_property_readonly("velocity_limits", [](const kin::SerialChain& c) { return Eigen::VectorXd(c.velocity_limits()); })
      .def_property("base", &kin::SerialChain::base, &kin::SerialChain::set_base)
      .def_property("effector", &kin::SerialChain::effector, &kin::SerialChain::set_effector)
      .def("fkm", [](const kin::SerialChain& c, const Eigen::VectorXd& q) { return c.fkm(q); }, py::arg("q"))
      .def("fkm", [](const kin::SerialChain& c, const Eigen::VectorXd& q, int to_link) { return c.fkm(q, to_link); },
           py::arg("q"), py::arg("to_link"), "The pose of link `to_link` (0 = the base).")
      .def("pose_jacobian", [](const kin::SerialChain& c, const Eigen::VectorXd& q) { return dense(c.pose_jacobian(q)); }, py::arg("q"))
      .def("pose_jacobian", [](const kin::SerialChain& c, const Eigen::VectorXd& q, int to_link) { return dense(c.pose_jacobian(q, to_link)); },
           py::arg("q"), py::arg("to_link"))
      .def("fkm_and_jacobian", &fkm_and_jacobian, py::arg("q"), "(fkm(q), pose_jacobian(q)) in one call.")
      .def("_native_fkm_and_jacobian_ns", &native_fkm_and_jacobian_ns, py::arg("q"), py::arg("n"),
           "Benchmark helper: ns per fkm_and_jacobian looped n times in C++.")
      .def("fkm_batch", &fkm_batch, py::arg("Q"), "Poses of an (N × n) array of configurations: an (N × 8) array.")
      .def("fkm_and_jacobian_batch", &fkm_and_jacobian_batch, py::arg("Q"),
           "Poses (N × 8) and pose Jacobians (N × 8 × n) of an (N × n) array of configurations.")
      .def("__repr__", [](const kin::SerialChain& c) { return "Robot('" + c.name() + "', " + std::to_string(c.dof()) + " joints)"; });
  m.def("load_robot", &kin::load_robot, py::arg("path"), "Loads a robot or body file (config/robots/*.yaml).");
  py::class_<kin::WholeBody>(m, "Body", "A whole body: [mobile base] → [torso] → two arms (the extended CDTS, definition 4.1).")
      .def_property_readonly("name", &kin::WholeBody::name)
      .def_property_readonly("dof", &kin::WholeBody::dof, "Columns of the whole-body Jacobians: base inputs + torso + left + right.")
      .def_property_readonly("base_dof", &kin::WholeBody::base_dof)
      .def_property_readonly("torso_dof", &kin::WholeBody::torso_dof)
      .def_property_readonly("left", &kin::WholeBody::left)
      .def_property_readonly("right", &kin::WholeBody::right)
      .def("evaluate", &evaluate_body, py::arg("base") = Eigen::Vector3d::Zero(), py::arg("torso") = Eigen::VectorXd(),
           py::arg("left"), py::arg("right"),
           "x1, x2, x_r, x_a and J1, J2, J_r, J_a (8 × dof, exact J_a) at base [x y φ] and the chains' joints.");
  m.def("load_body", &kin::load_body, py::arg("path"), "Loads a whole-body file (config/robots/assist_robot.yaml, ...).");

  m.def("translation_jacobian", [](const Matrix8X& J, const DualQuaternion& x) { return Eigen::MatrixXd(kin::translation_jacobian(Jacobian8(J), x)); },
        py::arg("J"), py::arg("x"), "Jacobian (4 × n) of the translation quaternion of x.");
  m.def("rotation_jacobian", [](const Matrix8X& J) { return Eigen::MatrixXd(kin::rotation_jacobian(Jacobian8(J))); }, py::arg("J"));
  m.def("distance_jacobian", [](const Matrix8X& J, const DualQuaternion& x) { return Eigen::MatrixXd(kin::distance_jacobian(Jacobian8(J), x)); },
        py::arg("J"), py::arg("x"), "Jacobian (1 × n) of the squared distance of x's origin (thesis 3.59).");
  m.def("frame_line", [](const DualQuaternion& x, const Vector3d& axis) { return kin::frame_line(x, unit_axis(axis)); }, py::arg("x"),
        py::arg("axis") = Vector3d::UnitZ(), "The Plücker line l + ε (p × l) through x's origin along its axis (default z).");
  m.def("line_jacobian", [](const Matrix8X& J, const DualQuaternion& x, const Vector3d& axis) {
          return Eigen::MatrixXd(kin::line_jacobian(Jacobian8(J), x, unit_axis(axis)));
        }, py::arg("J"), py::arg("x"), py::arg("axis") = Vector3d::UnitZ(),
        "Jacobian (8 × n) of frame_line(x, axis): vec8 of the line's rate = J_line q̇ (DQ Robotics' line_jacobian).");
  m.def("relative_pose", [](const DualQuaternion& x1, const DualQuaternion& x2) { return kin::relative_pose(x1, x2); });
  m.def("absolute_pose", [](const DualQuaternion& x1, const DualQuaternion& x2) { return kin::absolute_pose(x1, x2); });
  m.def("cdts", &cdts, py::arg("x1"), py::arg("J1"), py::arg("x2"), py::arg("J2"),
        "The cooperative dual task-space: {'x_r', 'x_a', 'J_r', 'J_a'} (exact J_a), J1 and J2 over one joint vector.");
}

}  // namespace duet::python
