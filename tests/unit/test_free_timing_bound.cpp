// The free-timing capturability bound (model/capture_range.hpp max_timed_sum and
// free_timing_capture_offset, analysis/capturability.hpp free_timing_push_bound; docs/sweep.md
// "Free step timing"): the one-axis greedy against brute force, an N = 2 case with both timings
// free by hand, equal to the fixed-timing bound when T_min = T_max = T_sp, monotone in the
// window, the oblique (two-axis) bound against brute force over timing vectors, with and without
// the swing foot's reach on the current landing, the controller's usable timing, the sweep's
// settings and their errors, and the free bound's T_max by simulator (none on the full robot).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cpwalk/analysis/capturability.hpp"
#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/settings/sweep_settings.hpp"

namespace cpwalk {
namespace {

CapturabilityInput axis_input(double l1, double l2, int steps) {
  CapturabilityInput in;
  in.omega = 4.0;
  in.cop_reach = 0.05;
  in.first_step_reach = l1;
  in.next_step_reach = l2;
  in.steps = steps;
  return in;
}

// Every vertex of the timing box (each Δt_k at an end of its window): d_N is multilinear in the
// e^{−ωΔt_k}, so its maximum over the box is at a vertex.
double vertex_maximum(const CapturabilityInput& in, const std::vector<StepTimingWindow>& w) {
  double best = -INFINITY;
  const int n = static_cast<int>(w.size());
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::vector<double> dt(w.size());
    for (int k = 0; k < n; ++k) dt[k] = (mask >> k) & 1 ? w[k].max : w[k].min;
    best = std::max(best, n_step_capture_offset(in, dt));
  }
  return best;
}

TEST(FreeTimingBound, OneAxisGreedyEqualsBruteForce) {
  for (int n = 1; n <= 6; ++n)
    for (double l1 : {-0.155, -0.05, 0.0, 0.1, 0.2})
      for (double l2 : {-0.155, 0.03, 0.2}) {
        const CapturabilityInput in = axis_input(l1, l2, n);
        std::vector<StepTimingWindow> w;
        for (int k = 0; k < n; ++k) w.push_back({0.05 + 0.03 * k, 0.3 + 0.1 * k});
        const FreeTimingOffset g = free_timing_capture_offset(in, w);
        SCOPED_TRACE("N " + std::to_string(n) + " l1 " + std::to_string(l1));
        EXPECT_NEAR(g.offset, vertex_maximum(in, w), 1e-15);
        EXPECT_NEAR(n_step_capture_offset(in, g.dt), g.offset, 1e-15);  // its own timing
        if (n != 3) continue;
        // And a grid of interior timing vectors never does better.
        for (int a = 0; a <= 10; ++a)
          for (int b = 0; b <= 10; ++b)
            for (int c = 0; c <= 10; ++c) {
              const std::vector<double> dt = {w[0].min + (w[0].max - w[0].min) * a / 10,
                                              w[1].min + (w[1].max - w[1].min) * b / 10,
                                              w[2].min + (w[2].max - w[2].min) * c / 10};
              EXPECT_LE(n_step_capture_offset(in, dt), g.offset + 1e-15);
            }
      }
}

TEST(FreeTimingBound, TwoStepsBothFreeByHand) {
  // d_2 = r + (ℓ_1 + ℓ_2 e^{−ωΔt_2}) e^{−ωΔt_1}, ω = 4, r = 0.05, Δt_1 ∈ [0.1, 0.3],
  // Δt_2 ∈ [0.2, 0.6]. Innermost first: ℓ_2 = 0.2 > 0, so Δt_2 = 0.2 (as early as possible);
  // then ℓ_1 + 0.2 e^{−0.8} = −0.155 + 0.0899 < 0, so Δt_1 = 0.3 (as late as possible).
  const std::vector<StepTimingWindow> w = {{0.1, 0.3}, {0.2, 0.6}};
  FreeTimingOffset f = free_timing_capture_offset(axis_input(-0.155, 0.2, 2), w);
  EXPECT_NEAR(f.offset, 0.05 + (-0.155 + 0.2 * std::exp(-0.8)) * std::exp(-1.2), 1e-15);
  EXPECT_EQ(f.dt, (std::vector<double>{0.3, 0.2}));
  // ℓ_1 = −0.05: −0.05 + 0.0899 > 0, the first step as early as possible too.
  f = free_timing_capture_offset(axis_input(-0.05, 0.2, 2), w);
  EXPECT_NEAR(f.offset, 0.05 + (-0.05 + 0.2 * std::exp(-0.8)) * std::exp(-0.4), 1e-15);
  EXPECT_EQ(f.dt, (std::vector<double>{0.1, 0.2}));
  // ℓ_2 = −0.155 (the second step lands on the far side): as late as possible, 0.6; then
  // 0.2 − 0.155 e^{−2.4} > 0: the first as early as possible.
  f = free_timing_capture_offset(axis_input(0.2, -0.155, 2), w);
  EXPECT_NEAR(f.offset, 0.05 + (0.2 - 0.155 * std::exp(-2.4)) * std::exp(-0.4), 1e-15);
  EXPECT_EQ(f.dt, (std::vector<double>{0.1, 0.6}));
  CapturabilityInput none = axis_input(0.1, 0.1, 0);
  EXPECT_DOUBLE_EQ(free_timing_capture_offset(none, {}).offset, 0.05);

  // The same as a push bound: a forward push on a left stance foot, N = 2, both steps free in
  // [T_min, T_max] = [0.2, 0.88] s with 0.5 s left of a 0.64 s step (0.14 s elapsed): ℓ = 0.15 m
  // > 0 in both steps, so both as early as possible: Δt_1 = T_min − 0.14 = 0.06, Δt_2 = 0.2.
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.0, 0.075, 0.0};
  st.cp = {0.02, 0.06};
  st.time_left = 0.5;
  const StepTimingLimits lim{0.2, 0.88, 1000};
  const FreeTimingBound fb = free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.0, 2, lim);
  const double w0 = robot.omega(), r = cop_reach(robot.sole_polygon, 0.0, {1, 0});
  const double d = r + 0.15 * std::exp(-w0 * 0.06) + 0.15 * std::exp(-w0 * 0.26);
  EXPECT_NEAR(fb.impulse, robot.mass * w0 * (d - 0.02), 1e-12);
  ASSERT_EQ(fb.dt.size(), 2u);
  EXPECT_NEAR(fb.dt[0], 0.06, 1e-12);
  EXPECT_NEAR(fb.dt[1], 0.2, 1e-12);
}

