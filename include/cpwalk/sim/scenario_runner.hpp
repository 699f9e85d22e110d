#pragma once
/// @file
/// @brief Runs a scenario in closed loop: controller + simulator, one row of log per control
/// cycle.

#include <functional>
#include <string>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/settings/scenario.hpp"

namespace cpwalk {

/// @brief A run's log: named columns (docs/log_columns.md), one row per control cycle, and its
/// summary.
struct RunLog {
  std::vector<std::string> columns;  ///< column names, in order
  std::vector<double> data;          ///< row-major, columns.size() values per row
  /** @brief Rows in the log. */
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  /// @brief Column by name (copy); throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
  int column_index(const std::string& name) const;  ///< −1 when absent

  // summary
  /**@{*/
  std::string scenario, sim;  ///< scenario name and simulator name ("lipm", "mujoco")
  /**@}*/
  double duration_s = 0.0;  ///< simulated time actually run
  bool fallen = false;      ///< the robot fell (the run stopped then)
  double fall_time = -1.0;  ///< s, −1 when no fall
  int steps = 0;            ///< footsteps placed (touch-downs)
  /**@{*/
  /// @brief µs, median, 99th percentile and maximum of the controller's cycle time.
  double cycle_us_median = 0, cycle_us_p99 = 0, cycle_us_max = 0;
  /**@}*/
  double real_time_factor = 0.0;  ///< simulated time / wall time of the whole loop
  /**@{*/
  /// @brief Cycles with a fallback status, with a saturated command, and with invalid input.
  int fallback_cycles = 0, saturated_cycles = 0, invalid_cycles = 0;
  /**@}*/
  double zmp_ref_max_outside = 0.0;  ///< m, worst distance of the ZMP reference outside support
  std::vector<Vec2> sole_polygon;    ///< m, the robot's sole polygon (sole frame), for plots
  /**@{*/
  double step_duration = 0.0, sampling_time = 0.0;  ///< s, T_sp and T of the run
  /**@}*/
  std::vector<Push> pushes;  ///< the scenario's pushes, for plots
  /** @brief Simulator-specific summary numbers (e.g. the full robot's IK residuals), written as is.
   */
  std::vector<std::pair<std::string, double>> extra;
};

/// @brief How to run a scenario: which simulator, and an optional per-cycle hook.
struct RunOptions {
  std::string sim = "lipm";  ///< simulator name: "lipm" (the ideal robot)
  /** @brief Called after each controller cycle (e.g. to dump its QPs); may be empty. */
  std::function<void(long cycle, double t, const WalkingController&)> after_cycle;
};

/// @brief The columns of log.csv common to every simulator (docs/log_columns.md), in order.
const std::vector<std::string>& run_log_columns();
/// @brief The q-quantile (0 ≤ q ≤ 1) of `v`, interpolated between order statistics; 0 when empty.
double percentile(std::vector<double> v, double q);
/// @brief Median, 99th percentile and maximum of `v` into the summary fields of `log`.
void summarize_cycle_times(const std::vector<double>& v, RunLog& log);

/// @brief Runs `scenario` (validated; throws ConfigError on bad settings or an unknown sim name).
RunLog run_scenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cpwalk
