#pragma once
// Helpers shared by the cpwalk subcommands: the plot script, cycle-time statistics, the plant
// a `--sim` name selects.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cpwalk/sim/plant.hpp"

namespace cpwalk::cli {

/// Runs python/cpwalk/plot.py on a run directory; returns its exit status (1 when not found).
int run_plot(const std::string& dir, const std::string& format, bool quiet);

/// Median, 99th percentile and maximum.
struct Stats {
  double median, p99, max;
};
/// The Stats of `v` (0 when empty).
Stats stats(const std::vector<double>& v);
/// `{"median": …, "p99": …, "max": …}` with 3 decimals.
std::string json_stats(const Stats& s);

/// What a plant needs beyond the scenario (the full robot's video and model).
struct PlantOptions {
  std::string video_path;  ///< --video (mujoco)
  /**@{*/
  std::optional<double> camera_distance, camera_azimuth, camera_elevation;  ///< --camera-*
  /**@}*/
};

/// The plant `sim` names ("lipm", "mujoco") for `scenario`; throws ConfigError when `sim` is not
/// built in, or for options that do not apply to it.
std::unique_ptr<Plant> make_plant(const std::string& sim, const Scenario& scenario,
                                  const PlantOptions& options = {});

}  // namespace cpwalk::cli
