// Touch-down off the cycle grid and sub-cycle re-planning after a push (issue 17 §2;
// docs/formulation.md, "Step timing off the cycle grid"): the continuous refinement of the
// timing search (eq. T5), the ideal robot's touch-down at the exact instant of a shortened
// cycle, a late forward push at 0.9 of the free-timing bound survived with both, and the
// unpushed runs unchanged by them.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {
namespace {

RunLog run_lipm(const Scenario& sc) {
  RunOptions o;
  o.sim = "lipm";
  return run_scenario(sc, o);
}

void enable_off_grid(Scenario& sc) {
  sc.controller.continuous_touchdown = true;
  sc.controller.push_check_interval = 0.01;
}

void on_the_grid(Scenario& sc) {
  sc.controller.continuous_touchdown = false;
  sc.controller.push_check_interval = 0.0;
}

TEST(TouchdownOffGrid, OffsetIsTheVertexOfTheParabolaThroughTheNeighbours) {
  for (const double x : {-0.5, -0.37, -0.1, 0.0, 0.08, 0.25, 0.5}) {
    const auto J = [&](double r) { return 3.0 * (r - x) * (r - x) + 7.0; };
    EXPECT_NEAR(touchdown_offset(J(-1), J(0), J(1)), x, 1e-12) << x;
  }
  // The best candidate is not the cheapest, a neighbour is outside the window, or the costs are
  // flat: no offset (the grid's answer).
  EXPECT_EQ(touchdown_offset(1.0, 2.0, 3.0), 0.0);
  EXPECT_EQ(touchdown_offset(kInf, 1.0, 2.0), 0.0);
  EXPECT_EQ(touchdown_offset(2.0, 1.0, kInf), 0.0);
  EXPECT_EQ(touchdown_offset(1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(touchdown_offset(std::nan(""), 1.0, 2.0), 0.0);
}

TEST(TouchdownOffGrid, SettingsRejectABadCheckInterval) {
  WalkingControllerSettings s;
  s.push_check_interval = -0.01;
  try {
    s.validate();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("push_check_interval"), std::string::npos) << e.what();
  }
  s.push_check_interval = std::nan("");
  EXPECT_THROW(s.validate(), ConfigError);
  s.push_check_interval = 0.005;
  EXPECT_NO_THROW(s.validate());
  s.sampling_time = 0.02;  // a check interval of a cycle or more: no check inside a cycle
  s.push_check_interval = 0.04;
  EXPECT_NO_THROW(s.validate());
}

// A single-support cycle on the right foot whose swing (left) foot lands at its end.
ControllerOutput landing_cycle(const LipmSimulator& sim) {
  ControllerOutput o;
  o.support = Support::kRight;
  o.zmp_ref = sim.state().right_foot.position() + Vec2(0.03, 0.01);
  o.touchdown_at_cycle_end = true;
  o.landing = Pose2{0.12, 0.09, 0.05};
  o.yaw_ref = 0.02;
  return o;
}

TEST(TouchdownOffGrid, IdealPlantLandsAtTheExactInstantOfAShortCycle) {
  const RobotDescription robot;
  for (const double period : {0.0273, 0.0091, 0.04}) {
    SCOPED_TRACE(period);
    LipmSimulator sim(robot, LipmSimSettings{});
    const ControllerOutput out = landing_cycle(sim);
    const Vec2 c0 = sim.state().com, xi0 = sim.state().cp, p = out.zmp_ref;
    sim.begin_cycle(out, period);
    EXPECT_NEAR(sim.advance_within(1.0), period, 1e-15);  // at most the rest of the cycle
    ASSERT_TRUE(sim.cycle_complete());
    sim.end_cycle(out, true);
    // The foot is down at t0 + period, where the LIPM under the cycle's ZMP has taken the state
    // (eq. 1, exact), whatever the period.
    EXPECT_NEAR(sim.state().time, period, 1e-15);
    EXPECT_EQ(sim.state().left_foot.x, out.landing.x);
    EXPECT_EQ(sim.state().left_foot.y, out.landing.y);
    EXPECT_EQ(sim.state().left_foot.yaw, out.landing.yaw);
    for (int h = 0; h < 2; ++h) {
      const Vec2 x = lipm_propagate(robot.omega(), Vec2(c0(h), xi0(h)), p(h), period);
      EXPECT_NEAR(sim.state().com(h), x(0), 1e-12);
      EXPECT_NEAR(sim.state().cp(h), x(1), 1e-12);
    }
    // The measurement of the next cycle is the state at that instant.
    const ControllerInput in = sim.measure();
    EXPECT_NEAR(in.com.x(), sim.state().com.x(), 1e-15);
  }
}

TEST(TouchdownOffGrid, ACycleEndedPartWayPutsNoFootDown) {
  const RobotDescription robot;
  LipmSimulator sim(robot, LipmSimSettings{});
  const ControllerOutput out = landing_cycle(sim);
  const Pose2 left = sim.state().left_foot;
  sim.begin_cycle(out, 0.04);
  EXPECT_NEAR(sim.advance_within(0.01), 0.01, 1e-15);
  EXPECT_FALSE(sim.cycle_complete());
  const ControllerInput probe = sim.true_input();
  EXPECT_NEAR(probe.time, 0.01, 1e-15);
  sim.end_cycle(out, false);
  EXPECT_NEAR(sim.state().time, 0.01, 1e-15);
  EXPECT_EQ(sim.state().left_foot.x, left.x);
  EXPECT_NEAR(sim.state().yaw, 0.25 * out.yaw_ref, 1e-15);  // a quarter of the period
}

// The sweep's forward cells late in the step (phases 0.75 and 0.917 of step 6, stepping in
// place): a push of 0.9 of the free-timing bound (the target) is survived with the
// sub-cycle re-planning (the default); with every cycle on the 40 ms grid it is not (docs/
// sweep.md, "Late forward pushes off the cycle grid").
TEST(TouchdownOffGrid, LateForwardPushAtNineTenthsOfTheFreeBoundIsSurvived) {
  PushSweepSettings s;
  s.directions = 1;
  s.phases = 6;
  s.settle_time = 2.0;
  int fell_on_grid = 0;
  for (const SweepCell& cell : sweep_grid(s)) {
    if (cell.phase < 0.7) continue;
    SCOPED_TRACE(cell.phase);
    const RunLog base = run_lipm(cell_scenario(s, cell, 0.0));
    ASSERT_FALSE(base.fallen);
    const LoggedState ls = state_at(base, cell.push_time, RobotDescription{}.omega());
    ASSERT_TRUE(ls.ok);
    const PushBound b = sweep_bound(s, cell, ls);
    ASSERT_GT(b.free_impulse, 20.0);
    Scenario sc = cell_scenario(s, cell, 0.9 * b.free_impulse);
    on_the_grid(sc);
    if (run_lipm(sc).fallen) ++fell_on_grid;
    sc.controller.push_check_interval = 0.01;  // the default: sub-cycle re-planning
    const RunLog log = run_lipm(sc);
    EXPECT_FALSE(log.fallen) << 0.9 * b.free_impulse << " N s";
    // Some cycle after the push starts off the 40 ms grid (a re-plan inside a cycle).
    const int it = log.column_index("t");
    int off_grid = 0;
    for (std::size_t r = 0; r < log.rows(); ++r) {
      const double t = log.data[r * log.columns.size() + it] / 0.04;
      if (std::abs(t - std::round(t)) > 1e-6) ++off_grid;
    }
    EXPECT_GT(off_grid, 0);
  }
  EXPECT_EQ(fell_on_grid, 2);
}

// The swing foot's reach (eq. T9, docs/sweep.md "Swing reach"): with sub-cycle re-planning the
// landing of the pushed step is within swing_max_speed × time, per axis, of where the swing
// reference was at the last cycle before the push (the log's row: the free-timing bound's
// assumption). Forward pushes late in the step, at 0.97 of the free-timing bound.
TEST(TouchdownOffGrid, PushedLandingWithinTheSwingReachOfTheBound) {
  PushSweepSettings s;
  s.directions = 1;
  s.phases = 12;
  s.settle_time = 1.0;
  const double v = s.base.controller.swing_max_speed;
  for (const SweepCell& cell : sweep_grid(s)) {
    if (cell.phase < 0.75) continue;
    SCOPED_TRACE(cell.phase);
    const RunLog base = run_lipm(cell_scenario(s, cell, 0.0));
    const LoggedState ls = state_at(base, cell.push_time, RobotDescription{}.omega());
    ASSERT_TRUE(ls.ok);
    const RunLog log =
        run_lipm(cell_scenario(s, cell, 0.97 * sweep_bound(s, cell, ls).free_impulse));
    const auto at = [&](std::size_t r, const char* c) {
      return log.data[r * log.columns.size() + log.column_index(c)];
    };
    std::size_t a = 0;  // the last row before the push
    while (a + 1 < log.rows() && at(a + 1, "t") <= cell.push_time) ++a;
    std::size_t td = a + 1;  // the touch-down: the support switches
    while (td < log.rows() && at(td, "support") == at(a, "support")) ++td;
    ASSERT_LT(td, log.rows());
    const bool left_lands = at(td, "support") == static_cast<double>(Support::kLeft);
    const double landing = at(td, left_lands ? "lfoot_x" : "rfoot_x");
    const double reach = v * (at(td, "t") - at(a, "t"));
    EXPECT_LE(std::abs(landing - at(a, "swing_x")), reach + 1e-9)
        << "landing " << landing << " at " << at(td, "t") << ", swing " << at(a, "swing_x");
  }
}

// The rest of a cut cycle: every timing candidate's reach box is over the time really left
// (eq. T8). Walking at 0.1 m/s, a backward push at phase 0.417 that the controller on the 40 ms
// grid survives is survived with the sub-cycle re-planning too (before eq. T8 the search picked a
// touch-down at the end of a 10 ms rest with a whole cycle's reach, the re-solve then held the
// landing 5 cm short of it, and the robot fell sideways two steps later).
TEST(TouchdownOffGrid, CutCycleCandidatesSeeTheTimeLeft) {
  PushSweepSettings s;
  s.directions = 2;
  s.phases = 6;
  s.walking = true;
  s.settle_time = 2.0;
  for (const SweepCell& cell : sweep_grid(s)) {
    if (cell.direction_index != 1 || cell.phase_index != 2) continue;  // 180°, phase 0.417
    Scenario sc = cell_scenario(s, cell, 37.0);
    on_the_grid(sc);
    ASSERT_FALSE(run_lipm(sc).fallen);
    sc.controller.push_check_interval = 0.01;  // the default
    EXPECT_FALSE(run_lipm(sc).fallen);
  }
}

// Without a push the plan is followed exactly, no check departs from it and no timing search
// runs: every column of every row is the one of the run without the features (the ideal robot,
// stepping in place and walking).
TEST(TouchdownOffGrid, UnpushedRunsAreUnchanged) {
  for (const bool walking : {false, true}) {
    PushSweepSettings s;
    s.directions = 1;
    s.phases = 1;
    s.walking = walking;
    const SweepCell cell = sweep_grid(s).front();
    Scenario sc = cell_scenario(s, cell, 0.0);
    on_the_grid(sc);
    const RunLog a = run_lipm(sc);
    enable_off_grid(sc);
    const RunLog b = run_lipm(sc);
    ASSERT_EQ(a.columns, b.columns);
    ASSERT_EQ(a.rows(), b.rows());
    for (std::size_t c = 0; c < a.columns.size(); ++c) {
      if (a.columns[c].find("_us") != std::string::npos) continue;
      for (std::size_t r = 0; r < a.rows(); ++r)
        ASSERT_EQ(a.data[r * a.columns.size() + c], b.data[r * b.columns.size() + c])
            << a.columns[c] << " row " << r;
    }
  }
}

}  // namespace
}  // namespace cpwalk