TEST(FreeTimingBound, EqualToTheFixedTimingBoundWhenTminEqualsTmax) {
  const WalkingControllerSettings s;
  const RobotDescription robot;
  const double T = s.step_duration;
  const StepTimingLimits fixed_limits{T, T, 1000};
  for (double left : {0.0, 0.05, 0.23, T}) {
    CapturabilityInput in = axis_input(-0.155, 0.2, 3);
    in.time_left = left;
    in.step_duration = T;
    // Equal up to rounding (the sum form against the nested recursion).
    EXPECT_NEAR(
        free_timing_capture_offset(in, step_timing_windows(fixed_limits, left, T, 3)).offset,
        n_step_capture_offset(in), 1e-15);
    PushState st;
    st.stance = {0.1, 0.075, 0.3};
    st.cp = {0.11, 0.06};
    st.time_left = left;
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * k / 16;
      const Vec2 u{std::cos(a), std::sin(a)};
      const double fixed = push_bound(s, robot, robot.mass, st, u, 0.05, 3).impulse;
      const FreeTimingBound fb =
          free_timing_push_bound(s, robot, robot.mass, st, u, 0.05, 3, fixed_limits);
      EXPECT_NEAR(fb.impulse, fixed, 1e-9 * std::abs(fixed)) << "direction " << k;
      EXPECT_NEAR(fb.time_left, left, 1e-9);
    }
  }
}

