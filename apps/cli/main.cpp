// cpwalk — the command-line tool: run scenarios, benchmark the controller, plot runs.
// Exit codes: 0 success (a fall is a result, not an error), 1 runtime failure, 2 bad input.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>  // isatty

#include "bench_worst.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/run_output.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/qp/qp_io.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"
#include "cpwalk/sim/scenario_runner.hpp"
#include "sweep_command.hpp"
#ifdef CPWALK_HAVE_SERVE
#include "serve_command.hpp"
#endif
#ifdef CPWALK_HAVE_MUJOCO
#include "cpwalk/mujoco/mujoco_runner.hpp"
#endif

namespace fs = std::filesystem;
using namespace cpwalk;

namespace {

std::string plot_script() { return find_data_file("python/cpwalk/plot.py"); }

int run_plot(const std::string& dir, const std::string& format, bool quiet) {
  const std::string script = plot_script();
  if (script.empty()) {
    std::cerr << "cpwalk: python/cpwalk/plot.py not found in the data directories:";
    for (const std::string& d : data_search_path()) std::cerr << " " << d;
    std::cerr << " (set CPWALK_DATA_DIR)\n";
    return 1;
  }
  std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "' --format " + format;
  if (quiet) cmd += " > /dev/null";
  std::fflush(stdout);  // our lines first, then the plot script's
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "cpwalk: plotting failed (" << cmd << ")\n";
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
  }
  return 0;
}

struct Stats {
  double median, p99, max;
};
Stats stats(const std::vector<double>& v) {
  return {percentile(v, 0.5), percentile(v, 0.99),
          v.empty() ? 0 : *std::max_element(v.begin(), v.end())};
}

// The Table I closed loop; for each cycle, also solves the cycle's two QPs with the reference
// path (the same solver, cold, on the plain dense problem: it factors H itself, no warm start).
struct BenchResult {
  std::vector<double> cycle, reference, qp_structured, qp_reference;
  bool fallen = false;
};

BenchResult bench_loop(const Scenario& sc, bool with_reference) {
  BenchResult br;
  WalkingController ctrl(sc.controller, sc.robot);
  LipmSimulator sim(sc.robot, sc.lipm);
  qp::QpSettings cold = sc.controller.qp;
  cold.warm_start = false;
  qp::DenseQpSolver ref_t(
      ctrl.translation_mpc().last_qp_result().x.size() > 0
          ? static_cast<int>(ctrl.translation_mpc().last_qp_result().x.size())
          : 2 * sc.controller.horizon_samples() + 2 * sc.controller.steps_in_horizon,
      ctrl.translation_mpc().max_rows(), cold);
  qp::DenseQpSolver ref_o(sc.controller.horizon_samples() + sc.controller.steps_in_horizon - 1,
                          std::max(1, sc.controller.steps_in_horizon - 2), cold);
  const double T = sc.controller.sampling_time;
  const long cycles = static_cast<long>(sc.duration / T);
  using Clock = std::chrono::steady_clock;
  for (long k = 0; k < cycles; ++k) {
    ControllerInput in = sim.measure();
    in.time = k * T;
    const CommandSegment c = sc.command_at(in.time);
    in.command = VelocityCommand{c.vx, c.vy, c.wz};
    const ControllerOutput& out = ctrl.step(in);
    br.cycle.push_back(out.total_us);
    if (with_reference && ctrl.solved_qps_last_cycle()) {
      const double structured_qp = 1e6 * (ctrl.translation_mpc().last_qp_result().solve_time +
                                          ctrl.orientation_mpc().last_qp_result().solve_time);
      const auto t0 = Clock::now();
      ref_o.solve(ctrl.orientation_mpc().last_problem());
      ref_t.solve(ctrl.translation_mpc().last_problem());
      const double ref_qp = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      br.qp_structured.push_back(structured_qp);
      br.qp_reference.push_back(ref_qp);
      br.reference.push_back(out.total_us - structured_qp + ref_qp);
    }
    sim.advance(out, T);
    if (sim.state().fallen) {
      br.fallen = true;
      break;
    }
  }
  return br;
}

