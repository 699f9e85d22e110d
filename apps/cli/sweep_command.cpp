#include "sweep_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <sys/wait.h>  // WEXITSTATUS
#include <unistd.h>    // isatty

#include "cli_common.hpp"
#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/analysis/robot_scaling.hpp"
#include "cpwalk/analysis/sweep_output.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#ifdef CPWALK_HAVE_MUJOCO
#include "cpwalk/mujoco/mujoco_runner.hpp"
#endif

namespace fs = std::filesystem;

namespace cpwalk::cli {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_sigint(int) {
  g_stop = true;
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

std::string sweep_plot_script() { return find_data_file("python/cpwalk/sweep_plot.py"); }

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepCommandOptions& o) {
  auto* sw = app.add_subcommand(
      "sweep",
      "Push-recovery sweep: largest survived push per direction and push time, against "
      "the LIPM capturability bound (docs/sweep.md)");
  sw->add_option("config", o.config, "Sweep settings YAML (default: built-in defaults)");
  sw->add_option("--sim", o.sim, "Simulator: lipm (ideal robot) or mujoco (full robot)")
      ->check(CLI::IsMember(SimulatorName::name_list()));
  sw->add_option("--directions", o.directions, "Push directions (default 8)")
      ->check(CLI::Range(1, 360));
  sw->add_option("--phases", o.phases, "Push times per single-support step (default 6)")
      ->check(CLI::Range(1, 100));
  sw->add_flag("--walking", o.walking, "Walk forward (walking_speed, 0.1 m/s) instead of stepping");
  sw->add_option("--walking-speed", o.walking_speed,
                 "Walk forward at this speed (m/s; sets walking_speed, implies --walking)");
  sw->add_option("--jobs,-j", o.jobs, "Worker threads (default 2)")->check(CLI::Range(1, 256));
  sw->add_option("--out", o.out_dir, "Output directory (cells.csv, summary.json, plots)")
      ->required();
  sw->add_flag("--restart", o.restart, "Discard the cells of an earlier sweep in --out");
  sw->add_flag("--no-plot", o.no_plot, "Do not draw the polar plots");
  sw->add_option("--format", o.format, "Figure format: png, svg or pdf")
      ->check(CLI::IsMember(FigureFormat::name_list()));
  sw->add_flag("-q,--quiet", o.quiet, "Print only the output directory");
  sw->add_option("--robot", o.robot,
                 "With --sim mujoco: a shipped robot (cpwalk robot list) or an import directory: "
                 "its model, derived settings and overrides");
  sw->add_option("--scheduler", o.scheduler,
                 "Run the cells on a Dask distributed scheduler (tcp://HOST:PORT) through "
                 "python3 -m cpwalk.sweep (docs/sweep.md)");
  return sw;
}

namespace {

PushSweepSettings sweep_settings(const SweepCommandOptions& o) {
  PushSweepSettings s = o.config.empty() ? PushSweepSettings{} : load_sweep_settings_file(o.config);
  s.sim = o.sim;
  if (o.directions > 0) s.directions = o.directions;
  if (o.phases > 0) s.phases = o.phases;
  if (o.jobs > 0) s.jobs = o.jobs;
  if (o.walking) s.walking = true;
  if (o.walking_speed) {
    s.walking = true;
    s.walking_speed = *o.walking_speed;
  }
  s.validate();
#ifdef CPWALK_HAVE_MUJOCO
  if (!o.robot.empty() && o.sim != "mujoco")
    fail_field("--robot", o.robot, "used with --sim mujoco");
  if (!o.robot.empty()) s.base = sweep_base_for_robot(s.base, find_robot(o.robot).model);
  if (o.sim == "mujoco") {
    // The full robot's controller uses the model's robot description (robot.yaml next to the
    // model, z_c = 0.56 m for the shipped one), so the bound must too.
    s.base.robot = load_robot_description_file(mujoco::robot_description_path(s.base.mujoco));
  }
#endif
  return s;
}

// One cell's run: the closed loop on the plant `sim` names.
RunFunction run_function(const std::string& sim) {
#ifndef CPWALK_HAVE_MUJOCO
  if (sim == "mujoco") fail_field("--sim", "mujoco", "a simulator built into this cpwalk (lipm)");
#endif
  return [sim](const Scenario& sc) { return ClosedLoop(sc, make_plant(sim, sc)).run(); };
}

void print_done(const SweepCommandOptions& o, const std::vector<CellResult>& all,
                const std::string& mode, int finished, int done, int total, double wall,
                bool interrupted) {
  std::printf("%s: %d cells measured in %.1f s of wall time (%d of %d cells done)\n",
              interrupted ? "interrupted" : "done", finished, wall, done, total);
  double sum = 0, mn = INFINITY;
  int n = 0;
  for (const CellResult& r : all)
    if (r.sim == o.sim && r.mode == mode && std::isfinite(r.ratio)) {
      sum += r.ratio;
      mn = std::min(mn, r.ratio);
      ++n;
    }
  if (n)
    std::printf("%s %s: mean ratio %.3f, min ratio %.3f over %d cells\n", o.sim.c_str(),
                mode.c_str(), sum / n, mn, n);
  std::printf(
      "outputs: %s/cells.csv, %s/summary.json; replay a cell (at its survived impulse):"
      "\n  cpwalk run %s/replay/%s_%s_d000_p0.yaml --sim %s\n",
      o.out_dir.c_str(), o.out_dir.c_str(), o.out_dir.c_str(), o.sim.c_str(), mode.c_str(),
      o.sim.c_str());
  if (interrupted) std::printf("run the same command again to measure the remaining cells\n");
}

int plot_sweep(const SweepCommandOptions& o) {
  const std::string script = sweep_plot_script();
  if (script.empty()) {
    std::cerr << "cpwalk: sweep_plot.py not found\n";
    return 1;
  }
  std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.out_dir + "' --format " + o.format;
  if (o.quiet) cmd += " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "cpwalk: plotting failed (" << cmd << ")\n";
    return 1;
  }
  return 0;
}

// The progress line on stderr after each finished cell.
void print_progress(const PushSweepSettings& s, int done, int total, int finished,
                    std::chrono::steady_clock::time_point t0) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int left = total - done;
  std::fprintf(stderr, "\r\033[Ksweep %s %s: %d/%d cells, %.0f s, about %.0f s left",
               s.sim.str().c_str(), sweep_mode(s).c_str(), done, total, el,
               finished ? el / finished * left : 0.0);
  std::fflush(stderr);
}

