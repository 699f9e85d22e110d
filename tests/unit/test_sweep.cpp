// The push-recovery sweep (analysis/): the capturability bound against a hand computation of
// notes §5 and its monotonicity, the bisection on a synthetic threshold, a tiny sweep on the
// ideal robot whose cells replay as claimed, and the settings / CSV files.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../scenario/run_checks.hpp"
#include "cpwalk/analysis/capturability.hpp"
#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/analysis/sweep_output.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {
namespace {

CapturabilityInput example_input() {
  CapturabilityInput in;
  in.omega = 4.0;
  in.cop_reach = 0.05;
  in.first_step_reach = 0.1;
  in.next_step_reach = 0.2;
  in.time_left = 0.3;
  in.step_duration = 0.6;
  in.steps = 2;
  return in;
}

TEST(Capturability, MatchesTheRecursionByHand) {
  CapturabilityInput in = example_input();
  // d_0 = r; d_1 = r + (d_0 − r + ℓ_2) e^{−ωT} (the later step); d_2 = r + (d_1 − r + ℓ_1) e^{−ωt}
  const double d1 = 0.05 + 0.2 * std::exp(-4.0 * 0.6);
  const double d2 = 0.05 + (d1 - 0.05 + 0.1) * std::exp(-4.0 * 0.3);
  EXPECT_NEAR(capturable_offset(in), d2, 1e-15);
  in.steps = 0;
  EXPECT_DOUBLE_EQ(capturable_offset(in), 0.05);
  in.steps = 1;
  EXPECT_NEAR(capturable_offset(in), 0.05 + 0.1 * std::exp(-1.2), 1e-15);
  // Equal reaches, first step a full one, many steps: d_∞ = r + ℓ e/(1 − e), e = e^{−ωT}.
  in.first_step_reach = in.next_step_reach = 0.15;
  in.time_left = in.step_duration;
  in.steps = 60;
  const double e = std::exp(-4.0 * 0.6);
  EXPECT_NEAR(capturable_offset(in), 0.05 + 0.15 * e / (1 - e), 1e-12);
}

TEST(Capturability, MonotoneInTimeLeftAndReach) {
  // More time left before the step lets the CP run away for longer: the capturable offset
  // shrinks (the bound grows as the step end approaches). Bigger reaches give a bigger bound.
  CapturabilityInput in = example_input();
  double prev = INFINITY;
  for (double t = 0.0; t <= 0.64; t += 0.04) {
    in.time_left = t;
    const double d = capturable_offset(in);
    EXPECT_LT(d, prev) << "time_left " << t;
    prev = d;
  }
  in = example_input();
  for (double* field : {&in.cop_reach, &in.first_step_reach, &in.next_step_reach}) {
    const double before = capturable_offset(in);
    *field += 0.01;
    EXPECT_GT(capturable_offset(in), before);
  }
}

TEST(Capturability, RejectsBadInputNamingTheField) {
  CapturabilityInput in = example_input();
  in.time_left = -0.1;
  try {
    capturable_offset(in);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("time_left"), std::string::npos) << e.what();
  }
}

TEST(Capturability, ReachesOfTheSoleAndTheStepBounds) {
  const RobotDescription robot;
  const StepBounds b;
  EXPECT_DOUBLE_EQ(cop_reach(robot.sole_polygon, 0.0, {1, 0}), 0.08);
  EXPECT_DOUBLE_EQ(cop_reach(robot.sole_polygon, 0.0, {0, -1}), 0.036);
  EXPECT_NEAR(cop_reach(robot.sole_polygon, M_PI / 2, {1, 0}), 0.036, 1e-12);  // turned foot
  EXPECT_DOUBLE_EQ(step_reach(b, true, 0.0, {1, 0}), b.max_forward);
  EXPECT_DOUBLE_EQ(step_reach(b, true, 0.0, {-1, 0}), b.max_backward);
  // A left stance foot: the swing (right) foot lands 0.155–0.20 m to the right.
  EXPECT_DOUBLE_EQ(step_reach(b, true, 0.0, {0, -1}), b.max_width);
  EXPECT_DOUBLE_EQ(step_reach(b, true, 0.0, {0, 1}), -b.min_width);
  EXPECT_DOUBLE_EQ(step_reach(b, false, 0.0, {0, 1}), b.max_width);
}

