#pragma once
// `cpwalk run`: a scenario file in closed loop on the ideal or the full robot (ClosedLoop).

#include <CLI/CLI.hpp>
#include <string>

namespace cpwalk::cli {

/// Options of `cpwalk run`.
struct RunCommandOptions {
  std::string scenario_path, out_dir, sim = "lipm", dump_dir, format = "png";
  std::string video_path, model_path;
  std::string robot;  ///< --robot: a shipped robot or an import directory
  bool no_plot = false, quiet = false;
  /**@{*/
  double camera_distance = 0, camera_azimuth = 0, camera_elevation = 0;
  CLI::Option *cam_d = nullptr, *cam_a = nullptr, *cam_e = nullptr;  ///< given when non-empty
  /**@}*/
};

/// Adds the `run` subcommand to `app`, its options stored in `o`.
CLI::App* add_run_command(CLI::App& app, RunCommandOptions& o);

/// Runs it; returns the exit code (0, or 1 when plotting failed). Throws ConfigError on bad input.
int run_run_command(RunCommandOptions o);

}  // namespace cpwalk::cli
