#pragma once
// `cpwalk robot import`, `cpwalk robot check` and `cpwalk robot list` (docs/porting.md): a
// humanoid's URDF or MJCF made into a model cpwalk simulates, with the controller's settings
// derived from it.

#include <CLI/CLI.hpp>
#include <string>

namespace cpwalk::cli {

/// Options of `cpwalk robot import|check`.
struct RobotCommandOptions {
  std::string source;   ///< import: ROBOT.urdf or ROBOT.xml
  std::string config;   ///< import: the import config YAML
  std::string out_dir;  ///< import: output directory; check: the directory to check
  CLI::App* import = nullptr;
  CLI::App* check = nullptr;
  CLI::App* list = nullptr;
};

/// Adds the `robot` subcommand (with `import` and `check`) to `app`, its options stored in `o`.
CLI::App* add_robot_command(CLI::App& app, RobotCommandOptions& o);

/// Runs it; returns the exit code (0 done; check: 0 also with warnings). Throws ConfigError on a
/// bad model or config (the caller exits with 2).
int run_robot_command(const RobotCommandOptions& o);

}  // namespace cpwalk::cli