TEST(Capturability, PushBoundByHand) {
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.1, 0.075, 0.0};
  st.stance_left = true;
  st.cp = {0.11, 0.06};
  st.time_left = 0.32;
  const double m = robot.mass, w = robot.omega(), T = s.step_duration;
  auto d3 = [&](double r, double l1, double l2) {
    double d = r + (r - r + l1) * std::exp(-w * T);  // step 3 (same side as step 1)
    d = r + (d - r + l2) * std::exp(-w * T);         // step 2
    return r + (d - r + l1) * std::exp(-w * st.time_left);
  };
  // Forward, instantaneous push.
  PushBound f = push_bound(s, robot, m, st, {1, 0}, 0.0, 3);
  EXPECT_NEAR(f.impulse, m * w * (d3(0.08, 0.15, 0.15) - 0.01), 1e-9);
  EXPECT_NEAR(f.cp_offset, 0.01, 1e-12);
  EXPECT_EQ(f.limiting_axis, 'x');
  // Towards the stance side (left of a left foot): the first step must go right.
  PushBound l = push_bound(s, robot, m, st, {0, 1}, 0.0, 3);
  EXPECT_NEAR(l.impulse, m * w * (d3(0.036, -0.155, 0.2) - (-0.015)), 1e-9);
  // Spread over τ: larger by ωτ/(1 − e^{−ωτ}).
  const double tau = 0.05;
  PushBound fs = push_bound(s, robot, m, st, {1, 0}, tau, 3);
  EXPECT_NEAR(fs.impulse, f.impulse * w * tau / (1 - std::exp(-w * tau)), 1e-9);
  // Oblique: the axes decouple, the smaller of J_x/|u_x| and J_y/|u_y| binds; the projected
  // (support-function) bound along u is never below it.
  const Vec2 u = Vec2(1, 1).normalized();
  PushBound o = push_bound(s, robot, m, st, u, 0.0, 3);
  EXPECT_NEAR(o.impulse, std::min(f.impulse, l.impulse) / u.x(), 1e-9);
  EXPECT_GE(o.projected_impulse, o.impulse - 1e-9);
}

TEST(Bisection, FindsAKnownThresholdWithinTheTolerance) {
  for (double threshold : {0.1, 3.3, 7.77, 40.0}) {
    int calls = 0;
    const BisectionResult b = bisect_threshold(
        [&](double j) {
          ++calls;
          return j <= threshold;
        },
        0.0, 64.0, 0.25);
    EXPECT_FALSE(b.above_max);
    EXPECT_LE(b.survived, threshold);
    EXPECT_GT(b.fell, threshold);
    EXPECT_LE(b.fell - b.survived, 0.25);
    EXPECT_EQ(b.evaluations, calls);
    EXPECT_LE(calls, 10);
  }
  const BisectionResult top = bisect_threshold([](double) { return true; }, 0.0, 10.0, 0.25);
  EXPECT_TRUE(top.above_max);
  EXPECT_EQ(top.survived, 10.0);
  EXPECT_THROW(bisect_threshold([](double) { return true; }, 0.0, 10.0, 0.0), ConfigError);
}

RunLog run_lipm(const Scenario& sc) {
  RunOptions o;
  o.sim = "lipm";
  return run_scenario(sc, o);
}

TEST(PushSweep, TinyLipmSweepGivesSaneCellsThatReplay) {
  PushSweepSettings s;
  s.directions = 2;  // forward and backward
  s.phases = 1;      // the middle of the step
  s.settle_time = 2.0;
  // Fixed step timing, the bound's assumption, on purpose (push recovery's step extension and the
  // step timing adaptation, the default, can beat it: docs/sweep.md, "Above the bound"; the cells
  // with the adaptation against the free-timing bound: NoCellExceedsTheFreeTimingBound).
  s.base.controller.step_extension_max = 0.0;
  s.base.controller.step_timing_adaptation = false;
  std::vector<CellResult> seen;
  SweepCallbacks cb;
  cb.on_cell = [&](const CellResult& r) { seen.push_back(r); };
  const std::vector<CellResult> cells = run_sweep(s, run_lipm, cb);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(seen.size(), 2u);
  for (const CellResult& r : cells) {
    SCOPED_TRACE(r.cell.direction_deg);
    EXPECT_EQ(r.status, CellStatus::kOk);
    EXPECT_EQ(r.mode, "stepping");
    EXPECT_GT(r.survived_impulse, 1.0);
    EXPECT_LT(r.survived_impulse, 40.0);  // 33 kg: 40 N·s is more than 1.2 m/s
    EXPECT_LE(r.fell_impulse - r.survived_impulse, s.tolerance + 1e-12);
    ASSERT_TRUE(std::isfinite(r.ratio));
    EXPECT_GT(r.ratio, 0.0);
    // At fixed timing the ideal robot cannot beat the exact LIPM bound (up to the bisection's
    // resolution).
    EXPECT_LE(r.survived_impulse, r.bound.impulse + s.tolerance);
    EXPECT_NEAR(r.bound.time_left, 0.5 * s.base.controller.step_duration, 1e-9);
    EXPECT_FALSE(run_lipm(cell_scenario(s, r.cell, r.survived_impulse)).fallen);
    EXPECT_TRUE(run_lipm(cell_scenario(s, r.cell, r.survived_impulse + 0.5)).fallen);
  }
}

