#pragma once
/// @file
/// @brief Runs a scenario in closed loop on the ideal robot: run_scenario(), a thin wrapper of
/// ClosedLoop (closed_loop.hpp) over LipmPlant; the run's log and summary.

#include <functional>
#include <string>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/sim/run_summary.hpp"

namespace cpwalk {

/// @brief A run's log: named columns (log_columns.hpp, docs/log_columns.md), one row per control
/// cycle, and its summary (the RunSummary base: summary.json).
struct RunLog : RunSummary {
  std::vector<std::string> columns;  ///< column names, in order
  std::vector<double> data;          ///< row-major, columns.size() values per row
  /** @brief Rows in the log. */
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  /// @brief Column by name (copy); throws std::out_of_range for an unknown name.
  std::vector<double> column(const std::string& name) const;
  int column_index(const std::string& name) const;  ///< −1 when absent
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
/// @brief Median, 99th percentile and maximum of `v` into `summary.cycle_us`.
void summarize_cycle_times(const std::vector<double>& v, RunSummary& summary);

/// @brief Runs `scenario` on the ideal robot: ClosedLoop(scenario, LipmPlant).run() (validated;
/// throws ConfigError on bad settings or a sim name other than "lipm").
RunLog run_scenario(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cpwalk
