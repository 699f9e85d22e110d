// The push-recovery sweep's pieces for python/cpwalk/sweep.py (docs/sweep.md): settings resolved
// as `cpwalk sweep` resolves them, one cell evaluated (a Dask task), the output directory
// (analysis/sweep_output.hpp) and a local run on threads. Settings travel as YAML text and a cell's
// result as a full-precision cells.csv row (pickle), so a cell measured in another process is
// bit-identical to one measured here.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/analysis/sweep_output.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#include "settings_binder.hpp"
#ifdef CPWALK_HAVE_MUJOCO
#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#endif

namespace cpwalk::python {

namespace {

/// The base settings: defaults (None), a sweep file (str / PathLike) or a dict of its keys.
PushSweepSettings load_settings(py::handle config) {
  if (config.is_none()) return PushSweepSettings{};
  PushSweepSettings s;
  if (PyDict_Check(config.ptr())) {
    try {
      apply_dict(s, config, "sweep", Errors::kConfig);
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("<dict>: ") + e.what());
    }
    return s;
  }
  if (PyUnicode_Check(config.ptr()) || py::hasattr(config, "__fspath__"))
    return load_sweep_settings_file(
        py::module_::import("os").attr("fspath")(config).cast<std::string>());
  throw py::type_error("config: expected None, a path, or a dict of sweep keys");
}

/// As `cpwalk sweep` resolves them: `overrides` (keys of the file, e.g. directions) over the
/// config, the simulator, and on the full robot the model's robot description (for the bound).
std::string resolve_settings(py::handle config, const std::string& sim, py::dict overrides) {
  if (!SimulatorName::allowed(sim))
    fail_field("sim", "\"" + sim + "\"", SimulatorName::names_text());
  PushSweepSettings s = load_settings(config);
  apply_dict(s, overrides, "sweep", Errors::kConfig);
  s.sim = sim;
  s.validate();
  if (sim == "mujoco") {
#ifdef CPWALK_HAVE_MUJOCO
    s.base.robot = load_robot_description_file(mujoco::robot_description_path(s.base.mujoco));
#else
    fail_field("sim", "\"mujoco\"", "a simulator built into this cpwalk (lipm)");
#endif
  }
  return to_yaml(s);
}

PushSweepSettings parse_settings(const std::string& yaml, const std::string& sim) {
  PushSweepSettings s = parse_sweep_settings(yaml, "<sweep settings>");
  s.sim = sim;
  return s;
}

RunFunction run_function(const std::string& sim) {
  if (sim == "lipm")
    return [](const Scenario& sc) { return ClosedLoop(sc, make_lipm_plant(sc)).run(); };
#ifdef CPWALK_HAVE_MUJOCO
  if (sim == "mujoco")
    return [](const Scenario& sc) {
      return ClosedLoop(sc, mujoco::make_mujoco_plant(sc, mujoco::MujocoRunOptions{})).run();
    };
#endif
  fail_field("sim", "\"" + sim + "\"", "a simulator built into this cpwalk");
}

CellResult evaluate(const std::string& yaml, const std::string& sim, int index) {
  const PushSweepSettings s = parse_settings(yaml, sim);
  const std::vector<SweepCell> grid = sweep_grid(s);
  if (index < 0 || index >= static_cast<int>(grid.size()))
    fail_field("index", std::to_string(index),
               "a cell of the grid, in [0, " + std::to_string(grid.size()) + ")");
  const RunFunction run = run_function(sim);
  py::gil_scoped_release release;
  return evaluate_cell(s, grid[static_cast<std::size_t>(index)], run);
}

/// The grid indices of the cells not done in `out`.
std::vector<int> pending_indices(const SweepOutput& out) {
  const std::vector<SweepCell> grid = sweep_grid(out.settings());
  std::vector<int> idx;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (!out.done(grid[i])) idx.push_back(static_cast<int>(i));
  return idx;
}

int run_local(SweepOutput& out) {
  const RunFunction run = run_function(out.settings().sim.str());
  SweepCallbacks cb;
  cb.skip = [&](const SweepCell& c) { return out.done(c); };
  cb.on_cell = [&](const CellResult& r) { out.add(r); };
  py::gil_scoped_release release;
  return static_cast<int>(run_sweep(out.settings(), run, cb).size());
}

void bind_result(py::module_& m) {
  py::class_<CellResult>(m, "SweepCellResult",
                         "One measured sweep cell (a row of cells.csv); pickles exactly.")
      .def_property_readonly(
          "row", [](const CellResult& r) { return sweep_csv_row(r); },
          "The row as written in cells.csv.")
      .def_property_readonly("direction_index",
                             [](const CellResult& r) { return r.cell.direction_index; })
      .def_property_readonly("phase_index", [](const CellResult& r) { return r.cell.phase_index; })
      .def_property_readonly("status", [](const CellResult& r) { return to_string(r.status); })
      .def_readonly("survived_impulse", &CellResult::survived_impulse)
      .def_readonly("ratio", &CellResult::ratio, "survived / the fixed-timing bound")
      .def_readonly("usable_ratio", &CellResult::usable_ratio,
                    "survived / the bound with the timing the controller can use")
      .def_readonly("free_ratio", &CellResult::free_ratio,
                    "survived / the free-timing bound (the headline)")
      .def(py::pickle([](const CellResult& r) { return sweep_csv_row(r, 17); },
                      [](const std::string& row) {
                        std::optional<CellResult> r = parse_sweep_csv_row(row);
                        if (!r) throw std::runtime_error("SweepCellResult: malformed row " + row);
                        return *r;
                      }));
}

void bind_output(py::module_& m) {
  py::class_<SweepOutput>(m, "SweepOutput",
                          "The files of a sweep directory (cells.csv, replay/, summary.json).")
      .def(py::init([](const std::string& dir, const std::string& yaml, const std::string& sim,
                       bool restart) {
             return new SweepOutput(dir, parse_settings(yaml, sim), restart);
           }),
           py::arg("dir"), py::arg("settings"), py::arg("sim"), py::arg("restart") = false,
           "Opens DIR for the settings (YAML of sweep_settings()); resumes its cells.csv.")
      .def("pending", &pending_indices, "Grid indices of the cells not in cells.csv yet.")
      .def("add", &SweepOutput::add, py::arg("result"),
           "Appends the cell's row (flushed) and writes its replay scenario.")
      .def("write_summary", &SweepOutput::write_summary, "Writes summary.json over every row.")
      .def_property_readonly(
          "cells", [](const SweepOutput& o) { return o.cells().size(); }, "Rows in cells.csv.")
      .def_property_readonly("grid_size",
                             [](const SweepOutput& o) { return sweep_grid(o.settings()).size(); })
      .def("run_local", &run_local,
           "Measures the pending cells on the settings' `jobs` threads (as cpwalk sweep); "
           "returns how many.");
}

}  // namespace

void bind_sweep(py::module_& m) {
  bind_result(m);
  bind_output(m);
  m.def("sweep_settings", &resolve_settings, py::arg("config") = py::none(),
        py::arg("sim") = "lipm", py::arg("overrides") = py::dict(),
        "The sweep settings as `cpwalk sweep` resolves them, as YAML text: config (None, a "
        "path or a dict of sweep keys), then overrides (a dict of sweep keys), the simulator and "
        "on sim='mujoco' the model's robot description. Raises cpwalk.ConfigError.");
  m.def("sweep_evaluate_cell", &evaluate, py::arg("settings"), py::arg("sim"), py::arg("index"),
        "Measures cell `index` of the grid (sweep_grid order) of the settings (YAML text); "
        "returns a SweepCellResult. Releases the GIL.");
  m.def("sweep_csv_header", &sweep_csv_header, "The header line of cells.csv.");
}

}  // namespace cpwalk::python