// The ideal robot with push recovery's step extension (the defaults) beats the fixed-timing
// bound towards the stance side, but never the free-timing bound, nor the bound with the timing
// the controller can use, by more than the bisection's resolution (docs/sweep.md, "Free step
// timing": the headline's claim).
TEST(PushSweep, NoCellExceedsTheFreeTimingBound) {
  PushSweepSettings s;
  s.directions = 4;  // forward, left (swing side), backward, right (the stance side)
  s.phases = 2;
  s.settle_time = 2.0;
  // Every run of every bisection that does not fall keeps the soles apart (issue 17: no footprint
  // overlap in any sweep cell), checked with the tests' own separating-axis test on the log.
  std::atomic<int> runs{0}, overlapping{0};
  const RunFunction checked = [&](const Scenario& sc) {
    RunLog log = run_lipm(sc);
    ++runs;
    if (!log.fallen && testing::overlapping_cycles(log) > 0) ++overlapping;
    return log;
  };
  const std::vector<CellResult> cells = run_sweep(s, checked, {});
  ASSERT_EQ(cells.size(), 8u);
  EXPECT_GT(runs.load(), 8 * 5);
  EXPECT_EQ(overlapping.load(), 0);
  int above_fixed = 0;
  for (const CellResult& r : cells) {
    SCOPED_TRACE(std::to_string(r.cell.direction_deg) + " deg, phase " +
                 std::to_string(r.cell.phase));
    ASSERT_EQ(r.status, CellStatus::kOk);
    EXPECT_LE(r.survived_impulse, r.bound.free_impulse + s.tolerance);
    EXPECT_LE(r.survived_impulse, r.bound.usable_impulse + s.tolerance);
    // The nested windows: usable ⊂ free (both with the swing reach). The fixed-timing bound has
    // no swing reach: below the usable one except where the swing foot cannot reach the step box
    // by the nominal touch-down (the last phase, docs/sweep.md), not in this grid's phases.
    EXPECT_LE(r.bound.impulse, r.bound.usable_impulse + 1e-9);
    EXPECT_LE(r.bound.usable_impulse, r.bound.free_impulse + 1e-9);
    EXPECT_NEAR(r.free_ratio, r.survived_impulse / r.bound.free_impulse, 1e-12);
    if (r.survived_impulse > r.bound.impulse + s.tolerance) ++above_fixed;
  }
  EXPECT_GE(above_fixed, 1);  // the fixed-timing bound would fail this check
}

TEST(PushSweep, StopsWhenAskedAndSkipsDoneCells) {
  PushSweepSettings s;
  s.directions = 4;
  s.phases = 1;
  s.settle_time = 1.0;
  std::atomic<bool> stop{true};
  SweepCallbacks cb;
  cb.stop = &stop;
  EXPECT_TRUE(run_sweep(s, run_lipm, cb).empty());
  SweepCallbacks skip_all;
  skip_all.skip = [](const SweepCell&) { return true; };
  EXPECT_TRUE(run_sweep(s, run_lipm, skip_all).empty());
}

TEST(PushSweep, GridAndCellScenario) {
  PushSweepSettings s;
  const std::vector<SweepCell> grid = sweep_grid(s);
  ASSERT_EQ(grid.size(), 48u);
  const double T = s.base.controller.step_duration;
  for (const SweepCell& c : grid) {
    EXPECT_GT(c.push_time, s.push_step * T);
    EXPECT_LT(c.push_time + c.push_duration, (s.push_step + 1) * T + 1e-9);
  }
  s.walking = true;
  const SweepCell c = sweep_grid(s)[3 * s.phases + 1];  // 135°
  const Scenario sc = cell_scenario(s, c, 5.0);
  ASSERT_EQ(sc.commands.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.commands[0].vx, 0.1);
  ASSERT_EQ(sc.pushes.size(), 1u);
  EXPECT_NEAR(std::hypot(sc.pushes[0].impulse[0], sc.pushes[0].impulse[1]), 5.0, 1e-12);
  EXPECT_LT(sc.pushes[0].impulse[0], 0.0);
  EXPECT_GT(sc.pushes[0].impulse[1], 0.0);
  EXPECT_DOUBLE_EQ(sc.duration, c.duration_s);
}