std::string json_stats(const Stats& s) {
  char b[160];
  std::snprintf(b, sizeof b, "{\"median\": %.3f, \"p99\": %.3f, \"max\": %.3f}", s.median, s.p99,
                s.max);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cpwalk: capture-point MPC walking controller (run, sweep, bench, plot)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cpwalk 0.1.0");

  // --- run ---
  auto* run = app.add_subcommand("run", "Run a scenario file in closed loop");
  std::string scenario_path, out_dir, sim_name = "lipm", dump_dir, format = "png";
  bool no_plot = false, quiet = false;
  run->add_option("scenario", scenario_path, "Scenario YAML file (see docs/scenarios.md)")
      ->required();
  run->add_option("--out", out_dir, "Output directory (default: out/<scenario name>)");
  std::string video_path, model_path;
  run->add_option("--sim", sim_name, "Simulator: lipm (ideal robot) or mujoco (full robot)")
      ->check(CLI::IsMember({"lipm", "mujoco"}));
  run->add_option("--video", video_path, "With --sim mujoco: render an MP4 (and a contact sheet)");
  run->add_option("--model", model_path, "With --sim mujoco: MJCF model (default: icub_like)");
  double camera_distance = 0.0, camera_azimuth = 0.0, camera_elevation = 0.0;
  auto* cam_d = run->add_option("--camera-distance", camera_distance,
                                "With --video: camera distance in m (default 2.5)")
                    ->check(CLI::Range(0.3, 50.0));
  auto* cam_a = run->add_option("--camera-azimuth", camera_azimuth,
                                "With --video: camera azimuth in deg (default 90, a side view)")
                    ->check(CLI::Range(-360.0, 360.0));
  auto* cam_e = run->add_option("--camera-elevation", camera_elevation,
                                "With --video: camera elevation in deg (default -20)")
                    ->check(CLI::Range(-89.0, 89.0));
  run->add_option(
      "--dump-qp", dump_dir,
      "Write every QP solved to DIR/orientation.qp and DIR/translation.qp (docs/qp.md)");
  run->add_flag("--no-plot", no_plot, "Do not draw the figures");
  run->add_option("--format", format, "Figure format: png, svg or pdf")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  run->add_flag("-q,--quiet", quiet, "Print only the output directory");

  // --- bench ---
  auto* bench = app.add_subcommand("bench", "Time the controller cycle on the Table I loop");
  bool bench_json = false, bench_sweep = false;
  std::string bench_scenario;
  bench->add_flag("--json", bench_json, "Print a JSON object");
  bench->add_flag("--horizons", bench_sweep, "Also time horizons of 3 to 8 steps");
  bench->add_option("--scenario", bench_scenario,
                    "Scenario to loop (default: the paper's Table I)");
  bool bench_worst = false;
  long worst_cycles = 100000;
  std::uint64_t worst_seed = 12345;
  double worst_budget = 1000.0;
  int worst_max_iterations = 0;
  int worst_repeats = 1;
  bench->add_flag("--worst", bench_worst,
                  "Worst case instead: a long stress loop of varied walking with pushes "
                  "(p99.9 and max cycle time)");
  bench->add_option("--cycles", worst_cycles, "With --worst: control cycles (default 100000)")
      ->check(CLI::Range(1L, 100000000L));
  bench->add_option("--seed", worst_seed, "With --worst: random seed (default 12345)");
  bench
      ->add_option("--budget-us", worst_budget,
                   "With --worst: cycle-time budget in us (default 1000: a 1 kHz loop)")
      ->check(CLI::Range(1.0, 1e7));
  bench
      ->add_option("--qp-max-iterations", worst_max_iterations,
                   "With --worst: QP iteration cap (default: the settings' 500)")
      ->check(CLI::Range(1, 100000));
  bench
      ->add_option("--repeat", worst_repeats,
                   "With --worst: run the loop N times, each cycle's time the shortest of the N "
                   "(filters preemption on a shared machine; default 1)")
      ->check(CLI::Range(1, 100));

  // --- plot ---
  auto* plot = app.add_subcommand("plot", "Draw the standard figures of a run directory");
  std::string plot_dir;
  plot->add_option("dir", plot_dir, "Run directory (log.csv, summary.json)")->required();
  plot->add_option("--format", format, "png, svg or pdf")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));

  // --- check ---
  auto* check = app.add_subcommand("check", "Validate a scenario file and print it with defaults");
  std::string check_path;
  check->add_option("scenario", check_path, "Scenario YAML file")->required();

  // --- sweep ---
  cli::SweepCommandOptions sweep_options;
  auto* sweep = cli::add_sweep_command(app, sweep_options);
