// SPDX-License-Identifier: Apache-2.0
// The simulator and the recordings, as the CLI runs them: `duet sim` through lockstep::run_simulation (its
// status CSVs are the CLI's, byte for byte), a recording through bag::export_jsonl (the project's own MCAP
// reader and CDR decoder; `duet bag export`'s lines). The Python side (duet/sim.py, duet/bag.py) turns both into
// numpy arrays.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "duet/bag/bag_tools.hpp"
#include "duet/launch/deployment.hpp"
#include "duet/lockstep/simulation.hpp"

namespace py = pybind11;

namespace duet::python {
namespace {

py::dict run_sim(const std::string& deployment, const std::string& out_dir, double duration_s, std::optional<std::uint32_t> seed,
                 bool until_task_done, int delay_ticks, const std::string& record, const std::vector<std::string>& events) {
  lockstep::SimOptions o;
  for (const std::string& e : events) o.events.push_back(lockstep::parse_timed_event("events", e));
  o.out_dir = out_dir;
  o.duration_s = duration_s;
  o.has_seed = seed.has_value();
  o.seed = seed.value_or(0);
  o.until_task_done = until_task_done;
  o.delay_ticks = delay_ticks;
  o.record = record;
  std::ostringstream log;
  lockstep::SimResult r;
  {
    py::gil_scoped_release unlocked;  // long: minutes of simulated time
    const launch::ResolvedDeployment d = launch::load_deployment(deployment);
    r = lockstep::run_simulation(d, o, log);
  }
  py::dict out;
  out["exit_code"] = r.exit_code;
  out["simulated_s"] = r.simulated_s;
  out["wall_s"] = r.wall_s;
  out["ticks"] = r.ticks;
  out["log"] = log.str();
  return out;
}

std::string export_lines(const std::string& path, const std::vector<std::string>& topics) {
  std::ostringstream out;
  py::gil_scoped_release unlocked;
  bag::export_jsonl(path, topics, out);
  return out.str();
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("_run_sim", &run_sim, py::arg("deployment"), py::arg("out_dir"), py::arg("duration_s"), py::arg("seed"),
        py::arg("until_task_done"), py::arg("delay_ticks"), py::arg("record"), py::arg("events"));
  m.def("_export_jsonl", &export_lines, py::arg("path"), py::arg("topics"));
}

}  // namespace duet::python
