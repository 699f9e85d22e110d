// The push sweep's state and support at the push on the full robot (analysis/push_sweep.hpp
// state_at, sweep_bound; docs/sweep.md "The state and the support at the push"): the true capture
// point between the two cycle ends around the push, exact on a LIPM; the supports the measured
// contact allows; the free-timing bound with both feet loaded never below the one that takes the
// planned stance foot alone; a hand-computed case with the planned stance foot still in the air.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cpwalk/analysis/push_sweep.hpp"

namespace cpwalk {
namespace {

constexpr double kT = 0.04;  // s, the log's sampling time

/// One row of a synthetic full-robot log: the state at the row's cycle end.
struct Row {
  Vec2 true_cp{0, 0};
  double lfz = 0.0, rfz = 0.0;  // N, the soles' normal forces
  Vec2 lsole{0.0, 0.1}, rsole{0.0, -0.1};
  double phase = 0.0;
};

/// A log as the full robot writes it (the columns state_at reads), planned stance right.
RunLog full_robot_log(const std::vector<Row>& rows) {
  RunLog log;
  log.columns = {"t",        "planned_support", "support", "phase",   "cp_x",      "cp_y",
                 "zmp_x",    "zmp_y",           "lfoot_x", "lfoot_y", "lfoot_yaw", "rfoot_x",
                 "rfoot_y",  "rfoot_yaw",       "swing_x", "swing_y", "true_cp_x", "true_cp_y",
                 "lfoot_fz", "rfoot_fz",        "lsole_x", "lsole_y", "rsole_x",   "rsole_y"};
  log.step_duration = 0.64;
  log.sampling_time = kT;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    // cp_x/cp_y and zmp_x/zmp_y far off: the full robot's bound must not use them.
    const std::vector<double> v = {
        k * kT,      1.0,   1.0,         r.phase,     9.0,           9.0,
        -9.0,        -9.0,  r.lsole.x(), r.lsole.y(), 0.0,           r.rsole.x(),
        r.rsole.y(), 0.0,   7.0,         7.0,         r.true_cp.x(), r.true_cp.y(),
        r.lfz,       r.rfz, r.lsole.x(), r.lsole.y(), r.rsole.x(),   r.rsole.y()};
    log.data.insert(log.data.end(), v.begin(), v.end());
  }
  return log;
}

TEST(MeasuredSupport, TrueCapturePointBetweenTheCycleEndsIsExactOnALipm) {
  const double omega = 4.2;
  const Vec2 p{0.01, -0.03}, xi0{0.02, 0.05};  // a constant ZMP and ξ at t = 0
  const auto xi = [&](double t) -> Vec2 { return p + (xi0 - p) * std::exp(omega * t); };
  std::vector<Row> rows(4);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rows[k].true_cp = xi((k + 1) * kT);  // the row's state is at its cycle's end
    rows[k].rfz = 300.0;
    rows[k].phase = 0.1 + 0.0625 * k;
  }
  const RunLog log = full_robot_log(rows);
  for (double t : {0.04, 0.05, 0.07, 0.1, 0.119}) {
    const LoggedState ls = state_at(log, t, omega);
    ASSERT_TRUE(ls.ok) << t;
    EXPECT_NEAR(ls.state.cp.x(), xi(t).x(), 1e-12) << t;
    EXPECT_NEAR(ls.state.cp.y(), xi(t).y(), 1e-12) << t;
    // The true swing sole at the cycle's start, the time since then as its age.
    EXPECT_TRUE(ls.state.swing_known);
    EXPECT_DOUBLE_EQ(ls.state.swing.y(), 0.1);
    EXPECT_NEAR(ls.state.swing_age, t - kT * std::floor(t / kT + 1e-9), 1e-12);
  }
}

