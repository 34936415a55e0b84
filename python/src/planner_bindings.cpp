// SPDX-License-Identifier: Apache-2.0
// duet.Planner: the whole-body planner (libs/planning) built from its files and stepped on Python-made inputs —
// the states it would receive, checked on the way in as over DDS (Inputs::offer_state) — returning the commands,
// the status and the log lines of the step. Its state can be snapshotted and restored.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "duet/plan/planner.hpp"

namespace py = pybind11;

namespace duet::python {
namespace {

// A planner with its Inputs and Outputs (sized once: a step allocates nothing on the C++ side).
struct PyPlanner {
  explicit PyPlanner(const std::string& path)
      : planner(plan::load_planner(path)), in(planner.make_inputs()), out(planner.make_outputs()) {}
  plan::Planner planner;
  plan::Inputs in;
  plan::Outputs out;
  mw::KinematicState scratch;
  mw::HumanState scratch_frame;
};

std::size_t index_of(const std::vector<std::string>& names, const std::string& name, const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw py::value_error(std::string(what) + " '" + name + "' is not one of the planner's (" + known + ")");
}

const char* verdict_name(plan::Verdict v) {
  return v == plan::Verdict::kRunning ? "running" : v == plan::Verdict::kDone ? "done" : "failed";
}

py::dict step(PyPlanner& p, std::int64_t now_ns, std::int64_t stamp_ns, const py::dict& states, const py::dict& frames,
              const std::vector<std::string>& events) {
  for (const auto& [k, v] : states) {
    const std::string name = py::str(k);
    const std::size_t i = index_of(p.planner.subsystems(), name, "subsystem");
    p.scratch = mw::KinematicState{};
    from_py(v, p.scratch, "states['" + name + "']");
    p.in.offer_state(i, p.scratch, name, now_ns);
  }
  for (const auto& [k, v] : frames) {
    const std::string name = py::str(k);
    const std::size_t i = index_of(p.planner.frame_sources(), name, "frame source");
    p.scratch_frame = mw::HumanState{};
    from_py(v, p.scratch_frame, "frames['" + name + "']");
    p.in.offer_frame(i, p.scratch_frame, now_ns);
  }
  p.in.now_ns = now_ns;
  p.in.stamp_ns = stamp_ns;
  p.in.events = events;
  p.planner.step(p.in, p.out);
  p.in.events.clear();
  py::dict commands;
  for (std::size_t i = 0; i < p.out.commands.size(); ++i)
    if (p.out.commands[i].send) commands[py::str(p.planner.subsystems()[i])] = to_py(p.out.commands[i].msg);
  py::list log;
  for (std::size_t l = 0; l < p.out.log_count; ++l) log.append(p.out.log[l].text);
  py::dict r;
  r["commands"] = commands;
  r["status"] = p.out.status_due ? to_py(p.out.status) : py::object(py::none());
  r["log"] = log;
  r["verdict"] = verdict_name(p.out.verdict);
  return r;
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<plan::PlannerState>(m, "PlannerState", "A snapshot of a planner's progress (Planner.state()); restore() takes it back.");
  py::class_<PyPlanner>(m, "Planner", "The whole-body planner of a planner file (config/planner/*.yaml) and its task.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("subsystems", [](const PyPlanner& p) { return p.planner.subsystems(); })
      .def_property_readonly("frame_sources", [](const PyPlanner& p) { return p.planner.frame_sources(); })
      .def_property_readonly("phase", [](const PyPlanner& p) { return p.planner.phase(); })
      .def_property_readonly("verdict", [](const PyPlanner& p) { return verdict_name(p.planner.verdict()); })
      .def_property_readonly("rate_hz", [](const PyPlanner& p) { return p.planner.setup().planner.rate_hz(); })
      .def("step", &step, py::arg("now_ns"), py::arg("stamp_ns"), py::arg("states") = py::dict(), py::arg("frames") = py::dict(),
           py::arg("events") = std::vector<std::string>{},
           "One cycle: `states` maps subsystem → KinematicState dict (the newest received at now_ns), `frames` frame source → "
           "HumanState dict; returns {'commands': subsystem → JointVelocityCommand dict, 'status': TaskStatus dict or None, "
           "'log': [...], 'verdict': 'running'|'done'|'failed'}.")
      .def("state", [](const PyPlanner& p) { return p.planner.state(); })
      .def("restore", [](PyPlanner& p, const plan::PlannerState& s) { p.planner.restore(s); }, py::arg("state"));
}

}  // namespace duet::python
