// SPDX-License-Identifier: Apache-2.0
// duet.DQ: libs/dq's dual quaternion with numpy in and out, named as DQ Robotics names them (vec8, P, D, conj,
// translation, haminus8, ...), so a dqrobotics script ports by changing its imports.
#include <pybind11/eigen.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>

#include <sstream>

#include "bindings.hpp"
#include "duet/dq/decompositional.hpp"
#include "duet/dq/dq.hpp"
#include "duet/dq/hamilton.hpp"
#include "duet/dq/log_exp.hpp"
#include "duet/dq/plucker.hpp"
#include "duet/error.hpp"

namespace py = pybind11;

namespace duet::python {
namespace {

using dq::DualQuaternion;
using dq::Quaternion;

// A DQ from 8 numbers (or 4, a quaternion; or 3, a pure translation quaternion as DQ Robotics' DQ(v) for v of size 3
// is not defined — refused).
DualQuaternion from_array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() == 8) return DualQuaternion::from_vec8(v);
  if (v.size() == 4) return dq::dq_of(Quaternion::from_vec4(v));
  if (v.size() == 1) return dq::dq_of(Quaternion{v[0], 0, 0, 0});
  throw py::value_error("DQ: " + std::to_string(v.size()) + " numbers, expected 8 (a dual quaternion), 4 (a quaternion) or 1");
}

Eigen::Vector4d vec4(const DualQuaternion& x) { return x.p.vec4(); }
Eigen::Matrix<double, 6, 1> vec6(const DualQuaternion& x) {
  Eigen::Matrix<double, 6, 1> v;
  v << x.p.x, x.p.y, x.p.z, x.d.x, x.d.y, x.d.z;
  return v;
}
Eigen::Vector3d vec3(const DualQuaternion& x) { return {x.p.x, x.p.y, x.p.z}; }
DualQuaternion primary(const DualQuaternion& x) { return dq::dq_of(x.p); }
DualQuaternion dual(const DualQuaternion& x) { return dq::dq_of(x.d); }
DualQuaternion translation(const DualQuaternion& x) { return dq::dq_of(dq::translation(x)); }
DualQuaternion rotation(const DualQuaternion& x) { return dq::dq_of(dq::rotation(x)); }
DualQuaternion norm(const DualQuaternion& x) {
  const dq::DualNumber n = dq::norm(x);
  return {{n.primary, 0, 0, 0}, {n.dual, 0, 0, 0}};
}

std::string repr(const DualQuaternion& x) {
  std::ostringstream s;
  s.precision(6);
  s << "DQ(" << x << ")";
  return s.str();
}

}  // namespace