TEST(PushSweep, SettingsFileErrorsNameTheKey) {
  const PushSweepSettings s = parse_sweep_settings(
      "directions: 4\nphases: 3\nwalking: true\nscenario:\n  controller:\n    weights:\n"
      "      cp_tracking: 2.0\n",
      "sw.yaml");
  EXPECT_EQ(s.directions, 4);
  EXPECT_EQ(s.phases, 3);
  EXPECT_TRUE(s.walking);
  EXPECT_DOUBLE_EQ(s.base.controller.weights.cp_tracking, 2.0);
  auto message = [](const char* text) {
    try {
      parse_sweep_settings(text, "sw.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("phasez: 2\n").find("phasez"), std::string::npos);
  EXPECT_NE(message("phases: 0\n").find("sweep.phases = 0"), std::string::npos);
  EXPECT_NE(message("tolerance: \"x\"\n").find("sweep.tolerance"), std::string::npos);
  EXPECT_NE(message("scenario:\n  duraton: 1\n").find("duraton"), std::string::npos);
  EXPECT_NE(message("push_duration: 0.2\n").find("sweep.push_duration"), std::string::npos);
}

// The sweep's simulator is one of SimulatorNames (set by the caller, not read from the file).
TEST(PushSweep, SimulatorIsOneOfTheBuiltInNames) {
  PushSweepSettings s;
  for (std::string_view name : SimulatorName::names()) {
    s.sim = name;
    EXPECT_NO_THROW(s.validate()) << name;
  }
  s.sim = "gazebo";
  try {
    s.validate();
    ADD_FAILURE() << "sim \"gazebo\" accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.sim"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lipm or mujoco"), std::string::npos) << e.what();
  }
}

TEST(PushSweep, CsvRoundTripAndSummary) {
  CellResult r;
  r.sim = "lipm";
  r.mode = "walking";
  r.cell.direction_index = 3;
  r.cell.phase_index = 2;
  r.cell.direction_deg = 135;
  r.cell.phase = 0.41666;
  r.cell.vx = 0.1;
  r.survived_impulse = 7.25;
  r.fell_impulse = 7.5;
  r.bound.impulse = 9.5;
  r.bound.limiting_axis = 'y';
  r.ratio = 7.25 / 9.5;
  r.bound.usable_impulse = 10.0;
  r.bound.usable_time_left = 0.25;
  r.usable_ratio = 7.25 / 10.0;
  r.bound.free_impulse = 10.5;
  r.bound.free_time_left = 0.3;
  r.free_ratio = 7.25 / 10.5;
  r.runs = 10;
  const std::string path =
      (std::filesystem::temp_directory_path() / "cpwalk_test_cells.csv").string();
  {
    std::ofstream f(path);
    std::string header;
    for (const std::string& c : sweep_csv_columns()) header += (header.empty() ? "" : ",") + c;
    f << header << "\n"
      << sweep_csv_row(r) << "\n"
      << "lipm,walking,1,2";  // a torn last line
  }
  const std::vector<CellResult> back = read_sweep_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].mode, "walking");
  EXPECT_EQ(back[0].cell.direction_index, 3);
  EXPECT_DOUBLE_EQ(back[0].survived_impulse, 7.25);
  EXPECT_NEAR(back[0].ratio, r.ratio, 1e-8);
  EXPECT_EQ(back[0].bound.limiting_axis, 'y');
  EXPECT_DOUBLE_EQ(back[0].bound.free_impulse, 10.5);
  EXPECT_DOUBLE_EQ(back[0].bound.free_time_left, 0.3);
  EXPECT_NEAR(back[0].free_ratio, r.free_ratio, 1e-8);
  EXPECT_DOUBLE_EQ(back[0].bound.usable_impulse, 10.0);
  EXPECT_DOUBLE_EQ(back[0].bound.usable_time_left, 0.25);
  EXPECT_NEAR(back[0].usable_ratio, r.usable_ratio, 1e-8);
  EXPECT_EQ(sweep_csv_row(back[0]), sweep_csv_row(r));
  const std::string js = sweep_summary_json(back);
  EXPECT_NE(js.find("\"lipm\": {"), std::string::npos) << js;
  EXPECT_NE(js.find("\"mean_ratio\": 0.763157895"), std::string::npos) << js;
  EXPECT_NE(js.find("\"min_ratio\""), std::string::npos) << js;
  for (const char* key : {"\"free_mean_ratio\": 0.69047619", "\"usable_mean_ratio\": 0.725",
                          "\"free_cells_above_1\"", "\"usable_mean_ratio_by_phase\": [0.725]",
                          "\"mean_free_bound_impulse\": 10.5", "\"mean_usable_bound_impulse\": 10"})
    EXPECT_NE(js.find(key), std::string::npos) << key << " in " << js;
}

// A result sent between processes (the Dask driver) as a 17-digit row comes back bit-identical,
// and the summary does not depend on the order in which cells finished.
TEST(PushSweep, FullPrecisionRowIsExactAndSummaryIgnoresOrder) {
  CellResult a;
  a.sim = "lipm";
  a.mode = "stepping";
  a.cell.direction_deg = 45;
  a.cell.phase = 1.0 / 3.0;
  a.survived_impulse = 7.25;
  a.bound.impulse = 3.0 * std::acos(-1.0);
  a.ratio = a.survived_impulse / a.bound.impulse;
  a.free_ratio = std::nan("");
  const std::optional<CellResult> back = parse_sweep_csv_row(sweep_csv_row(a, 17));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->ratio, a.ratio);
  EXPECT_EQ(back->cell.phase, a.cell.phase);
  EXPECT_TRUE(std::isnan(back->free_ratio));
  EXPECT_EQ(sweep_csv_row(*back), sweep_csv_row(a));
  EXPECT_FALSE(parse_sweep_csv_row("lipm,stepping,1").has_value());
  std::vector<CellResult> cells;
  for (int i = 0; i < 7; ++i) {
    CellResult r = a;
    r.cell.direction_index = i;
    r.ratio = 0.1 + 0.7 / (i + 1.0) + 1e-9 * i;
    cells.push_back(r);
  }
  const std::string js = sweep_summary_json(cells);
  std::reverse(cells.begin(), cells.end());
  EXPECT_EQ(sweep_summary_json(cells), js);
}

