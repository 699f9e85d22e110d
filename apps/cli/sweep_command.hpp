#pragma once
// `cpwalk sweep`: the push-recovery sweep of docs/sweep.md on the ideal or the full robot.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace cpwalk::cli {

/// Options of `cpwalk sweep` (command line; the rest comes from the settings file).
struct SweepCommandOptions {
  std::string config;                   ///< sweep settings YAML; empty = defaults
  std::string sim = "lipm";             ///< lipm | mujoco
  std::string out_dir;                  ///< output directory (required)
  int directions = 0;                   ///< 0 = from the settings
  int phases = 0;                       ///< 0 = from the settings
  int jobs = 0;                         ///< 0 = from the settings (2 by default)
  bool walking = false;                 ///< walk at the settings' walking_speed
  std::optional<double> walking_speed;  ///< m/s, overrides walking_speed (implies walking)
  bool restart = false;                 ///< ignore (delete) the cells of an earlier run in out_dir
  bool no_plot = false;
  bool quiet = false;
  std::string format = "png";
  std::string scheduler;  ///< Dask scheduler address: run through python3 -m cpwalk.sweep
  std::string robot;      ///< --robot: a shipped robot or an import directory (--sim mujoco)
};

/// Adds the `sweep` subcommand to `app`, its options stored in `o`.
CLI::App* add_sweep_command(CLI::App& app, SweepCommandOptions& o);

/// Runs the sweep; returns the process exit code (0 done, 130 interrupted, 1 plotting failed).
/// Throws ConfigError on bad settings.
int run_sweep_command(const SweepCommandOptions& o);

}  // namespace cpwalk::cli