void bind_dq(py::module_& m) {
  py::class_<DualQuaternion>(m, "DQ", "A dual quaternion h = P(h) + ε D(h) (libs/dq).")
      .def(py::init([] { return DualQuaternion{}; }), "The zero dual quaternion.")
      .def(py::init(&from_array), py::arg("coefficients"), "From 8 coefficients [w x y z w' x' y' z'], 4 (a quaternion) or 1.")
      .def(py::init([](double w, double x, double y, double z, double w2, double x2, double y2, double z2) {
             return DualQuaternion{{w, x, y, z}, {w2, x2, y2, z2}};
           }),
           py::arg("w"), py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("z") = 0.0, py::arg("w_dual") = 0.0,
           py::arg("x_dual") = 0.0, py::arg("y_dual") = 0.0, py::arg("z_dual") = 0.0)
      .def("vec8", &DualQuaternion::vec8)
      .def("vec4", &vec4)
      .def("vec6", &vec6)
      .def("vec3", &vec3)
      .def("P", &primary, "The primary part as a DQ.")
      .def("D", &dual, "The dual part as a DQ.")
      .def("Re", &DualQuaternion::re)
      .def("Im", &DualQuaternion::im)
      .def("conj", [](const DualQuaternion& x) { return dq::conj(x); })
      .def("inv", [](const DualQuaternion& x) { return dq::inverse(x); })
      .def("norm", &norm)
      .def("translation", &translation)
      .def("rotation", &rotation)
      .def("rotation_angle", [](const DualQuaternion& x) { return dq::rotation_angle(x); })
      .def("rotation_axis", [](const DualQuaternion& x) { return dq::dq_of(dq::rotation_axis(x)); })
      .def("log", [](const DualQuaternion& x) { return dq::log(x); })
      .def("exp", [](const DualQuaternion& x) { return dq::exp(x); })
      .def("pow", [](const DualQuaternion& x, double t) { return dq::pow(x, t); })
      .def("normalize", [](const DualQuaternion& x) { return dq::normalize(x); })
      .def("is_unit", [](const DualQuaternion& x, double tol) { return dq::is_unit(x, tol); }, py::arg("tol") = dq::kUnitTolerance)
      .def("hamiplus8", [](const DualQuaternion& x) { return dq::hplus8(x); })
      .def("haminus8", [](const DualQuaternion& x) { return dq::hminus8(x); })
      .def("hamiplus4", [](const DualQuaternion& x) { return dq::hplus4(x.p); })
      .def("haminus4", [](const DualQuaternion& x) { return dq::hminus4(x.p); })
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(py::self * py::self)
      .def(py::self * double())
      .def(double() * py::self)
      .def("__truediv__", [](const DualQuaternion& x, double s) { return (1.0 / s) * x; })
      .def("__eq__", [](const DualQuaternion& a, const DualQuaternion& b) { return a == b; })
      .def("__array__", [](const DualQuaternion& x, py::object) { return Eigen::Matrix<double, 8, 1>(x.vec8()); }, py::arg("dtype") = py::none())
      .def("__repr__", &repr)
      .def(py::pickle([](const DualQuaternion& x) { return Eigen::Matrix<double, 8, 1>(x.vec8()); },
                      [](const Eigen::Matrix<double, 8, 1>& v) { return DualQuaternion::from_vec8(v); }));

  // DQ Robotics' free functions and constants.
  m.attr("i_") = dq::dq_of(Quaternion{0, 1, 0, 0});
  m.attr("j_") = dq::dq_of(Quaternion{0, 0, 1, 0});
  m.attr("k_") = dq::dq_of(Quaternion{0, 0, 0, 1});
  m.attr("E_") = DualQuaternion{{0, 0, 0, 0}, {1, 0, 0, 0}};
  m.def("vec8", &DualQuaternion::vec8);
  m.def("vec4", &vec4);
  m.def("vec6", &vec6);
  m.def("vec3", &vec3);
  m.def("P", &primary);
  m.def("D", &dual);
  m.def("conj", [](const DualQuaternion& x) { return dq::conj(x); });
  m.def("inv", [](const DualQuaternion& x) { return dq::inverse(x); });
  m.def("norm", &norm);
  m.def("translation", &translation);
  m.def("rotation", &rotation);
  m.def("log", [](const DualQuaternion& x) { return dq::log(x); });
  m.def("exp", [](const DualQuaternion& x) { return dq::exp(x); });
  m.def("pow", [](const DualQuaternion& x, double t) { return dq::pow(x, t); });
  m.def("normalize", [](const DualQuaternion& x) { return dq::normalize(x); });
  m.def("hamiplus8", [](const DualQuaternion& x) { return dq::hplus8(x); });
  m.def("haminus8", [](const DualQuaternion& x) { return dq::hminus8(x); });
  m.def("dec_mul", [](const DualQuaternion& a, const DualQuaternion& b) { return dq::dec_mul(a, b); },
        "The decompositional product (thesis 4.2): translations in the first frame, rotations composed.");
  m.def("plucker_line", [](const DualQuaternion& direction, const DualQuaternion& point) {
          return dq::plucker_line(direction.p, point.p);
        }, py::arg("direction"), py::arg("point"), "The Plücker line l + ε p × l through `point` along the unit `direction`.");
  m.def("from_rotation_translation", [](const DualQuaternion& r, const DualQuaternion& t) {
          return dq::from_rotation_translation(r.p, t.p);
        }, py::arg("r"), py::arg("t"), "r + ε ½ t r (a unit rotation r, a pure translation t).");
  m.def("rotation_about", [](double angle, const Eigen::Vector3d& axis) { return dq::dq_of(dq::rotation(angle, axis)); },
        py::arg("angle"), py::arg("axis"), "cos(φ/2) + sin(φ/2) n.");
}

}  // namespace duet::python