TEST(FreeTimingBound, MonotoneInTheWindow) {
  const WalkingControllerSettings s;
  const RobotDescription robot;
  const double T = s.step_duration;
  for (double left : {0.05, 0.3, 0.59}) {
    PushState st;
    st.stance = {0.1, 0.075, 0.0};
    st.cp = {0.11, 0.06};
    st.time_left = left;
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * M_PI * k / 24;
      const Vec2 u{std::cos(a), std::sin(a)};
      double prev = -INFINITY;
      // Nested windows, from T_sp alone to [0.1, T_sp + 0.4], then more steps free.
      for (int i = 0; i <= 10; ++i) {
        const StepTimingLimits lim{T - (T - 0.1) * i / 10, T + 0.04 * i, i < 10 ? 1 + i / 4 : 9};
        const double j = free_timing_push_bound(s, robot, robot.mass, st, u, 0.05, 3, lim).impulse;
        EXPECT_GE(j, prev - 1e-9) << "left " << left << " direction " << k << " window " << i;
        prev = j;
      }
    }
  }
}

// J_a/|u_a| per axis at a timing vector, straight from the recursion d = r + (d − r + ℓ_k)
// e^{−ωΔt_k} (stance yaw 0), min over the axes; with the swing foot known, the first landing's
// reach at its own Δt_1.
double min_over_axes(const WalkingControllerSettings& s, const RobotDescription& robot,
                     const PushState& st, const Vec2& u, const std::vector<double>& dt) {
  const double w = robot.omega(), tau = 0.05;
  const double spread = w * tau / (1.0 - std::exp(-w * tau));
  double best = INFINITY;
  for (int a = 0; a < 2; ++a) {
    const double ua = a == 0 ? u.x() : u.y();
    if (std::abs(ua) < 1e-9) continue;
    const Vec2 e = a == 0 ? Vec2(ua > 0 ? 1 : -1, 0) : Vec2(0, ua > 0 ? 1 : -1);
    const PushBound pb = directional_bound(s, robot, robot.mass, st, e, tau, 3);
    const double reach =
        e.dot(st.swing - st.stance.position()) + s.swing_max_speed * (dt[0] + st.swing_age);
    const double reach1 =
        st.swing_known ? std::min(pb.first_step_reach, reach) : pb.first_step_reach;
    double d = pb.cop_reach;
    for (int k = 3; k >= 1; --k) {
      const double l = k == 1 ? reach1 : k == 3 ? pb.first_step_reach : pb.next_step_reach;
      d = pb.cop_reach + (d - pb.cop_reach + l) * std::exp(-w * dt[k - 1]);
    }
    best = std::min(best, robot.mass * w * (d - pb.cp_offset) * spread / std::abs(ua));
  }
  return best;
}

