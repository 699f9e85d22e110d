#include "run_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>  // isatty

#include "cli_common.hpp"
#include "cpwalk/analysis/robot_scaling.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/run_output.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/qp/qp_io.hpp"
#include "cpwalk/sim/closed_loop.hpp"

namespace fs = std::filesystem;

namespace cpwalk::cli {

CLI::App* add_run_command(CLI::App& app, RunCommandOptions& o) {
  auto* run = app.add_subcommand("run", "Run a scenario file in closed loop");
  run->add_option("scenario", o.scenario_path, "Scenario YAML file (see docs/scenarios.md)")
      ->required();
  run->add_option("--out", o.out_dir, "Output directory (default: out/<scenario name>)");
  run->add_option("--sim", o.sim, "Simulator: lipm (ideal robot) or mujoco (full robot)")
      ->check(CLI::IsMember(SimulatorName::name_list()));
  run->add_option("--video", o.video_path,
                  "With --sim mujoco: render an MP4 (and a contact sheet)");
  run->add_option("--model", o.model_path, "With --sim mujoco: MJCF model (default: icub_like)");
  run->add_option("--robot", o.robot,
                  "With --sim mujoco: a shipped robot (cpwalk robot list) or an import directory: "
                  "its model, derived settings and overrides, speeds and pushes scaled to it");
  o.cam_d = run->add_option("--camera-distance", o.camera_distance,
                            "With --video: camera distance in m (default 2.5)")
                ->check(CLI::Range(0.3, 50.0));
  o.cam_a = run->add_option("--camera-azimuth", o.camera_azimuth,
                            "With --video: camera azimuth in deg (default 90, a side view)")
                ->check(CLI::Range(-360.0, 360.0));
  o.cam_e = run->add_option("--camera-elevation", o.camera_elevation,
                            "With --video: camera elevation in deg (default -20)")
                ->check(CLI::Range(-89.0, 89.0));
  run->add_option(
      "--dump-qp", o.dump_dir,
      "Write every QP solved to DIR/orientation.qp and DIR/translation.qp (docs/qp.md)");
  run->add_flag("--no-plot", o.no_plot, "Do not draw the figures");
  run->add_option("--format", o.format, "Figure format: png, svg or pdf")
      ->check(CLI::IsMember(FigureFormat::name_list()));
  run->add_flag("-q,--quiet", o.quiet, "Print only the output directory");
  return run;
}

namespace {

// The per-cycle hook: QP dumps (one file per QP kind, one record per cycle in which both QPs
// were solved; docs/qp.md) and a progress line on a terminal (about twice per second of wall
// time; nothing when stderr is not a terminal, or with --quiet).
struct CycleReporter {
  std::ofstream orientation, translation;
  bool progress = false;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  std::string label;
  double duration = 0.0;

  void open_dumps(const std::string& dir) {
    fs::create_directories(dir);
    orientation.open(dir + "/orientation.qp");
    translation.open(dir + "/translation.qp");
    if (!orientation || !translation) throw std::runtime_error("cannot write QP dumps in " + dir);
  }
  void operator()(long, double t, const WalkingController& c) {
    if (orientation.is_open() && c.solved_qps_last_cycle()) {
      qp::write_problem(orientation, c.orientation_mpc().last_problem(),
                        c.orientation_mpc().last_qp_result());
      qp::write_problem(translation, c.translation_mpc().last_problem(),
                        c.translation_mpc().last_qp_result());
    }
    if (!progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(500)) return;
    last = now;
    std::fprintf(stderr, "\r%s: %5.1f / %.1f s simulated", label.c_str(), t, duration);
    std::fflush(stderr);
  }
};

void print_result(const RunLog& log, const RunCommandOptions& o) {
  if (o.quiet) {
    std::printf("%s\n", o.out_dir.c_str());
    return;
  }
  std::printf("scenario %s (%s): %.2f s simulated, %s, %d steps\n", log.scenario.c_str(),
              log.sim.c_str(), log.duration_s, log.fallen ? "FELL" : "no fall", log.steps);
  std::printf("cycle: median %.1f us, p99 %.1f us, max %.1f us; real-time factor %.0fx\n",
              log.cycle_us.median, log.cycle_us.p99, log.cycle_us.max, log.real_time_factor);
  if (log.fallback_cycles || log.invalid_cycles)
    std::printf("fallback cycles: %d, invalid-input cycles: %d\n", log.fallback_cycles,
                log.invalid_cycles);
  std::printf("outputs: %s/log.csv, %s/summary.json\n", o.out_dir.c_str(), o.out_dir.c_str());
  if (!o.video_path.empty()) std::printf("video: %s\n", o.video_path.c_str());
}

}  // namespace

int run_run_command(RunCommandOptions o) {
  Scenario sc = load_scenario_file(o.scenario_path);
  if (o.out_dir.empty()) o.out_dir = "out/" + sc.name;
  if (o.sim != "mujoco" && (!o.video_path.empty() || !o.model_path.empty()))
    fail_field("--video/--model", o.video_path + o.model_path, "used with --sim mujoco only");
  if (!o.model_path.empty()) sc.mujoco.model = o.model_path;
  if (!o.robot.empty()) {
    if (o.sim != "mujoco" || !o.model_path.empty())
      fail_field("--robot", o.robot, "used with --sim mujoco and without --model");
    sc = scenario_for_robot(sc, find_robot(o.robot).model);
  }
  auto reporter = std::make_shared<CycleReporter>();
  if (!o.dump_dir.empty()) reporter->open_dumps(o.dump_dir);
  reporter->progress = !o.quiet && isatty(STDERR_FILENO);
  reporter->label = sc.name + " (" + o.sim + ")";
  reporter->duration = sc.duration;
  PlantOptions po;
  po.video_path = o.video_path;
  if (*o.cam_d) po.camera_distance = o.camera_distance;
  if (*o.cam_a) po.camera_azimuth = o.camera_azimuth;
  if (*o.cam_e) po.camera_elevation = o.camera_elevation;
  ClosedLoop loop(sc, make_plant(o.sim, sc, po));
  // The dump holds each cycle's plan QPs: the timing search solves its best candidate again.
  if (!o.dump_dir.empty()) loop.controller().set_search_resolves_best(true);
  loop.set_cycle_hook(
      [reporter](long k, double t, const WalkingController& c) { (*reporter)(k, t, c); });
  const RunLog log = loop.run();
  if (reporter->progress) std::fprintf(stderr, "\r\033[K");  // clear the progress line
  write_run(log, o.out_dir);
  print_result(log, o);
  if (!o.no_plot && run_plot(o.out_dir, o.format, o.quiet) != 0) return 1;
  return 0;
}

}  // namespace cpwalk::cli
