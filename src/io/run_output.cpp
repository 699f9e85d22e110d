#include "cpwalk/io/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cpwalk {

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}
}  // namespace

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

std::string summary_json(const RunLog& log) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"scenario\": " << quoted(log.scenario) << ",\n";
  o << "  \"sim\": " << quoted(log.sim) << ",\n";
  o << "  \"duration_s\": " << num(log.duration_s) << ",\n";
  o << "  \"fallen\": " << (log.fallen ? "true" : "false") << ",\n";
  o << "  \"fall_time\": " << (log.fallen ? num(log.fall_time) : "null") << ",\n";
  o << "  \"steps\": " << log.steps << ",\n";
  o << "  \"sole_polygon\": [";
  for (std::size_t i = 0; i < log.sole_polygon.size(); ++i)
    o << (i ? ", " : "") << "[" << num(log.sole_polygon[i].x()) << ", "
      << num(log.sole_polygon[i].y()) << "]";
  o << "],\n";
  o << "  \"cycle_us\": {\"median\": " << num(log.cycle_us_median)
    << ", \"p99\": " << num(log.cycle_us_p99) << ", \"max\": " << num(log.cycle_us_max) << "},\n";
  o << "  \"real_time_factor\": " << num(log.real_time_factor) << ",\n";
  o << "  \"step_duration\": " << num(log.step_duration) << ",\n";
  o << "  \"sampling_time\": " << num(log.sampling_time) << ",\n";
  o << "  \"fallback_cycles\": " << log.fallback_cycles << ",\n";
  o << "  \"invalid_input_cycles\": " << log.invalid_cycles << ",\n";
  o << "  \"saturated_cycles\": " << log.saturated_cycles << ",\n";
  o << "  \"zmp_ref_max_outside_m\": " << num(log.zmp_ref_max_outside) << ",\n";
  for (const auto& [key, value] : log.extra)
    o << "  " << quoted(key) << ": " << num(value) << ",\n";
  o << "  \"pushes\": [";
  for (std::size_t i = 0; i < log.pushes.size(); ++i) {
    const Push& p = log.pushes[i];
    o << (i ? ", " : "") << "{\"t\": " << num(p.t) << ", \"impulse\": [" << num(p.impulse[0])
      << ", " << num(p.impulse[1]) << ", " << num(p.impulse[2])
      << "], \"duration\": " << num(p.duration) << "}";
  }
  o << "]\n}\n";
  return o.str();
}

void write_run(const RunLog& log, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  write_log_csv(log, dir + "/log.csv");
  std::ofstream f(dir + "/summary.json");
  if (!f) throw std::runtime_error("cannot write " + dir + "/summary.json");
  f << summary_json(log);
}

}  // namespace cpwalk