#ifdef CPWALK_HAVE_SERVE
  cli::ServeCommandOptions serve_options;
  const auto [serve, view] = cli::add_serve_commands(app, serve_options);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    if (*run) {
      Scenario sc = load_scenario_file(scenario_path);
      if (out_dir.empty()) out_dir = "out/" + sc.name;
      RunOptions opt;
      opt.sim = sim_name;
      std::ofstream dump_orientation, dump_translation;
      if (!dump_dir.empty()) {
        // One file per QP kind, one record per control cycle in which both QPs were solved
        // (format: docs/qp.md; tests/oracle/check_cvxopt.py re-solves them).
        fs::create_directories(dump_dir);
        dump_orientation.open(dump_dir + "/orientation.qp");
        dump_translation.open(dump_dir + "/translation.qp");
        if (!dump_orientation || !dump_translation)
          throw std::runtime_error("cannot write QP dumps in " + dump_dir);
      }
      // Progress on the terminal only (a line rewritten in place, about twice per second of wall
      // time); nothing when stderr is not a terminal (CI logs, pipes) or with --quiet.
      const bool progress = !quiet && isatty(STDERR_FILENO);
      auto last_progress = std::chrono::steady_clock::now();
      opt.after_cycle = [&](long, double t, const WalkingController& c) {
        if (dump_orientation.is_open() && c.solved_qps_last_cycle()) {
          qp::write_problem(dump_orientation, c.orientation_mpc().last_problem(),
                            c.orientation_mpc().last_qp_result());
          qp::write_problem(dump_translation, c.translation_mpc().last_problem(),
                            c.translation_mpc().last_qp_result());
        }
        if (!progress) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_progress < std::chrono::milliseconds(500)) return;
        last_progress = now;
        std::fprintf(stderr, "\r%s (%s): %5.1f / %.1f s simulated", sc.name.c_str(),
                     sim_name.c_str(), t, sc.duration);
        std::fflush(stderr);
      };
      if (sim_name != "mujoco" && (!video_path.empty() || !model_path.empty()))
        fail_field("--video/--model", video_path + model_path, "used with --sim mujoco only");
      RunLog log;
      if (sim_name == "mujoco") {
#ifdef CPWALK_HAVE_MUJOCO
        mujoco::MujocoRunOptions mo;
        mo.video_path = video_path;
        if (video_path.empty() && (*cam_d || *cam_a || *cam_e))
          fail_field("--camera-*", "", "used with --video only");
        if (*cam_d) mo.video.distance = camera_distance;
        if (*cam_a) mo.video.azimuth = camera_azimuth;
        if (*cam_e) mo.video.elevation = camera_elevation;
        if (!video_path.empty() && fs::path(video_path).has_parent_path())
          fs::create_directories(fs::path(video_path).parent_path());
        if (!model_path.empty()) sc.mujoco.model = model_path;
        log = mujoco::run_scenario_mujoco(sc, mo, opt);
#else
        fail_field("--sim", "mujoco", "a simulator built into this cpwalk (lipm)");
#endif
      } else {
        log = run_scenario(sc, opt);
      }
      if (progress) std::fprintf(stderr, "\r\033[K");  // clear the progress line
      write_run(log, out_dir);
      if (!quiet) {
        std::printf("scenario %s (%s): %.2f s simulated, %s, %d steps\n", log.scenario.c_str(),
                    log.sim.c_str(), log.duration_s, log.fallen ? "FELL" : "no fall", log.steps);
        std::printf("cycle: median %.1f us, p99 %.1f us, max %.1f us; real-time factor %.0fx\n",
                    log.cycle_us_median, log.cycle_us_p99, log.cycle_us_max, log.real_time_factor);
        if (log.fallback_cycles || log.invalid_cycles)
          std::printf("fallback cycles: %d, invalid-input cycles: %d\n", log.fallback_cycles,
                      log.invalid_cycles);
        std::printf("outputs: %s/log.csv, %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
        if (!video_path.empty()) std::printf("video: %s\n", video_path.c_str());
      } else {
        std::printf("%s\n", out_dir.c_str());
      }
      if (!no_plot) {
        const int rc = run_plot(out_dir, format, quiet);
        if (rc != 0) return 1;
      }
      return 0;
    }
    if (*sweep) return cli::run_sweep_command(sweep_options);