TEST(FreeTimingBound, ObliqueBoundEqualsBruteForceOverTimingVectors) {
  // The axes share every touch-down time: the bound is max over the timing of min over the axes.
  // Checked against (i) a 21³ grid of timing vectors over the whole box, which may not exceed it
  // (it is a maximum), and (ii) a 20001-point grid along each of the box's 12 edges, where the
  // maximum of the linear programme lies (docs/sweep.md): within 5e-3 N·s of the bound, the
  // grid's resolution (slopes up to ~150 N·s/s times half a grid step, 1.7e-5 s). The timing it
  // reports reaches it (the primal–dual gap < 1e-9).
  const WalkingControllerSettings s;
  const RobotDescription robot;
  const StepTimingLimits lim{0.2, 0.88, 1000};
  for (double left : {0.05, 0.3}) {
    PushState st;
    st.stance = {0.0, -0.075, 0.0};
    st.stance_left = false;
    st.cp = {0.005, -0.06};
    st.time_left = left;
    const std::vector<StepTimingWindow> w = step_timing_windows(lim, left, s.step_duration, 3);
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * (k + 0.5) / 16;
      const Vec2 u{std::cos(a), std::sin(a)};
      const FreeTimingBound fb = free_timing_push_bound(s, robot, robot.mass, st, u, 0.05, 3, lim);
      SCOPED_TRACE("left " + std::to_string(left) + " direction " + std::to_string(k));
      EXPECT_NEAR(fb.reached, fb.impulse, 1e-9 * std::max(1.0, std::abs(fb.impulse)));
      EXPECT_NEAR(min_over_axes(s, robot, st, u, fb.dt), fb.impulse, 1e-9);
      for (int i = 0; i < 3; ++i) {
        EXPECT_GE(fb.dt[i], w[i].min - 1e-12);
        EXPECT_LE(fb.dt[i], w[i].max + 1e-12);
      }
      auto at = [&](int i, double f) { return w[i].min + (w[i].max - w[i].min) * f; };
      double grid = -INFINITY;
      for (int x = 0; x <= 20; ++x)
        for (int y = 0; y <= 20; ++y)
          for (int z = 0; z <= 20; ++z)
            grid =
                std::max(grid, min_over_axes(s, robot, st, u,
                                             {at(0, x / 20.0), at(1, y / 20.0), at(2, z / 20.0)}));
      EXPECT_LE(grid, fb.impulse + 1e-9);
      double edges = -INFINITY;
      for (int free = 0; free < 3; ++free)
        for (int mask = 0; mask < 4; ++mask)
          for (int j = 0; j <= 20000; ++j) {
            std::vector<double> dt(3);
            for (int i = 0, bit = 0; i < 3; ++i)
              dt[i] = i == free ? at(i, j / 20000.0) : at(i, (mask >> bit++) & 1);
            edges = std::max(edges, min_over_axes(s, robot, st, u, dt));
          }
      EXPECT_LE(edges, fb.impulse + 1e-9);
      EXPECT_GE(edges, fb.impulse - 5e-3);
    }
  }
}

TEST(FreeTimingBound, SwingReachAgainstBruteForceOverTimingVectors) {
  // With the swing foot known, the current step's landing is limited to what it reaches by the
  // touch-down (ℓ_1(Δt_1) = min(box, s + v (Δt_1 + age))). Weak duality: no timing vector of a
  // 201 × 21 × 21 grid beats the bound; the timing it reports reaches it (a feasible timing at
  // the dual's value is optimal, so the bound is exact), and the grid comes within its resolution.
  // Both settings of the current step's earliest touch-down: T_min after its lift-off, or any time
  // (current_step_by_reach, the sweep's free bound).
  const WalkingControllerSettings s;
  const RobotDescription robot;
  for (bool by_reach : {false, true}) {
    StepTimingLimits lim{0.2, 0.88, 1000};
    lim.current_step_by_reach = by_reach;
    for (double left : {0.04, 0.16, 0.4}) {
      PushState st;
      st.stance = {0.0, -0.075, 0.0};
      st.stance_left = false;
      st.cp = {0.005, -0.06};
      st.time_left = left;
      st.swing_known = true;
      st.swing = {-0.06, 0.03};  // behind and inside the step box: its reach binds early on
      st.swing_age = 0.01;
      std::vector<StepTimingWindow> w = step_timing_windows(lim, left, s.step_duration, 3);
      if (by_reach) w[0].min = 0.0;
      auto at = [&](int i, double f) { return w[i].min + (w[i].max - w[i].min) * f; };
      for (int k = 0; k < 8; ++k) {
        const double a = 2 * M_PI * (k + 0.5) / 8;
        const Vec2 u{std::cos(a), std::sin(a)};
        const FreeTimingBound fb =
            free_timing_push_bound(s, robot, robot.mass, st, u, 0.05, 3, lim);
        SCOPED_TRACE("left " + std::to_string(left) + " direction " + std::to_string(k) +
                     (by_reach ? " by reach" : ""));
        ASSERT_EQ(fb.dt.size(), 3u);
        for (int i = 0; i < 3; ++i) {
          EXPECT_GE(fb.dt[i], w[i].min - 1e-12);
          EXPECT_LE(fb.dt[i], w[i].max + 1e-12);
        }
        EXPECT_NEAR(min_over_axes(s, robot, st, u, fb.dt), fb.impulse, 1e-8);
        EXPECT_NEAR(fb.reached, fb.impulse, 1e-8);
        double grid = -INFINITY;
        for (int x = 0; x <= 200; ++x)
          for (int y = 0; y <= 20; ++y)
            for (int z = 0; z <= 20; ++z)
              grid = std::max(grid,
                              min_over_axes(s, robot, st, u,
                                            {at(0, x / 200.0), at(1, y / 20.0), at(2, z / 20.0)}));
        EXPECT_LE(grid, fb.impulse + 1e-9);
        EXPECT_GE(grid, fb.impulse - 0.005 * std::max(1.0, std::abs(fb.impulse)));
        // Never above the bound with the swing foot unknown (a landing anywhere in the box) and the
        // current step as early as it: that one allows every timing and landing this one does.
        PushState unknown = st;
        unknown.swing_known = false;
        StepTimingLimits open = lim;
        if (by_reach) open.min_duration = 0.0;
        EXPECT_LE(
            fb.impulse,
            free_timing_push_bound(s, robot, robot.mass, unknown, u, 0.05, 3, open).impulse + 1e-9);
      }
    }
  }
}

