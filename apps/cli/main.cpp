// cpwalk — the command-line tool: run scenarios, benchmark the controller, plot runs.
// Exit codes: 0 success (a fall is a result, not an error), 1 runtime failure, 2 bad input.

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <tuple>

#include "bench_command.hpp"
#include "cli_common.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/run_output.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/log_columns.hpp"
#include "run_command.hpp"
#ifdef CPWALK_HAVE_MUJOCO
#include "robot_command.hpp"
#endif
#include "sweep_command.hpp"
#ifdef CPWALK_HAVE_SERVE
#include "serve_command.hpp"
#endif

using namespace cpwalk;

namespace {

struct Options {
  cli::RunCommandOptions run;
  cli::BenchCommandOptions bench;
  cli::SweepCommandOptions sweep;
  std::string plot_dir, plot_format = "png", check_path;
  bool columns_markdown = false, columns_python = false, summary_markdown = false;
#ifdef CPWALK_HAVE_SERVE
  cli::ServeCommandOptions serve;
#endif
#ifdef CPWALK_HAVE_MUJOCO
  cli::RobotCommandOptions robot;
#endif
};

struct Commands {
  CLI::App *run, *bench, *plot, *check, *sweep, *columns;
  CLI::App *serve = nullptr, *view = nullptr, *robot = nullptr;
};

Commands add_commands(CLI::App& app, Options& o) {
  Commands c{};
  c.run = cli::add_run_command(app, o.run);
  c.bench = cli::add_bench_command(app, o.bench);
  c.plot = app.add_subcommand("plot", "Draw the standard figures of a run directory");
  c.plot->add_option("dir", o.plot_dir, "Run directory (log.csv, summary.json)")->required();
  c.plot->add_option("--format", o.plot_format, "png, svg or pdf")
      ->check(CLI::IsMember(cli::FigureFormat::name_list()));
  c.check = app.add_subcommand("check", "Validate a scenario file and print it with defaults");
  c.check->add_option("scenario", o.check_path, "Scenario YAML file")->required();
  c.sweep = cli::add_sweep_command(app, o.sweep);
  c.columns = app.add_subcommand(
      "columns", "Print the log.csv columns (name, unit, plants, meaning) or summary.json keys");
  c.columns->add_flag("--markdown", o.columns_markdown,
                      "The Markdown table of docs/log_columns.md");
  c.columns->add_flag("--python", o.columns_python, "python/cpwalk/columns.py");
  c.columns->add_flag("--summary", o.summary_markdown, "The Markdown table of summary.json's keys");
#ifdef CPWALK_HAVE_SERVE
  std::tie(c.serve, c.view) = cli::add_serve_commands(app, o.serve);
#endif
#ifdef CPWALK_HAVE_MUJOCO
  c.robot = cli::add_robot_command(app, o.robot);
#endif
  return c;
}

int print_columns(const Options& o) {
  if (o.summary_markdown)
    std::cout << summary_keys_markdown();
  else if (o.columns_python)
    std::cout << log_columns_python();
  else if (o.columns_markdown)
    std::cout << log_columns_markdown();
  else
    for (const LogColumn& c : kLogColumns)
      std::cout << c.name << "\t" << c.unit << "\t" << c.description << "\n";
  return 0;
}

int dispatch(const Commands& c, const Options& o) {
  if (*c.run) return cli::run_run_command(o.run);
  if (*c.sweep) return cli::run_sweep_command(o.sweep);
  if (*c.plot) return cli::run_plot(o.plot_dir, o.plot_format, false) == 0 ? 0 : 2;
  if (*c.check) {
    std::cout << to_yaml(load_scenario_file(o.check_path));
    return 0;
  }
  if (*c.bench) return cli::run_bench_command(o.bench);
  if (*c.columns) return print_columns(o);
#ifdef CPWALK_HAVE_MUJOCO
  if (*c.robot) return cli::run_robot_command(o.robot);
#endif
#ifdef CPWALK_HAVE_SERVE
  if (*c.serve || *c.view) return cli::run_serve_command(o.serve, c.view->parsed());
#endif
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cpwalk: capture-point MPC walking controller (run, sweep, bench, plot)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cpwalk 0.1.0");
  Options o;
  const Commands commands = add_commands(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    return dispatch(commands, o);
  } catch (const ConfigError& e) {
    std::cerr << "cpwalk: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cpwalk: " << e.what() << "\n";
    return 1;
  }
}
