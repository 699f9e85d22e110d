// run_scenario(): a scenario (file, dict or Scenario) in closed loop on the ideal robot or, when
// the MuJoCo adapter is built, the full robot; the log comes back as a dict of numpy arrays (one
// per log.csv column) plus "summary" (the keys of summary.json, docs/log_columns.md).

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/run_output.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#include "cpwalk/sim/log_columns.hpp"
#include "settings_binder.hpp"
#ifdef CPWALK_HAVE_MUJOCO
#include "cpwalk/mujoco/mujoco_plant.hpp"
#endif

namespace cpwalk::python {

namespace {

#ifdef CPWALK_HAVE_MUJOCO
constexpr bool kHaveMujoco = true;
#else
constexpr bool kHaveMujoco = false;
#endif

/// A Scenario from a Scenario, a dict (keys as in a scenario file) or a path (str / PathLike).
Scenario scenario_from(py::handle obj) {
  if (py::isinstance<Scenario>(obj)) return obj.cast<Scenario>();
  if (PyDict_Check(obj.ptr())) {
    Scenario sc;
    try {
      apply_dict(sc, obj, "", Errors::kConfig);
      sc.validate();
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("<dict>: ") + e.what());
    }
    return sc;
  }
  if (PyUnicode_Check(obj.ptr()) || py::hasattr(obj, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(obj).cast<std::string>();
    return load_scenario_file(path);
  }
  throw py::type_error(
      "scenario: expected a path (str or os.PathLike), a dict or a "
      "cpwalk.Scenario, got " +
      py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

// The summary from RunSummary's visit_fields (the keys of summary.json): a non-finite number is
// None (null in the file), nested structs and lists as plain dicts and lists.
py::dict summary_dict(const RunSummary& summary) {
  py::dict s;
  RunSummary copy = summary;
  auto visitor = [&](const char* name, auto& member, const char*) {
    using T = std::remove_cvref_t<decltype(member)>;
    if constexpr (std::is_same_v<T, double>)
      s[py::str(name)] = std::isfinite(member) ? py::object(py::float_(member)) : py::none();
    else
      s[py::str(name)] = to_plain(member);
  };
  visit_fields(visitor, copy);
  for (const auto& [key, value] : summary.extra) s[py::str(key)] = value;
  return s;
}

py::dict log_dict(const RunLog& log) {
  py::dict d;
  const std::size_t nc = log.columns.size();
  const auto rows = static_cast<py::ssize_t>(log.rows());
  for (std::size_t c = 0; c < nc; ++c) {
    py::array_t<double> a(rows);
    auto w = a.mutable_unchecked<1>();
    for (py::ssize_t r = 0; r < rows; ++r) w(r) = log.data[static_cast<std::size_t>(r) * nc + c];
    d[py::str(log.columns[c])] = a;
  }
  d["summary"] = summary_dict(log);
  return d;
}

py::dict run(py::handle scenario, const std::string& sim, py::object out, py::object video) {
  Scenario sc = scenario_from(scenario);
  if (sim != "lipm" && sim != "mujoco")
    fail_field("sim", "\"" + sim + "\"", "\"lipm\" or \"mujoco\"");
  if (!video.is_none() && sim != "mujoco")
    fail_field("video", py::str(video).cast<std::string>(), "used with sim=\"mujoco\" only");
  std::unique_ptr<Plant> plant;
  if (sim == "mujoco") {
#ifdef CPWALK_HAVE_MUJOCO
    mujoco::MujocoRunOptions mo;
    if (!video.is_none())
      mo.video_path = py::module_::import("os").attr("fspath")(video).cast<std::string>();
    plant = mujoco::make_mujoco_plant(sc, mo);
#else
    throw std::runtime_error(
        "run_scenario(sim=\"mujoco\"): this cpwalk was built without the MuJoCo adapter "
        "(CMake target cpwalk_mujoco: CPWALK_WITH_MUJOCO=ON and libmujoco-dev); "
        "cpwalk.HAVE_MUJOCO is False. Use sim=\"lipm\".");
#endif
  } else {
    plant = make_lipm_plant(sc);
  }
  RunLog log;
  {
    py::gil_scoped_release release;
    log = ClosedLoop(sc, std::move(plant)).run();
  }
  if (!out.is_none())
    write_run(log, py::module_::import("os").attr("fspath")(out).cast<std::string>());
  return log_dict(log);
}

}  // namespace

void bind_run(py::module_& m) {
  m.attr("HAVE_MUJOCO") = kHaveMujoco;
  m.def("run_scenario", &run, py::arg("scenario"), py::arg("sim") = "lipm", py::kw_only(),
        py::arg("out") = py::none(), py::arg("video") = py::none(),
        R"(Runs a scenario in closed loop and returns its log.

scenario: a scenario file path (str or os.PathLike), a dict with the keys of a scenario file
    (missing keys keep their defaults; nested dicts for sections) or a cpwalk.Scenario.
sim: "lipm" (the ideal robot) or "mujoco" (the full robot; RuntimeError when this cpwalk was
    built without the MuJoCo adapter, see cpwalk.HAVE_MUJOCO).
out: a directory to also write log.csv and summary.json into (as `cpwalk run`, without figures;
    draw them with `python3 -m cpwalk.plot DIR`).
video: sim="mujoco" only: an MP4 path to render.

Returns a dict: one float64 numpy array per log.csv column (docs/log_columns.md), one entry per
control cycle, and "summary": a dict with the keys of summary.json. A fall is a result (in
the summary), not an error. Bad settings raise cpwalk.ConfigError naming the file or "<dict>"
and the key path.)");
  m.def("load_scenario", py::overload_cast<const std::string&>(&load_scenario_file),
        py::arg("path"),
        "Scenario.load(path): reads, completes with defaults and validates a scenario file.");
  m.def("log_columns", &run_log_columns,
        "The log columns common to every simulator, in log.csv order.");
  m.def(
      "log_column_table",
      [] {
        py::list rows;
        for (const LogColumn& c : kLogColumns) {
          const char* plants = c.plants == ColumnPlants::kRequired ? "required"
                               : c.plants == ColumnPlants::kAll    ? "all"
                                                                   : "mujoco";
          rows.append(py::make_tuple(c.name, c.unit, plants, c.description));
        }
        return rows;
      },
      "Every log.csv column as (name, unit, plants, meaning), in log.csv order; plants is "
      "\"required\" (every plant; the plot script needs it), \"all\" or \"mujoco\" "
      "(docs/log_columns.md is generated from the same table).");
  m.def(
      "summary_keys",
      [] {
        py::list keys;
        RunSummary s;
        auto visitor = [&](const char* name, auto&, const char* doc) {
          keys.append(py::make_tuple(name, doc));
        };
        visit_fields(visitor, s);
        return keys;
      },
      "The keys of summary.json (and of run_scenario()'s \"summary\") as (key, meaning), beyond "
      "which a plant may add its own numbers (docs/mujoco.md).");
  m.def("find_data_file", &find_data_file, py::arg("relative"),
        "The path of a data file (e.g. \"scenarios/table1.yaml\", "
        "\"models/icub_like/icub_like.xml\") in the first directory of data_search_path() "
        "that has it, or \"\" when none has.");
  m.def("data_search_path", &data_search_path,
        "The data directories searched, in order: $CPWALK_DATA_DIR, PREFIX/share/cpwalk of the "
        "installed module, the source tree, the configured install prefix.");
}

}  // namespace cpwalk::python
