#include "sweep_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <unistd.h>  // isatty

#include "cli_common.hpp"
#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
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

// Identifies a cell across runs of the sweep (resume): same simulator, mode, direction, phase
// and push time.
std::string cell_key(const std::string& sim, const std::string& mode, const SweepCell& c) {
  char b[128];
  std::snprintf(b, sizeof b, "%s|%s|%.4f|%.4f|%.4f|%.4f", sim.c_str(), mode.c_str(),
                c.direction_deg, c.phase, c.push_time, c.vx);
  return b;
}

std::string replay_name(const CellResult& r) {
  char b[128];
  std::snprintf(b, sizeof b, "%s_%s_d%03.0f_p%d.yaml", r.sim.c_str(), r.mode.c_str(),
                r.cell.direction_deg, r.cell.phase_index);
  return b;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepCommandOptions& o) {
  auto* sw = app.add_subcommand(
      "sweep",
      "Push-recovery sweep: largest survived push per direction and push time, against "
      "the LIPM capturability bound (docs/sweep.md)");
  sw->add_option("config", o.config, "Sweep settings YAML (default: built-in defaults)");
  sw->add_option("--sim", o.sim, "Simulator: lipm (ideal robot) or mujoco (full robot)")
      ->check(CLI::IsMember({"lipm", "mujoco"}));
  sw->add_option("--directions", o.directions, "Push directions (default 8)")
      ->check(CLI::Range(1, 360));
  sw->add_option("--phases", o.phases, "Push times per single-support step (default 6)")
      ->check(CLI::Range(1, 100));
  sw->add_flag("--walking", o.walking, "Walk forward (walking_speed, 0.1 m/s) instead of stepping");
  sw->add_option("--jobs,-j", o.jobs, "Worker threads (default 2)")->check(CLI::Range(1, 256));
  sw->add_option("--out", o.out_dir, "Output directory (cells.csv, summary.json, plots)")
      ->required();
  sw->add_flag("--restart", o.restart, "Discard the cells of an earlier sweep in --out");
  sw->add_flag("--no-plot", o.no_plot, "Do not draw the polar plots");
  sw->add_option("--format", o.format, "Figure format: png, svg or pdf")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  sw->add_flag("-q,--quiet", o.quiet, "Print only the output directory");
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
  s.validate();
#ifdef CPWALK_HAVE_MUJOCO
  if (o.sim == "mujoco") {
    // The full robot's controller uses the model's robot description (robot.yaml next to the
    // model, z_c = 0.56 m for the shipped one), so the bound must too.
    const std::string model =
        s.base.mujoco.model.empty() ? mujoco::default_model_path() : s.base.mujoco.model;
    s.base.robot = load_robot_description_file(
        s.base.mujoco.robot.empty() ? (fs::path(model).parent_path() / "robot.yaml").string()
                                    : s.base.mujoco.robot);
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

// The cells of an earlier sweep in the output directory, and a fresh cells.csv header.
std::vector<CellResult> open_output(const SweepCommandOptions& o, const PushSweepSettings& s,
                                    const std::string& mode) {
  const fs::path dir(o.out_dir);
  fs::create_directories(dir / "replay");
  const fs::path csv = dir / "cells.csv";
  if (o.restart) fs::remove(csv);
  std::vector<CellResult> all = read_sweep_csv(csv.string());
  if (!fs::exists(csv)) {
    std::ofstream h(csv);
    std::string header;
    for (const std::string& c : sweep_csv_columns()) header += (header.empty() ? "" : ",") + c;
    h << header << "\n";
    if (!h) throw std::runtime_error("cannot write " + csv.string());
  }
  save_yaml_file((dir / ("base_scenario_" + o.sim + "_" + mode + ".yaml")).string(), s.base);
  return all;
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

}  // namespace

int run_sweep_command(const SweepCommandOptions& o) {
  const PushSweepSettings s = sweep_settings(o);
  const RunFunction run = run_function(o.sim);
  const std::string mode = s.walking ? "walking" : "stepping";
  std::vector<CellResult> all = open_output(o, s, mode);
  std::set<std::string> done;
  for (const CellResult& r : all) done.insert(cell_key(r.sim, r.mode, r.cell));
  const std::vector<SweepCell> grid = sweep_grid(s);
  int skipped = 0;
  for (const SweepCell& c : grid) skipped += done.count(cell_key(s.sim, mode, c)) ? 1 : 0;
  const int total = static_cast<int>(grid.size());
  const bool progress = !o.quiet && isatty(STDERR_FILENO);
  if (!o.quiet)
    std::printf("sweep %s %s: %d cells (%d x %d), %d done before, %d jobs\n", s.sim.c_str(),
                mode.c_str(), total, s.directions, s.phases, skipped, s.jobs);
  std::fflush(stdout);

  g_stop = false;
  std::signal(SIGINT, on_sigint);
  const fs::path dir(o.out_dir);
  std::ofstream out(dir / "cells.csv", std::ios::app);
  const auto t0 = std::chrono::steady_clock::now();
  int finished = 0;
  SweepCallbacks cb;
  cb.stop = &g_stop;
  cb.skip = [&](const SweepCell& c) { return done.count(cell_key(s.sim, mode, c)) > 0; };
  cb.on_cell = [&](const CellResult& r) {
    out << sweep_csv_row(r) << "\n" << std::flush;  // a completed cell survives an interrupt
    all.push_back(r);
    ++finished;
    save_yaml_file((dir / "replay" / replay_name(r)).string(),
                   cell_scenario(s, r.cell, r.survived_impulse));
    if (!progress) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int left = total - skipped - finished;
    std::fprintf(stderr, "\r\033[Ksweep %s %s: %d/%d cells, %.0f s, about %.0f s left",
                 s.sim.c_str(), mode.c_str(), skipped + finished, total, el,
                 finished ? el / finished * left : 0.0);
    std::fflush(stderr);
  };
  run_sweep(s, run, cb);
  std::signal(SIGINT, SIG_DFL);
  out.close();
  if (progress) std::fprintf(stderr, "\r\033[K");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  {
    std::ofstream js(dir / "summary.json");
    js << sweep_summary_json(all);
    if (!js) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
  }
  const bool interrupted = g_stop.load();
  if (!o.quiet)
    print_done(o, all, mode, finished, skipped + finished, total, wall, interrupted);
  else
    std::printf("%s\n", o.out_dir.c_str());
  std::fflush(stdout);
  if (!o.no_plot && !all.empty() && plot_sweep(o) != 0) return 1;
  return interrupted ? 130 : 0;
}

}  // namespace cpwalk::cli