// The output directory: header, rows streamed, replay files, resume (done cells skipped, a torn
// last line measured again), restart.
TEST(PushSweep, OutputDirectoryResumes) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "cpwalk_test_sweep_out";
  std::filesystem::remove_all(dir);
  PushSweepSettings s;
  s.directions = 2;
  s.phases = 1;
  const std::vector<SweepCell> grid = sweep_grid(s);
  {
    SweepOutput out(dir.string(), s, false);
    EXPECT_EQ(out.pending().size(), 2u);
    CellResult r;
    r.cell = grid[0];
    r.sim = "lipm";
    r.mode = "stepping";
    out.add(r);
    out.write_summary();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "replay" / "lipm_stepping_d000_p0.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  std::ofstream(dir / "cells.csv", std::ios::app) << "lipm,stepping,1,0,180";  // torn
  {
    SweepOutput out(dir.string(), s, false);
    ASSERT_EQ(out.pending().size(), 1u);
    EXPECT_EQ(out.pending()[0].direction_index, 1);
    CellResult r;
    r.cell = grid[1];
    r.sim = "lipm";
    r.mode = "stepping";
    out.add(r);
  }
  EXPECT_EQ(read_sweep_csv((dir / "cells.csv").string()).size(), 2u);
  std::ifstream csv(dir / "cells.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 3);  // the torn line was cut, not left between the rows
  EXPECT_EQ(SweepOutput(dir.string(), s, true).pending().size(), 2u);
  std::filesystem::remove_all(dir);
}

// window_velocity on a synthetic log: a constant world velocity seen in a yawed robot frame, a
// log ending early (a fall) or starting too late.
TEST(WalkingCampaign, WindowVelocityInTheRobotFrame) {
  RunLog log;
  log.columns = {"t", "com_x", "com_y", "yaw"};
  const double yaw = 0.5, vx = 0.15, vy = -0.03;  // robot frame
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.04 * k;
    log.data.insert(log.data.end(), {t, t * (std::cos(yaw) * vx - std::sin(yaw) * vy),
                                     t * (std::sin(yaw) * vx + std::cos(yaw) * vy), yaw});
  }
  const WindowVelocity v = window_velocity(log, 6.0, 1.28);
  ASSERT_TRUE(v.ok);
  EXPECT_NEAR(v.velocity.x(), vx, 1e-12);
  EXPECT_NEAR(v.velocity.y(), vy, 1e-12);
  EXPECT_TRUE(window_velocity(log, 8.05, 1.28).ok);  // within two cycles of the last row
  EXPECT_FALSE(window_velocity(log, 8.2, 1.28).ok);  // the log ends before: a fall
  EXPECT_FALSE(window_velocity(log, 1.0, 1.28).ok);  // the window starts before the log
  EXPECT_FALSE(window_velocity(RunLog{}, 6.0, 1.28).ok);
}

