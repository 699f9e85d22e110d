#pragma once
// `cpwalk serve` (drive and push the robot live in a browser) and `cpwalk view` (replay a run
// directory in the same page): docs/serve.md.

#include <CLI/CLI.hpp>
#include <string>

namespace cpwalk::cli {

/// Options of `cpwalk serve` and `cpwalk view`.
struct ServeCommandOptions {
  std::string sim = "lipm";           ///< lipm | mujoco
  std::string scenario;               ///< scenario YAML (settings, and commands until one is sent)
  std::string host = "127.0.0.1";     ///< address to bind
  int port = 8080;                    ///< TCP port (0: any free one)
  std::string out_dir = "out/serve";  ///< `save` writes run-NNN/ here
  double duration = 1800.0;           ///< s of simulated time a run lasts at most
  bool paused = false;                ///< start paused
  double speed = 1.0;                 ///< real-time factor at the start
  std::string view_dir;               ///< `view`: the run directory to replay
};

/// Adds `serve` and `view` to `app`; returns them (serve, view).
std::pair<CLI::App*, CLI::App*> add_serve_commands(CLI::App& app, ServeCommandOptions& o);

/// Runs the server until SIGINT/SIGTERM; returns the exit code. Throws ConfigError on bad input.
int run_serve_command(const ServeCommandOptions& o, bool view);

}  // namespace cpwalk::cli
