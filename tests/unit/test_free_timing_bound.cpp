// The free-timing capturability bound (model/capture_range.hpp free_timing_capture_offset,
// analysis/capturability.hpp free_timing_push_bound; docs/sweep.md "Free step timing"): the N = 1
// closed form by hand, equal to the fixed-timing bound for an empty window, monotone in the
// window, the maximum over the touch-down time against a fine grid, and the sweep's window
// settings.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cpwalk/analysis/capturability.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/settings/sweep_settings.hpp"

namespace cpwalk {
namespace {

CapturabilityInput one_step(double reach) {
  CapturabilityInput in;
  in.omega = 4.0;
  in.cop_reach = 0.05;
  in.first_step_reach = reach;
  in.next_step_reach = 0.2;
  in.step_duration = 0.6;
  in.steps = 1;
  return in;
}

TEST(FreeTimingBound, OneStepByHand) {
  // N = 1: d_1(t) = r + ℓ e^{−ωt}. A step that reaches outwards (ℓ > 0) is best taken early,
  // one that must land on the far side (ℓ < 0) as late as possible.
  const FreeTimingOffset out = free_timing_capture_offset(one_step(0.1), 0.2, 0.44);
  EXPECT_NEAR(out.offset, 0.05 + 0.1 * std::exp(-4.0 * 0.2), 1e-15);
  EXPECT_DOUBLE_EQ(out.time_left, 0.2);
  const FreeTimingOffset in = free_timing_capture_offset(one_step(-0.155), 0.2, 0.44);
  EXPECT_NEAR(in.offset, 0.05 - 0.155 * std::exp(-4.0 * 0.44), 1e-15);
  EXPECT_DOUBLE_EQ(in.time_left, 0.44);
  CapturabilityInput none = one_step(0.1);
  none.steps = 0;
  EXPECT_DOUBLE_EQ(free_timing_capture_offset(none, 0.2, 0.44).offset, 0.05);
}

TEST(FreeTimingBound, EmptyWindowIsTheFixedTimingBound) {
  for (double reach : {-0.155, 0.0, 0.1}) {
    CapturabilityInput in = one_step(reach);
    in.steps = 3;
    in.time_left = 0.17;
    EXPECT_DOUBLE_EQ(free_timing_capture_offset(in, 0.17, 0.17).offset, n_step_capture_offset(in));
  }
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.1, 0.075, 0.3};
  st.cp = {0.11, 0.06};
  st.time_left = 0.23;
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * M_PI * k / 16;
    const Vec2 u{std::cos(a), std::sin(a)};
    const double fixed = push_bound(s, robot, robot.mass, st, u, 0.05, 3).impulse;
    const FreeTimingBound fb =
        free_timing_push_bound(s, robot, robot.mass, st, u, 0.05, 3, 0.0, 0.0);
    EXPECT_NEAR(fb.impulse, fixed, 1e-12) << "direction " << k;
    EXPECT_DOUBLE_EQ(fb.time_left, st.time_left);
  }
}

TEST(FreeTimingBound, MonotoneInTheWindowAndTheGridMaximum) {
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.1, 0.075, 0.0};
  st.cp = {0.11, 0.06};
  st.time_left = 0.2;
  const double m = robot.mass;
  for (int k = 0; k < 24; ++k) {
    const double a = 2 * M_PI * k / 24;
    const Vec2 u{std::cos(a), std::sin(a)};
    double prev = -INFINITY;
    // Nested windows: widening either end never lowers the bound.
    for (double w = 0.0; w <= 0.24 + 1e-12; w += 0.04) {
      const double j = free_timing_push_bound(s, robot, m, st, u, 0.05, 3, -w / 2, w).impulse;
      EXPECT_GE(j, prev - 1e-12) << "direction " << k << " window " << w;
      prev = j;
    }
    // What the robot can do: the best touch-down time on a 0.1 ms grid, the min over the axes
    // at each (push_bound with that time left), is the bound (it is at an end of the window or
    // where the axes' bounds cross).
    double grid = -INFINITY;
    for (int i = 0; i <= 2400; ++i) {
      PushState at = st;
      at.time_left = st.time_left + 1e-4 * i;
      grid = std::max(grid, push_bound(s, robot, m, at, u, 0.05, 3).impulse);
    }
    const FreeTimingBound fb = free_timing_push_bound(s, robot, m, st, u, 0.05, 3, 0.0, 0.24);
    EXPECT_GE(fb.impulse, grid - 1e-12) << "direction " << k;
    EXPECT_NEAR(fb.impulse, grid, 1e-3) << "direction " << k;
    EXPECT_GE(fb.time_left, st.time_left);
    EXPECT_LE(fb.time_left, st.time_left + 0.24 + 1e-12);
  }
}

TEST(FreeTimingBound, StayingOnTheStanceFootHelpsPushesTowardsIt) {
  // A push towards the stance side (left of a left foot): the first step lands on the far side,
  // so waiting on the stance foot raises the bound; a forward push gains nothing from waiting.
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.0, 0.075, 0.0};
  st.cp = {0.0, 0.07};
  st.time_left = 0.1;
  const double m = robot.mass;
  const double fixed_in = push_bound(s, robot, m, st, {0, 1}, 0.05, 3).impulse;
  const FreeTimingBound in = free_timing_push_bound(s, robot, m, st, {0, 1}, 0.05, 3, 0.0, 0.24);
  EXPECT_GT(in.impulse, fixed_in + 1e-3);
  EXPECT_DOUBLE_EQ(in.time_left, 0.34);
  const double fixed_fw = push_bound(s, robot, m, st, {1, 0}, 0.05, 3).impulse;
  const FreeTimingBound fw = free_timing_push_bound(s, robot, m, st, {1, 0}, 0.05, 3, 0.0, 0.24);
  EXPECT_DOUBLE_EQ(fw.impulse, fixed_fw);
  EXPECT_THROW(free_timing_push_bound(s, robot, m, st, {1, 0}, 0.05, 3, 0.1, 0.0), ConfigError);
}

TEST(FreeTimingBound, SweepWindowDefaultsToTheControllersStepExtension) {
  PushSweepSettings sw;
  const WalkingControllerSettings& c = sw.base.controller;
  EXPECT_DOUBLE_EQ(sw.bound_early_time, 0.0);
  EXPECT_NEAR(sw.bound_late_time_resolved(), c.push_recovery_extend_cycles * c.sampling_time,
              1e-15);
  sw.base.controller.push_recovery_trigger = 0.0;  // no push recovery: no extension
  EXPECT_DOUBLE_EQ(sw.bound_late_time_resolved(), 0.0);
  sw.bound_late_time = 0.1;
  EXPECT_DOUBLE_EQ(sw.bound_late_time_resolved(), 0.1);
  sw.validate();
  sw.bound_late_time = -0.5;
  try {
    sw.validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sweep.bound_late_time"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cpwalk