TEST(FreeTimingBound, SwingReachBindsOnlyWhenTheFootCannotReachTheBox) {
  // A forward push on a right stance foot with 0.3 s left: a swing foot already at the box's
  // front edge reaches everything the box allows at any touch-down: the bound is the unknown
  // foot's; one 0.3 m behind (0.2 s at 1.5 m/s to the front edge) gives less.
  const WalkingControllerSettings s;
  const RobotDescription robot;
  const StepTimingLimits lim{0.2, 0.88, 1000};
  PushState st;
  st.stance = {0.0, -0.075, 0.0};
  st.stance_left = false;
  st.cp = {0.01, -0.06};
  st.time_left = 0.3;
  const double open =
      free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.05, 3, lim).impulse;
  st.swing_known = true;
  st.swing = {s.step_bounds.max_forward, 0.1};
  EXPECT_NEAR(free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.05, 3, lim).impulse, open,
              1e-9);
  st.swing = {s.step_bounds.max_forward - 0.3, 0.1};
  const FreeTimingBound far =
      free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.05, 3, lim);
  EXPECT_LT(far.impulse, open - 1.0);
  EXPECT_GT(far.dt[0], 0.0);  // it waits for the foot to travel
  st.swing = {NAN, 0.1};
  EXPECT_THROW(free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.05, 3, lim), ConfigError);
}

TEST(FreeTimingBound, TheTimingTheControllerCanUse) {
  WalkingControllerSettings c;
  c.step_timing_adaptation = false;  // first fixed timing with push recovery's extension
  const double T = c.step_duration;
  StepTimingLimits l = controller_step_timing(c, 0.3);
  EXPECT_DOUBLE_EQ(l.min_duration, T);  // it never ends a step early
  EXPECT_NEAR(l.max_duration, T + c.step_extension_max, 1e-12);
  EXPECT_EQ(l.free_steps, 2);  // 0.3 + 0.64 ≤ 1.28 + 0.04 < 0.3 + 1.28
  const std::vector<StepTimingWindow> w = step_timing_windows(l, 0.3, T, 3);
  EXPECT_DOUBLE_EQ(w[0].min, 0.3);
  EXPECT_NEAR(w[0].max, 0.3 + 0.24, 1e-12);
  EXPECT_DOUBLE_EQ(w[1].min, T);
  EXPECT_NEAR(w[1].max, T + 0.24, 1e-12);
  EXPECT_DOUBLE_EQ(w[2].min, T);
  EXPECT_DOUBLE_EQ(w[2].max, T);
  c.push_recovery_trigger = 0.0;  // no push recovery: no extension, the fixed timing
  l = controller_step_timing(c, 0.3);
  EXPECT_DOUBLE_EQ(l.max_duration, T);
  // Step timing adaptation: every step in [T_min, T_max], whatever push recovery does.
  c.step_timing_adaptation = true;
  l = controller_step_timing(c, 0.3);
  EXPECT_NEAR(l.min_duration, c.step_time_min, 1e-12);
  EXPECT_NEAR(l.max_duration, T + c.step_extension_max, 1e-12);
  EXPECT_GE(l.free_steps, 3);
  c.step_time_min = 1.0;  // above step_duration: T_min = T_sp
  EXPECT_NEAR(controller_step_timing(c, 0.3).min_duration, T, 1e-12);
  c.step_time_min = 0.21;  // rounded up to whole cycles
  EXPECT_NEAR(controller_step_timing(c, 0.3).min_duration, 0.24, 1e-12);
}