// Every shipped sweep file loads, validates and names a non-empty grid.
TEST(WalkingCampaign, ShippedSweepFilesLoad) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(CPWALK_SOURCE_DIR "/scenarios/sweep")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const PushSweepSettings s = load_sweep_settings_file(e.path().string());
    EXPECT_NO_THROW(s.validate()) << e.path();
    EXPECT_FALSE(sweep_grid(s).empty()) << e.path();
  }
  EXPECT_GE(files, 4);
}

// The criterion on real runs of the ideal robot walking at 0.15 m/s: the unpushed run walks at
// its command and not at another; recovery_time 0 means no criterion; bad settings are named.
TEST(WalkingCampaign, CriterionOnTheIdealRobot) {
  PushSweepSettings s =
      load_sweep_settings_file(CPWALK_SOURCE_DIR "/scenarios/sweep/walking_campaign.yaml");
  EXPECT_EQ(sweep_mode(s), "walking_campaign");
  SweepCell cell = sweep_grid(s).front();
  EXPECT_DOUBLE_EQ(cell.vx, 0.15);
  const RunLog log = run_lipm(cell_scenario(s, cell, 0.0));
  EXPECT_TRUE(walks_at_command(s, cell, log));
  SweepCell faster = cell;
  faster.vx = 0.15 + 1.5 * s.speed_tolerance;
  EXPECT_FALSE(walks_at_command(s, faster, log));
  s.recovery_time = 0.0;
  EXPECT_TRUE(walks_at_command(s, faster, log));
  EXPECT_EQ(sweep_mode(s), "walking");
  s.recovery_time = 1.0;  // shorter than a stride
  EXPECT_THROW(
      try { s.validate(); } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("sweep.recovery_time = 1"), std::string::npos);
        throw;
      },
      ConfigError);
  s.recovery_time = 4.0;
  s.speed_tolerance = 0.0;
  EXPECT_THROW(s.validate(), ConfigError);
}

// A small campaign grid whose criterion binds (1.28 s to recover to within 0.01 m/s): every
// cell's survived push passes (no fall, walks at the command), its fell push fails one of the
// two, and no cell passes a larger push than without the criterion.
TEST(WalkingCampaign, SmallGridPassCriterion) {
  PushSweepSettings s =
      load_sweep_settings_file(CPWALK_SOURCE_DIR "/scenarios/sweep/walking_campaign.yaml");
  s.directions = 2;
  s.phases = 1;
  s.recovery_time = 2.0 * s.base.controller.step_duration;
  s.speed_tolerance = 0.01;
  PushSweepSettings no_criterion = s;
  no_criterion.recovery_time = 0.0;
  int binds = 0;
  for (const SweepCell& cell : sweep_grid(s)) {
    SCOPED_TRACE(cell.direction_deg);
    const CellResult r = evaluate_cell(s, cell, run_lipm);
    ASSERT_EQ(r.status, CellStatus::kOk);
    EXPECT_EQ(r.mode, "walking_campaign");
    const RunLog pass = run_lipm(cell_scenario(s, cell, r.survived_impulse));
    EXPECT_FALSE(pass.fallen);
    EXPECT_TRUE(walks_at_command(s, cell, pass));
    const RunLog fail = run_lipm(cell_scenario(s, cell, r.fell_impulse));
    EXPECT_TRUE(fail.fallen || !walks_at_command(s, cell, fail));
    const CellResult plain = evaluate_cell(no_criterion, cell, run_lipm);
    EXPECT_LE(r.survived_impulse, plain.survived_impulse);
    binds += r.survived_impulse < plain.survived_impulse ? 1 : 0;
  }
  EXPECT_GT(binds, 0);
}

}  // namespace
}  // namespace cpwalk