TEST(MeasuredSupport, SupportsFollowTheMeasuredContact) {
  const double omega = 4.2, t = 0.05;
  auto supports = [&](double lfz0, double rfz0, double lfz1, double rfz1) {
    std::vector<Row> rows(2);
    rows[0].lfz = lfz0, rows[0].rfz = rfz0, rows[1].lfz = lfz1, rows[1].rfz = rfz1;
    rows[1].phase = 0.0625;
    return state_at(full_robot_log(rows), t, omega);
  };
  const LoggedState down = supports(0, 300, 0, 300);  // the planned stance foot carries the robot
  ASSERT_EQ(down.supports.size(), 1u);
  EXPECT_FALSE(down.supports[0].stance_left);
  const LoggedState air = supports(300, 0, 300, 0);  // still in the air: the previous one carries
  ASSERT_EQ(air.supports.size(), 1u);
  EXPECT_TRUE(air.supports[0].stance_left);
  EXPECT_DOUBLE_EQ(air.supports[0].stance.y, 0.1);
  EXPECT_DOUBLE_EQ(air.supports[0].swing.y(), -0.1);  // the planned stance foot is the swing foot
  EXPECT_DOUBLE_EQ(air.supports[0].time_left, air.state.time_left);
  const LoggedState landing = supports(300, 0, 300, 300);  // lands during the push's cycle
  EXPECT_EQ(landing.supports.size(), 2u);
  // Unloaded at both ends but touched in between: its ground pose moved (a bounce).
  std::vector<Row> bounce(2);
  bounce[0].lfz = bounce[1].lfz = 300.0;
  bounce[1].rsole = {0.0, -0.104};
  bounce[1].phase = 0.0625;
  EXPECT_EQ(state_at(full_robot_log(bounce), t, omega).supports.size(), 2u);
  const LoggedState both = supports(300, 300, 300, 300);  // both loaded: either may lift
  ASSERT_EQ(both.supports.size(), 2u);
  EXPECT_DOUBLE_EQ(both.supports[1].time_left, 0.64);  // the planned foot lifts again: a new step
  // The planned state (fixed and usable bounds) keeps the controller's stance foot.
  EXPECT_FALSE(air.state.stance_left);
  // The ideal robot's log (no true-state columns) keeps the planned support alone.
  RunLog ideal = full_robot_log({Row{}, Row{}});
  ideal.columns[16] = "other_x";
  EXPECT_TRUE(state_at(ideal, t, omega).supports.empty());
}

PushSweepSettings bound_settings(int steps) {
  PushSweepSettings s;
  s.bound_steps = steps;
  return s;
}

SweepCell cell_along(double deg) {
  SweepCell c;
  c.direction_deg = deg;
  c.push_duration = 0.05;
  return c;
}

TEST(MeasuredSupport, BothFeetLoadedNeverBelowThePlannedStanceAlone) {
  const PushSweepSettings s = bound_settings(3);
  for (double phase : {0.02, 0.0625, 0.3}) {
    std::vector<Row> rows(2);
    for (Row& r : rows) {
      r.lfz = r.rfz = 200.0;
      r.true_cp = {0.01, -0.06};
      r.phase = phase;
    }
    const LoggedState both = state_at(full_robot_log(rows), 0.05, s.base.robot.omega());
    ASSERT_EQ(both.supports.size(), 2u);
    LoggedState planned = both;
    planned.supports = {both.state};
    for (int d = 0; d < 16; ++d) {
      const SweepCell c = cell_along(22.5 * d);
      const PushBound real = sweep_bound(s, c, both), pretend = sweep_bound(s, c, planned);
      EXPECT_GE(real.free_impulse, pretend.free_impulse - 1e-9) << phase << " " << c.direction_deg;
      // The fixed and the usable bounds are the plan's.
      EXPECT_DOUBLE_EQ(real.impulse, pretend.impulse);
      EXPECT_DOUBLE_EQ(real.usable_impulse, pretend.usable_impulse);
    }
  }
}

TEST(MeasuredSupport, PlannedStanceFootInTheAirByHand) {
  // Right stance planned at y = −0.1, still in the air straight below its landing; the left
  // foot at y = +0.1 carries the robot; ξ = 0; a push to the right (−y), N = 1, instantaneous.
  // Left stance, axis −y: r = 0.036 (half the 0.072 m sole), o = 0.1, the step box's widest
  // landing 0.20 m and the swing foot already 0.20 m away, so ℓ_1(Δt_1) = 0.20 for every Δt_1
  // and the best is to put it down at once: J = m ω (0.036 − 0.1 + 0.20).
  PushSweepSettings s = bound_settings(1);
  std::vector<Row> rows(2);
  for (Row& r : rows) r.lfz = 300.0, r.phase = 0.0625;
  const LoggedState air = state_at(full_robot_log(rows), 0.05, s.base.robot.omega());
  SweepCell c = cell_along(270.0);
  c.push_duration = 0.0;
  const PushBound b = sweep_bound(s, c, air);
  const RobotDescription& robot = s.base.robot;
  ASSERT_NEAR(robot.sole_polygon[0].cwiseAbs().y(), 0.036, 1e-12);
  EXPECT_NEAR(b.free_impulse, robot.mass * robot.omega() * (0.036 - 0.1 + 0.20), 1e-9);
  EXPECT_NEAR(b.free_time_left, 0.0, 1e-9);
  EXPECT_FALSE(b.free_planned_stance);
  // Taking the planned foot as down (the right sole, the left foot its swing foot, which must
  // land on the far side, ℓ_1 ≤ −0.155 m, as late as it may) gives less.
  LoggedState pretend = air;
  pretend.supports = {air.state};
  EXPECT_LT(sweep_bound(s, c, pretend).free_impulse, b.free_impulse - 0.3);
}

}  // namespace
}  // namespace cpwalk
