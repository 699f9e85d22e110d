#include "cpwalk/io/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cpwalk/io/json_writer.hpp"
#include "cpwalk/sim/log_columns.hpp"

namespace cpwalk {

void write_log_csv(const RunLog& log, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  const std::size_t nc = log.columns.size();
  for (std::size_t c = 0; c < nc; ++c) f << (c ? "," : "") << log.columns[c];
  f << '\n';
  char buf[32];
  for (std::size_t r = 0; r < log.rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      const double v = log.data[r * nc + c];
      if (std::isfinite(v))
        std::snprintf(buf, sizeof buf, "%.9g", v);
      else
        std::snprintf(buf, sizeof buf, "nan");
      if (c) f << ',';
      f << buf;
    }
    f << '\n';
  }
  if (!f) throw std::runtime_error("error writing " + path);
}

std::string summary_json(const RunSummary& summary) { return json_object(summary, summary.extra); }

void write_run(const RunLog& log, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  write_log_csv(log, dir + "/log.csv");
  std::ofstream f(dir + "/summary.json");
  if (!f) throw std::runtime_error("cannot write " + dir + "/summary.json");
  f << summary_json(log);
  if (!f) throw std::runtime_error("error writing " + dir + "/summary.json");
}

namespace {

const char* plants_label(ColumnPlants p) {
  switch (p) {
    case ColumnPlants::kRequired:
      return "all (required)";
    case ColumnPlants::kAll:
      return "all";
    case ColumnPlants::kMujoco:
      return "mujoco";
  }
  return "";
}

const char* plants_key(ColumnPlants p) {
  switch (p) {
    case ColumnPlants::kRequired:
      return "required";
    case ColumnPlants::kAll:
      return "all";
    case ColumnPlants::kMujoco:
      return "mujoco";
  }
  return "";
}

std::string python_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

std::string log_columns_markdown() {
  std::string o = "| column | unit | plants | meaning |\n|---|---|---|---|\n";
  for (const LogColumn& c : kLogColumns)
    o += std::string("| `") + c.name + "` | " + c.unit + " | " + plants_label(c.plants) + " | " +
         c.description + " |\n";
  return o;
}

std::string summary_keys_markdown() {
  std::string o = "| key | meaning |\n|---|---|\n";
  RunSummary s;
  auto visitor = [&](const char* name, auto&, const char* description) {
    o += std::string("| `") + name + "` | " + description + " |\n";
  };
  visit_fields(visitor, s);
  return o;
}

std::string log_columns_python() {
  std::string o =
      "\"\"\"The columns of log.csv: (name, unit, plants, meaning), in log.csv order.\n\n"
      "Generated from include/cpwalk/sim/log_columns.hpp by `cpwalk columns --python`; do not "
      "edit\n(tests/scenario/test_log_columns.cpp fails when this file is stale). plants: "
      "\"required\" (every\nplant writes it and the plot script needs it), \"all\" (every plant), "
      "\"mujoco\" (the full robot).\n\"\"\"\n\nCOLUMNS = (\n";
  for (const LogColumn& c : kLogColumns)
    o += "    (" + python_string(c.name) + ", " + python_string(c.unit) + ", " +
         python_string(plants_key(c.plants)) + ",\n     " + python_string(c.description) + "),\n";
  o += ")\n\n#: Names, in log.csv order.\nNAMES = tuple(c[0] for c in COLUMNS)\n"
       "#: Columns every log.csv has (the plot script requires them).\n"
       "REQUIRED = tuple(c[0] for c in COLUMNS if c[2] == \"required\")\n"
       "#: Columns every plant writes.\n"
       "COMMON = tuple(c[0] for c in COLUMNS if c[2] in (\"required\", \"all\"))\n"
       "#: Unit of each column.\nUNITS = {c[0]: c[1] for c in COLUMNS}\n";
  return o;
}

}  // namespace cpwalk
