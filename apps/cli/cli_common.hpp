#pragma once
// Helpers shared by the cpwalk subcommands: the plot script, cycle-time statistics, the plant
// a `--sim` name selects.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cpwalk/core/choice.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/sim/plant.hpp"

namespace cpwalk::cli {

/// The figure formats python/cpwalk/plot.py writes (`--format`).
struct FigureFormatNames {
  static constexpr std::array<std::string_view, 3> kNames{"png", "svg", "pdf"};  ///< names
};
/// A figure format's name.
using FigureFormat = Choice<FigureFormatNames>;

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

/// The plant `sim` names (SimulatorNames) for `scenario`; throws ConfigError when `sim` is not
/// built in, or for options that do not apply to it.
std::unique_ptr<Plant> make_plant(const std::string& sim, const Scenario& scenario,
                                  const PlantOptions& options = {});

}  // namespace cpwalk::cli