// The grid's cells on local threads (settings.jobs), each row streamed into `out`.
int run_local(const SweepCommandOptions& o, const PushSweepSettings& s, SweepOutput& out) {
  const RunFunction run = run_function(o.sim);
  const std::string mode = sweep_mode(s);
  const int total = static_cast<int>(sweep_grid(s).size());
  const int skipped = total - static_cast<int>(out.pending().size());
  const bool progress = !o.quiet && isatty(STDERR_FILENO);
  if (!o.quiet)
    std::printf("sweep %s %s: %d cells (%d x %d), %d done before, %d jobs\n", s.sim.str().c_str(),
                mode.c_str(), total, s.directions, s.phases, skipped, s.jobs);
  std::fflush(stdout);
  g_stop = false;
  std::signal(SIGINT, on_sigint);
  const auto t0 = std::chrono::steady_clock::now();
  int finished = 0;
  SweepCallbacks cb;
  cb.stop = &g_stop;
  cb.skip = [&](const SweepCell& c) { return out.done(c); };
  cb.on_cell = [&](const CellResult& r) {
    out.add(r);
    ++finished;
    if (progress) print_progress(s, skipped + finished, total, finished, t0);
  };
  run_sweep(s, run, cb);
  std::signal(SIGINT, SIG_DFL);
  if (progress) std::fprintf(stderr, "\r\033[K");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.write_summary();
  const bool interrupted = g_stop.load();
  if (!o.quiet)
    print_done(o, out.cells(), mode, finished, skipped + finished, total, wall, interrupted);
  else
    std::printf("%s\n", o.out_dir.c_str());
  std::fflush(stdout);
  if (!o.no_plot && !out.cells().empty() && plot_sweep(o) != 0) return 1;
  return interrupted ? 130 : 0;
}

std::string shell_quote(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// `--scheduler`: the same sweep through the Dask driver, python3 -m cpwalk.sweep, with the
// build tree's package on PYTHONPATH when this cpwalk runs from the build tree.
int run_on_scheduler(const SweepCommandOptions& o) {
  std::string cmd;
#ifdef CPWALK_BUILD_PYTHON_PATH
  if (fs::exists(fs::path(CPWALK_BUILD_PYTHON_PATH) / "cpwalk" / "sweep.py")) {
    const char* old = std::getenv("PYTHONPATH");
    cmd = "PYTHONPATH=" +
          shell_quote(std::string(CPWALK_BUILD_PYTHON_PATH) +
                      (old && *old ? std::string(":") + old : "")) +
          " ";
  }
#endif
  cmd += "/usr/bin/python3 -m cpwalk.sweep --scheduler " + shell_quote(o.scheduler) + " --sim " +
         shell_quote(o.sim) + " --out " + shell_quote(o.out_dir) + " --format " + o.format;
  if (o.directions > 0) cmd += " --directions " + std::to_string(o.directions);
  if (o.phases > 0) cmd += " --phases " + std::to_string(o.phases);
  if (o.walking) cmd += " --walking";
  if (o.walking_speed) cmd += " --walking-speed " + format_number(*o.walking_speed);
  if (o.restart) cmd += " --restart";
  if (o.no_plot) cmd += " --no-plot";
  if (o.quiet) cmd += " --quiet";
  if (!o.config.empty()) cmd += " " + shell_quote(o.config);
  const int rc = std::system(cmd.c_str());
  if (rc == -1 || !WIFEXITED(rc)) return 1;
  return WEXITSTATUS(rc);
}

}  // namespace

int run_sweep_command(const SweepCommandOptions& o) {
  if (!o.scheduler.empty()) return run_on_scheduler(o);
  const PushSweepSettings s = sweep_settings(o);
  SweepOutput out(o.out_dir, s, o.restart);
  return run_local(o, s, out);
}

}  // namespace cpwalk::cli