TEST(FreeTimingBound, SweepSettingsAndErrorsNameTheField) {
  PushSweepSettings sw;
  const WalkingControllerSettings& c = sw.base.controller;
  EXPECT_NEAR(sw.bound_min_step_time_resolved(), 0.30 / c.swing_max_speed, 1e-15);  // 0.2 s
  EXPECT_NEAR(sw.bound_max_step_time_resolved(), c.step_duration + c.step_extension_max, 1e-12);
  sw.validate();
  auto message = [](const PushSweepSettings& s) {
    try {
      s.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PushSweepSettings bad = sw;
  bad.bound_min_step_time = -0.5;
  EXPECT_NE(message(bad).find("sweep.bound_min_step_time = -0.5"), std::string::npos)
      << message(bad);
  bad = sw;
  bad.bound_max_step_time = 0.1;  // below T_min = 0.2 s
  EXPECT_NE(message(bad).find("sweep.bound_max_step_time = 0.1"), std::string::npos)
      << message(bad);
  const RobotDescription robot;
  PushState st;
  st.time_left = 0.1;
  try {
    free_timing_push_bound(c, robot, robot.mass, st, {1, 0}, 0.05, 3, {0.5, 0.4, 1000});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_duration"), std::string::npos) << e.what();
  }
  EXPECT_THROW(free_timing_push_bound(c, robot, robot.mass, st, {1, 0}, 0.05, 3, {-0.1, 0.4, 3}),
               ConfigError);
}

// The bound's N (docs/sweep.md, "The bound"): with every step as early as allowed (a forward
// push: ℓ = 0.15 m > 0 at every stage), d_N = r + ℓ Σ_{k=1..N} e^{−ω(Δt_1 + (k − 1) T_min)}, by
// hand for N = 3, 8, 20. Each further step of T_min = 0.2 s adds e^{−0.2ω} = 0.42 of the last one,
// so N = 3 misses several per cent of the bound that the default N keeps within 0.1 % of many
// steps.
TEST(FreeTimingBound, EnoughStepsForTheShortestSteps) {
  const WalkingControllerSettings s;
  const RobotDescription robot;
  PushState st;
  st.stance = {0.0, 0.075, 0.0};
  st.cp = {0.02, 0.06};
  st.time_left = 0.5;  // 0.14 s elapsed: Δt_1 = T_min − 0.14 = 0.06 s
  const StepTimingLimits lim{0.2, 0.88, 1000};
  const double w0 = robot.omega(), r = cop_reach(robot.sole_polygon, 0.0, {1, 0});
  const auto bound = [&](int n) {
    return free_timing_push_bound(s, robot, robot.mass, st, {1, 0}, 0.0, n, lim).impulse;
  };
  for (const int n : {3, 8, 20}) {
    double d = r;
    for (int k = 1; k <= n; ++k) d += 0.15 * std::exp(-w0 * (0.06 + 0.2 * (k - 1)));
    EXPECT_NEAR(bound(n), robot.mass * w0 * (d - 0.02), 1e-12) << n;
  }
  const double many = bound(50);
  EXPECT_LT(bound(3), 0.97 * many);
  EXPECT_GT(bound(PushSweepSettings{}.bound_steps), 0.999 * many);
}

double c_step(const PushSweepSettings& s) { return s.base.controller.step_duration; }

// The free bound's T_max by simulator (docs/sweep.md, "Free step timing"): the controller's on the
// ideal robot, none on the full robot (its touch-down is by contact); a set value on both.
TEST(FreeTimingBound, NoControllerTmaxOnTheFullRobot) {
  PushSweepSettings lipm;
  PushSweepSettings mujoco = lipm;
  mujoco.sim = "mujoco";
  WalkingControllerSettings& c = lipm.base.controller;
  EXPECT_NEAR(lipm.bound_max_step_time_resolved(), c.step_duration + c.step_extension_max, 1e-12);
  EXPECT_EQ(mujoco.bound_max_step_time_resolved(), kUnlimitedStepTime);
  EXPECT_EQ(mujoco.bound_min_step_time_resolved(), lipm.bound_min_step_time_resolved());
  mujoco.validate();
  c.push_recovery_trigger = 0.0;  // the paper's timing on the ideal robot: T_sp
  c.step_timing_adaptation = false;
  mujoco.base.controller = c;
  EXPECT_DOUBLE_EQ(lipm.bound_max_step_time_resolved(), c.step_duration);
  EXPECT_EQ(mujoco.bound_max_step_time_resolved(), kUnlimitedStepTime);
  lipm.bound_max_step_time = mujoco.bound_max_step_time = 0.5;  // a set value wins on both
  EXPECT_EQ(lipm.bound_max_step_time_resolved(), 0.5);
  EXPECT_EQ(mujoco.bound_max_step_time_resolved(), 0.5);
}

// The sweep's bound on the full robot: fixed and usable bounds as on the ideal robot, the free one
// never below (monotone in the window, MonotoneInTheWindow) and, for a push towards the stance
// side, by hand: the CP held inside the stance sole while the step waits, J = m ω (r − o) ωτ/(1 −
// e^{−ωτ}) (the next step must cross to the far side, ℓ_1 < 0: waiting is best, and unlimited).
TEST(FreeTimingBound, FullRobotSweepBoundWaitsOnTheStanceFoot) {
  PushSweepSettings lipm;
  PushSweepSettings mujoco = lipm;
  mujoco.sim = "mujoco";
  const RobotDescription& robot = lipm.base.robot;
  const double w = robot.omega(), tau = 0.05;
  LoggedState ls;
  ls.ok = true;
  ls.state.stance = Pose2{0.0, -0.075, 0.0};  // right stance
  ls.state.stance_left = false;
  for (const double dy : {-0.02, 0.0, 0.015}) {  // CP offset from the sole centre, +y = swing side
    for (const double left : {0.05, 0.3, 0.55}) {
      ls.state.cp = Vec2(0.01, -0.075 + dy);
      ls.state.time_left = left;
      for (int d = 0; d < 16; ++d) {
        SweepCell cell;
        cell.direction_deg = 22.5 * d;
        cell.push_duration = tau;
        const PushBound a = sweep_bound(lipm, cell, ls), b = sweep_bound(mujoco, cell, ls);
        EXPECT_EQ(a.impulse, b.impulse);
        EXPECT_EQ(a.usable_impulse, b.usable_impulse);
        EXPECT_GE(b.free_impulse, a.free_impulse - 1e-9) << cell.direction_deg << " " << left;
        if (cell.direction_deg != 270.0) continue;
        const double r = 0.036, o = -dy;  // along −y: the sole's half width, the CP offset
        const double by_hand = robot.mass * w * (r - o) * w * tau / (1.0 - std::exp(-w * tau));
        EXPECT_NEAR(b.free_impulse, by_hand, 1e-9 * by_hand) << dy << " " << left;
        EXPECT_LT(a.free_impulse, by_hand - 0.1);  // the controller's T_max: a smaller bound
        EXPECT_GT(b.free_time_left, kUnlimitedStepTime - c_step(lipm) - 1e-9);  // waits
      }
    }
  }
}

}  // namespace
}  // namespace cpwalk
