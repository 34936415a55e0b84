// SPDX-License-Identifier: Apache-2.0
#pragma once
// The parts of the `duet` Python module, one per library it exposes.
#include <pybind11/pybind11.h>

namespace duet::python {

void bind_dq(pybind11::module_& m);
void bind_kinematics(pybind11::module_& m);
void bind_runs(pybind11::module_& m);
void bind_wire(pybind11::module_& m);
void bind_planner(pybind11::module_& m);

}  // namespace duet::python
