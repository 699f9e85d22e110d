// Double support with a continuous ZMP transfer (issue 17 §1; docs/formulation.md, eqs. D1–D7) on
// the ideal robot: Table I tracked within 0.01 m/s and 0.01 rad/s, the ZMP moving from foot to
// foot by at most one transfer cycle's share of the step, the swing landing at the start of the
// transfer, and every shipped scenario run with the transfer on.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/scenario_runner.hpp"
#include "run_checks.hpp"
#include "tracking_checks.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

constexpr double kShare = 0.25;  // 4 of the 16 samples of a 0.64 s step

Scenario load(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

Scenario with_transfer(Scenario sc, double share = kShare) {
  sc.controller.double_support_share = share;
  return sc;
}

// The largest change of the applied ZMP from one cycle to the next while walking (after the
// initiation's double-support step), and the largest footstep displacement seen.
struct ZmpJumps {
  double largest = 0.0;  // m
  double step = 0.0;     // m, the largest |f_{s+1} − f_s|
  double t = 0.0;        // s, where the largest jump is
};
ZmpJumps zmp_jumps(const RunLog& log) {
  ZmpJumps z;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    if (value(log, k, "mode") != 1.0 || value(log, k - 1, "mode") != 1.0 ||
        value(log, k, "step") < 2.0)
      continue;
    const Vec2 dp(value(log, k, "zmp_x") - value(log, k - 1, "zmp_x"),
                  value(log, k, "zmp_y") - value(log, k - 1, "zmp_y"));
    if (dp.norm() > z.largest) {
      z.largest = dp.norm();
      z.t = value(log, k, "t");
    }
    z.step =
        std::max(z.step, (foot(log, k, true).position() - foot(log, k, false).position()).norm());
  }
  return z;
}

}  // namespace

TEST(DoubleSupport, TableITrackedAndTheZmpMovesContinuously) {
  const Scenario paper = load("table1");
  const RunLog base = run_scenario(paper);
  const Scenario sc = with_transfer(paper);
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(log.fallback_cycles, 0);
  EXPECT_LE(worst_outside(log, "zmp_ref"), 1e-6);
  EXPECT_EQ(overlapping_cycles(log), 0);
  EXPECT_GE(swing_clearance(log).min, 0.01);
  std::printf("[ ds ] Table I: worst error %.4f\n", expect_segments_tracked(sc, log, 0.01));
  // The transfer spreads the ZMP's move from foot to foot over d = 4 cycles: no cycle moves it by
  // more than a quarter of the largest step plus the CoP's motion within a sole in one cycle
  // (2 cm); the paper's instantaneous switch moves it by a whole step at once.
  const int d = sc.controller.transfer_samples();
  ASSERT_EQ(d, 4);
  const ZmpJumps z = zmp_jumps(log), z0 = zmp_jumps(base);
  std::printf(
      "[ ds ] largest ZMP change a cycle: %.4f m at t = %.2f s (share 0: %.4f m); step %.4f m\n",
      z.largest, z.t, z0.largest, z.step);
  EXPECT_LE(z.largest, z.step / d + 0.02);
  EXPECT_GT(z0.largest, 0.5 * z0.step);
}

// The swing lands at the start of the transfer: the support is double for the last d cycles of
// every walking step, the swing foot does not move then, and the steps keep their duration.
TEST(DoubleSupport, TheSwingLastsTheSingleSupportPart) {
  Scenario sc = with_transfer(load("walk_forward"));
  sc.duration = 8.0;
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  const int n = sc.controller.samples_per_step(), d = sc.controller.transfer_samples();
  int transfer_cycles = 0, steps = 0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    if (value(log, k, "mode") != 1.0 || value(log, k, "step") < 2.0) continue;
    const int sup = static_cast<int>(value(log, k, "support"));
    const int j = static_cast<int>(std::lround(value(log, k, "phase") * n));
    EXPECT_EQ(sup == 2, j >= n - d) << "t = " << value(log, k, "t");
    if (sup == 2) {
      ++transfer_cycles;
      // both feet stand still in the transfer
      if (static_cast<int>(value(log, k - 1, "support")) == 2) {
        EXPECT_EQ(value(log, k, "lfoot_x"), value(log, k - 1, "lfoot_x"));
        EXPECT_EQ(value(log, k, "rfoot_x"), value(log, k - 1, "rfoot_x"));
      }
    }
    if (value(log, k, "step") != value(log, k - 1, "step")) ++steps;
  }
  EXPECT_GT(steps, 8);
  EXPECT_NEAR(transfer_cycles, steps * d, 2 * d);
}

// Every shipped scenario (scenarios/*.yaml) on the ideal robot with the transfer on: not fallen,
// finite, the ZMP reference in the support (the hull in the transfer), no footprint overlap, the
// swing 1 cm off the stance sole; and with the step timing adaptation on as well.
TEST(DoubleSupport, EveryShippedScenarioWithTheTransfer) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(CPWALK_SOURCE_DIR) / "scenarios"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  ASSERT_GE(names.size(), 10u);
  for (bool timing : {false, true}) {
    for (const std::string& name : names) {
      Scenario sc = with_transfer(load(name));
      sc.controller.step_timing_adaptation = timing;
      const RunLog log = run_scenario(sc);
      const std::string what = name + (timing ? " (timing adaptation)" : "");
      EXPECT_FALSE(log.fallen) << what << " fell at " << log.fall_time;
      for (double v : log.data) ASSERT_TRUE(std::isfinite(v)) << what << ": non-finite value";
      EXPECT_LE(worst_outside(log, "zmp_ref"), 1e-6) << what;
      EXPECT_EQ(overlapping_cycles(log), 0) << what;
      EXPECT_GE(swing_clearance(log).min, 0.01) << what;
    }
  }
}

// With the step timing adaptation the transfer keeps its d cycles after the touch-down; Table I
// is still tracked.
TEST(DoubleSupport, TableIWithStepTimingAdaptation) {
  Scenario sc = with_transfer(load("table1"));
  sc.controller.step_timing_adaptation = true;
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  expect_segments_tracked(sc, log, 0.01);
  const int d = sc.controller.transfer_samples();
  int run = 0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    const bool ds = static_cast<int>(value(log, k, "support")) == 2 && value(log, k, "step") >= 2;
    if (ds) ++run;
    if (!ds && run > 0) {
      EXPECT_EQ(run, d) << "a transfer of " << run
                        << " cycles ending at t = " << value(log, k, "t");
      run = 0;
    }
  }
}