#ifdef CPWALK_HAVE_SERVE
    if (*serve || *view) return cli::run_serve_command(serve_options, view->parsed());
#endif
    if (*plot) return run_plot(plot_dir, format, false) == 0 ? 0 : 2;
    if (*check) {
      const Scenario sc = load_scenario_file(check_path);
      std::cout << to_yaml(sc);
      return 0;
    }
    if (*bench && bench_worst) {
      if (bench_sweep || !bench_scenario.empty())
        fail_field("--worst", "", "not combined with --horizons or --scenario");
      return cli::run_bench_worst(worst_cycles, worst_seed, worst_budget, worst_max_iterations,
                                  bench_json, worst_repeats);
    }
    if (*bench) {
      Scenario sc;
      if (!bench_scenario.empty()) {
        sc = load_scenario_file(bench_scenario);
      } else {
        sc = parse_scenario(
            "name: table1\nduration: 20\ncommands:\n"
            "  - {t: 0, vx: 0.06, vy: 0.03, wz: 0}\n  - {t: 6, vx: 0, vy: 0, wz: -0.1}\n"
            "  - {t: 14, vx: 0.05, vy: 0, wz: -0.05}\n",
            "table1 (built in)");
      }
      const BenchResult br = bench_loop(sc, true);
      const Stats c = stats(br.cycle), r = stats(br.reference);
      const Stats qs = stats(br.qp_structured), qr = stats(br.qp_reference);
      const double ratio = c.median > 0 ? r.median / c.median : 0;
      struct SweepRow {
        int steps;
        Stats cycle;
        bool fallen;
      };
      std::vector<SweepRow> sweep;
      if (bench_sweep) {
        for (int m = 3; m <= 8; ++m) {
          Scenario s2 = sc;
          s2.controller.steps_in_horizon = m;
          const BenchResult b = bench_loop(s2, false);
          sweep.push_back({m, stats(b.cycle), b.fallen});
        }
      }
      if (bench_json) {
        std::printf("{\"scenario\": \"%s\", \"cycles\": %zu, \"fallen\": %s,\n", sc.name.c_str(),
                    br.cycle.size(), br.fallen ? "true" : "false");
        std::printf(" \"cycle_us\": %s,\n \"reference_cycle_us\": %s,\n \"ratio\": %.3f,\n",
                    json_stats(c).c_str(), json_stats(r).c_str(), ratio);
        std::printf(" \"qp_us\": %s,\n \"reference_qp_us\": %s", json_stats(qs).c_str(),
                    json_stats(qr).c_str());
        if (!sweep.empty()) {
          std::printf(",\n \"horizons\": [");
          for (std::size_t i = 0; i < sweep.size(); ++i)
            std::printf("%s{\"steps\": %d, \"cycle_us\": %s, \"fallen\": %s}", i ? ", " : "",
                        sweep[i].steps, json_stats(sweep[i].cycle).c_str(),
                        sweep[i].fallen ? "true" : "false");
          std::printf("]");
        }
        std::printf("\n}\n");
      } else {
        std::printf("Table I closed loop, %zu cycles (%s)\n", br.cycle.size(),
                    br.fallen ? "FELL" : "no fall");
        std::printf("%-34s %10s %10s %10s\n", "", "median us", "p99 us", "max us");
        std::printf("%-34s %10.1f %10.1f %10.1f\n", "controller cycle (both QPs)", c.median, c.p99,
                    c.max);
        std::printf("%-34s %10.1f %10.1f %10.1f\n", "  of which QP solves", qs.median, qs.p99,
                    qs.max);
        std::printf("%-34s %10.1f %10.1f %10.1f\n", "reference cycle (cold, plain dense)", r.median,
                    r.p99, r.max);
        std::printf("%-34s %10.1f %10.1f %10.1f\n", "  of which QP solves", qr.median, qr.p99,
                    qr.max);
        std::printf("ratio reference/controller (median): %.2f\n", ratio);
        for (const SweepRow& r : sweep)
          std::printf("horizon %d steps (%3d samples): median %8.1f  p99 %8.1f  max %8.1f us%s\n",
                      r.steps, r.steps * sc.controller.samples_per_step(), r.cycle.median,
                      r.cycle.p99, r.cycle.max, r.fallen ? "  (FELL)" : "");
      }
      return 0;
    }
  } catch (const ConfigError& e) {
    std::cerr << "cpwalk: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cpwalk: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
