// SPDX-License-Identifier: Apache-2.0
// `import duet`: Duet's C++ libraries from Python, no second implementation of anything. Duet's errors arrive as
// ValueError (bad input: ConfigError, ArgumentError, ModelError) or RuntimeError, with Duet's message.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "duet/error.hpp"

PYBIND11_MODULE(_duet, m) {
  m.doc() = "Duet: dual-quaternion kinematics and control of two-arm mobile manipulators (C++ core).";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const duet::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const duet::ArgumentError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const duet::ModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const duet::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  duet::python::bind_dq(m);
  duet::python::bind_kinematics(m);
  duet::python::bind_runs(m);
  duet::python::bind_wire(m);
  duet::python::bind_planner(m);
}
