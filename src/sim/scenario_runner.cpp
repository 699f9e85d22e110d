#include "cpwalk/sim/scenario_runner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cpwalk/core/check.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#include "cpwalk/sim/lipm_plant.hpp"

namespace cpwalk {

std::vector<double> RunLog::column(const std::string& name) const {
  const int c = column_index(name);
  if (c < 0) throw std::out_of_range("log has no column " + name);
  std::vector<double> v(rows());
  for (std::size_t r = 0; r < v.size(); ++r) v[r] = data[r * columns.size() + c];
  return v;
}

int RunLog::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

void LogRow::make_finite() {
  for (double& v : v_)
    if (!std::isfinite(v)) v = 0.0;
}

std::vector<std::string> log_column_names(std::size_t count) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < std::min(count, kLogColumns.size()); ++i)
    names.emplace_back(kLogColumns[i].name);
  return names;
}

const std::vector<std::string>& run_log_columns() {
  static const std::vector<std::string> cols = log_column_names(kCommonColumnCount);
  return cols;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

void summarize_cycle_times(const std::vector<double>& cyc, RunSummary& s) {
  s.cycle_us.median = percentile(cyc, 0.5);
  s.cycle_us.p99 = percentile(cyc, 0.99);
  s.cycle_us.max = cyc.empty() ? 0.0 : *std::max_element(cyc.begin(), cyc.end());
}

RunLog run_scenario(const Scenario& sc, const RunOptions& opt) {
  sc.validate();
  if (opt.sim != "lipm")
    fail_field("sim", "\"" + opt.sim + "\"", "\"lipm\" (the only simulator built in)");
  ClosedLoop loop(sc, std::make_unique<LipmPlant>(sc));
  loop.set_cycle_hook(opt.after_cycle);
  return loop.run();
}

}  // namespace cpwalk
