#pragma once
// Runs a scenario in closed loop: controller + simulator, one row of log per control cycle.

#include <functional>
#include <string>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/io/scenario.hpp"

namespace cpwalk {

/// A run's log: named columns (docs/log_columns.md), one row per control cycle, and its summary.
struct RunLog {
  std::vector<std::string> columns;
  std::vector<double> data;  ///< row-major, columns.size() values per row
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  /// Column by name (copy); throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
  int column_index(const std::string& name) const;  ///< −1 when absent

  // summary
  std::string scenario, sim;
  double duration_s = 0.0;  ///< simulated time actually run
  bool fallen = false;
  double fall_time = -1.0;  ///< s, −1 when no fall
  int steps = 0;            ///< footsteps placed (touch-downs)
  double cycle_us_median = 0, cycle_us_p99 = 0, cycle_us_max = 0;
  double real_time_factor = 0.0;  ///< simulated time / wall time of the whole loop
  int fallback_cycles = 0, saturated_cycles = 0, invalid_cycles = 0;
  double zmp_ref_max_outside = 0.0;  ///< m, worst distance of the ZMP reference outside support
  std::vector<Vec2> sole_polygon;
  double step_duration = 0.0, sampling_time = 0.0;
  std::vector<Push> pushes;
  /// Simulator-specific summary numbers (e.g. the full robot's IK residuals), written as is.
  std::vector<std::pair<std::string, double>> extra;
};

struct RunOptions {
  std::string sim = "lipm";
  /// Called after each controller cycle (e.g. to dump its QPs); may be empty.
  std::function<void(long cycle, double t, const WalkingController&)> after_cycle;
};

/// The columns of log.csv common to every simulator (docs/log_columns.md), in order.
const std::vector<std::string>& run_log_columns();
/// The q-quantile (0 ≤ q ≤ 1) of `v`, interpolated between order statistics; 0 when empty.
double percentile(std::vector<double> v, double q);
/// Median, 99th percentile and maximum of `v` into the summary fields of `log`.
void summarize_cycle_times(const std::vector<double>& v, RunLog& log);

/// Runs `scenario` (validated; throws ConfigError on bad settings or an unknown sim name).
RunLog run_scenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cpwalk
