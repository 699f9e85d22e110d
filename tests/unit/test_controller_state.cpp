// The walking controller's model and state parts (controller/controller_model.hpp, gait_clock,
// push_recovery, delay_line, fallback_plan, command_limiter), the one-step LIPM update and the
// N-step capture range (model/), and the translation QP's report of what bounds Δf_1: each on a
// case with a known answer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cpwalk/controller/command_limiter.hpp"
#include "cpwalk/controller/controller_model.hpp"
#include "cpwalk/controller/delay_line.hpp"
#include "cpwalk/controller/fallback_plan.hpp"
#include "cpwalk/controller/gait_clock.hpp"
#include "cpwalk/controller/push_recovery.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/model/capture_range.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"

using namespace cpwalk;

namespace {

const RobotDescription kRobot;

// ------------------------------------------------------------------------------------------
// model/lipm.hpp: lipm_step is eq. (3), i.e. the exact solution of eq. (1) over T.

TEST(LipmStep, IsTheExactSolutionOverOneSamplePerAxis) {
  const double omega = kRobot.omega(), T = 0.04;
  const LipmDiscrete d = discretize_lipm(omega, T);
  const Vec2 c(0.01, -0.02), xi(0.05, 0.03), p(0.02, 0.01);
  const LipmPlanarState next = lipm_step(d, c, xi, p);
  for (int h = 0; h < 2; ++h) {
    const Vec2 exact = lipm_propagate(omega, Vec2(c(h), xi(h)), p(h), T);
    EXPECT_NEAR(next.com(h), exact(0), 1e-15);
    EXPECT_NEAR(next.cp(h), exact(1), 1e-15);
  }
  // A CP on the ZMP stays there (eq. 1).
  EXPECT_NEAR((lipm_step(d, p, p, p).cp - p).norm(), 0.0, 1e-16);
}

// ------------------------------------------------------------------------------------------
// model/capture_range.hpp

TEST(CaptureRange, OneStepIsTheClosedForm) {
  const double omega = kRobot.omega(), Tsp = 0.64, wmin = 0.155, wmax = 0.2;
  const double q = std::exp(-omega * Tsp);
  const LateralCaptureRange r =
      lateral_capture_range(omega, Tsp, wmin, wmax, kRobot.sole_polygon, 1);
  const double half_width = 0.036;  // the sole's reach along ±y
  for (int side = 0; side < 2; ++side) {
    // d_1 = r + ℓ e^{−ωT}: outwards the next step goes inwards by min_width at least, inwards the
    // step goes outwards by max_width at most.
    EXPECT_NEAR(r.outward[side], half_width - wmin * q, 1e-15) << side;
    EXPECT_NEAR(r.inward[side], half_width + wmax * q, 1e-15) << side;
  }
  // No step: the sole itself.
  const LateralCaptureRange r0 =
      lateral_capture_range(omega, Tsp, wmin, wmax, kRobot.sole_polygon, 0);
  EXPECT_DOUBLE_EQ(r0.outward[0], half_width);
  EXPECT_DOUBLE_EQ(r0.inward[1], half_width);
}

TEST(CaptureRange, ThreeStepsAlternateTheSides) {
  const double omega = kRobot.omega(), Tsp = 0.64, wmin = 0.155, wmax = 0.2, r = 0.036;
  const double q = std::exp(-omega * Tsp);
  const LateralCaptureRange c =
      lateral_capture_range(omega, Tsp, wmin, wmax, kRobot.sole_polygon, 3);
  EXPECT_NEAR(c.outward[0], r - wmin * q + wmax * q * q - wmin * q * q * q, 1e-15);
  EXPECT_NEAR(c.inward[1], r + wmax * q - wmin * q * q + wmax * q * q * q, 1e-15);
}

TEST(CaptureRange, GrowsWithNTowardsTheGeometricLimit) {
  CapturabilityInput in;
  in.omega = kRobot.omega();
  in.cop_reach = 0.08;
  in.first_step_reach = in.next_step_reach = 0.15;  // forward: every step helps
  in.time_left = in.step_duration = 0.64;
  const double q = std::exp(-in.omega * in.step_duration);
  double last = -1.0;
  for (int n = 0; n <= 12; ++n) {
    in.steps = n;
    const double d = n_step_capture_offset(in);
    EXPECT_GT(d, last) << n;
    last = d;
  }
  EXPECT_NEAR(last, 0.08 + 0.15 * q / (1.0 - q), 1e-9);
}

TEST(ControllerModel, DerivesTheCycleConstantsOnce) {
  const WalkingControllerSettings s;
  const ControllerModel m(s, kRobot);
  EXPECT_EQ(m.samples_per_step, s.samples_per_step());
  EXPECT_DOUBLE_EQ(m.cp_growth, std::exp(kRobot.omega() * s.sampling_time));
  const LateralCaptureRange c = lateral_capture_range(
      kRobot.omega(), s.step_duration, s.step_bounds.min_width, s.step_bounds.max_width,
      kRobot.sole_polygon, kPushRecoveryCaptureSteps);
  EXPECT_EQ(m.capture.outward, c.outward);
  EXPECT_EQ(m.capture.inward, c.inward);
  WalkingControllerSettings bad;
  bad.step_duration = -1.0;
  EXPECT_THROW(ControllerModel(bad, kRobot), ConfigError);
}

// ------------------------------------------------------------------------------------------
// GaitClock

TEST(GaitClock, SwitchesSupportAfterSamplesPerStepCycles) {
  const int ns = 16;
  GaitClock clock(ns);
  EXPECT_FALSE(clock.stepping());
  clock.start_stepping(/*left_swings_first=*/true);
  EXPECT_TRUE(clock.ds());
  EXPECT_EQ(clock.first_stance(), Support::kRight);
  EXPECT_EQ(clock.step_id(), 1);
  const auto feet = clock.horizon_feet(4);
  EXPECT_EQ(feet[0], Support::kDouble);
  EXPECT_EQ(feet[1], Support::kRight);
  EXPECT_EQ(feet[2], Support::kLeft);
  EXPECT_EQ(feet[3], Support::kRight);
  Support expected = Support::kRight;
  for (int step = 0; step < 4; ++step) {
    for (int k = 0; k < ns; ++k) {
      EXPECT_FALSE(clock.switch_due());
      EXPECT_EQ(clock.touchdown_at_cycle_end(), !clock.ds() && k == ns - 1);
      clock.advance();
    }
    ASSERT_TRUE(clock.switch_due());
    clock.switch_support();
    EXPECT_EQ(clock.support(), expected);
    EXPECT_EQ(clock.sample(), 0);
    EXPECT_EQ(clock.step_id(), step + 2);
    expected = other_foot(expected);
  }
}

TEST(GaitClock, ALateTouchdownWaitsAtMostLateMaxCycles) {
  const int ns = 16, late_max = 3;
  const double T = 0.04;
  GaitClock clock(ns);
  clock.start_stepping(false);
  for (int k = 0; k < ns; ++k) clock.advance();
  clock.switch_support();  // single support on the left
  for (int k = 0; k < ns; ++k) {
    EXPECT_FALSE(clock.apply_contact(SwingContact::kNoContact, T, 0.0, late_max));
    clock.advance();
  }
  int waited = 0;
  while (true) {
    clock.apply_contact(SwingContact::kNoContact, T, 0.0, late_max);
    if (clock.switch_due()) break;
    ++waited;
    EXPECT_EQ(clock.sample(), ns - 1);  // the last sample again
    clock.advance();
    ASSERT_LE(waited, late_max);
  }
  EXPECT_EQ(waited, late_max);
  EXPECT_EQ(clock.late_wait(), late_max);
  clock.switch_support();
  EXPECT_EQ(clock.late_wait(), 0);
}

TEST(GaitClock, EarlyContactIsReportedOnlyInTheWindow) {
  const int ns = 16;
  const double T = 0.04, window = 0.08;  // the last two cycles
  GaitClock clock(ns);
  clock.start_stepping(false);
  for (int k = 0; k < ns; ++k) clock.advance();
  clock.switch_support();
  for (int k = 0; k < ns; ++k) {
    const bool early = clock.apply_contact(SwingContact::kLoaded, T, window, 0);
    EXPECT_EQ(early, (ns - k) * T <= window + 1e-9) << k;
    clock.advance();
  }
  // Unknown contact (the ideal robot): never.
  EXPECT_FALSE(clock.apply_contact(SwingContact::kUnknown, T, window, 5));
}

TEST(GaitClock, ALoadedFootInTheSwitchWindowEndsTheStep) {
  // Touch-down from measured contact: in the window the step ends at the contact; before it, or
  // with the foot not loaded, the plan rules.
  const int ns = 16;
  const double T = 0.04, window = 0.12;  // the last three cycles
  for (int land = 0; land < ns; ++land) {
    GaitClock clock(ns);
    clock.start_stepping(false);
    for (int k = 0; k < ns; ++k) clock.advance();
    clock.switch_support();
    const long step = clock.step_id();
    int k = 0;
    for (; k < ns; ++k) {
      const SwingContact c = k >= land ? SwingContact::kLoaded : SwingContact::kTouching;
      EXPECT_FALSE(clock.apply_contact(c, T, 0.0, 0, window));
      if (clock.switch_due()) break;
      EXPECT_FALSE(clock.switched_on_contact());
      clock.advance();
    }
    const int expected = std::max(land, ns - 3);  // the first cycle in the window, loaded
    EXPECT_EQ(k, expected < ns ? expected : ns) << land;
    EXPECT_TRUE(clock.switch_due());
    EXPECT_EQ(clock.switched_on_contact(), k < ns) << land;
    clock.switch_support();
    EXPECT_EQ(clock.step_id(), step + 1);
    EXPECT_EQ(clock.sample(), 0);
    EXPECT_EQ(clock.support(), Support::kRight);
  }
  // Unknown contact (the ideal robot) and double support: never.
  GaitClock clock(ns);
  clock.start_stepping(false);
  for (int k = 0; k < ns - 1; ++k) clock.advance();
  clock.apply_contact(SwingContact::kLoaded, T, 0.0, 0, window);
  EXPECT_FALSE(clock.switch_due()) << "double support";
  clock.advance();
  clock.switch_support();
  for (int k = 0; k < ns - 1; ++k) clock.advance();
  clock.apply_contact(SwingContact::kUnknown, T, 0.0, 0, window);
  EXPECT_FALSE(clock.switch_due());
  EXPECT_FALSE(clock.switched_on_contact());
}

TEST(GaitClock, AnExtendedStepRepeatsItsLastSample) {
  const int ns = 4;
  GaitClock clock(ns);
  clock.start_stepping(false);
  for (int k = 0; k < ns; ++k) clock.advance();
  clock.switch_support();
  for (int k = 0; k < ns - 1; ++k) clock.advance();
  ASSERT_TRUE(clock.touchdown_at_cycle_end());
  clock.extend_step();
  EXPECT_FALSE(clock.touchdown_at_cycle_end());
  clock.advance();
  EXPECT_TRUE(clock.touchdown_at_cycle_end());
  EXPECT_EQ(clock.extend_wait(), 1);
  clock.advance();
  clock.switch_support();
  EXPECT_EQ(clock.extend_wait(), 0);
}

TEST(GaitClock, TimingAdaptationSetsTheCyclesLeft) {
  // docs/formulation.md, "Step timing": the step ends after the chosen cycles, the horizon's
  // layout is that of phase n_s − cycles, and elapsed() counts the cycles since lift-off.
  const int ns = 8;
  GaitClock clock(ns);
  clock.start_stepping(false);
  for (int k = 0; k < ns; ++k) clock.advance();
  clock.switch_support();
  EXPECT_EQ(clock.elapsed(), 0);
  EXPECT_EQ(clock.cycles_left(), ns);
  clock.advance();
  clock.set_cycles_left(3);  // earlier: the step lasts 1 + 3 cycles
  EXPECT_EQ(clock.layout(4, 0.04).elapsed, ns - 3);
  EXPECT_EQ(clock.elapsed(), 1);
  int cycles = 0;
  while (!clock.touchdown_at_cycle_end()) {
    clock.advance();
    ++cycles;
  }
  EXPECT_EQ(cycles, 2);
  clock.set_cycles_left(2);  // later, at what was the last cycle
  EXPECT_FALSE(clock.touchdown_at_cycle_end());
  clock.advance();
  EXPECT_TRUE(clock.touchdown_at_cycle_end());
  EXPECT_EQ(clock.elapsed(), 4);
  clock.advance();
  EXPECT_TRUE(clock.switch_due());
  clock.switch_support();
  EXPECT_EQ(clock.elapsed(), 0);
}

// ------------------------------------------------------------------------------------------
// DelayLine

TEST(DelayLine, PredictsTheLipmStateForwardExactly) {
  const double omega = kRobot.omega(), T = 0.04;
  const LipmDiscrete lipm = discretize_lipm(omega, T);
  DelayLine line;
  const Vec2 zmps[3] = {{0.01, 0.02}, {0.03, -0.01}, {0.05, 0.0}};
  for (const Vec2& p : zmps) line.push(p);
  EXPECT_EQ(line.size(), 3);
  EXPECT_EQ(line.zmp(0), zmps[2]);
  const Vec2 c0(0.0, 0.01), xi0(0.04, -0.02);
  // Two cycles: the two newest ZMPs, oldest first, through the closed form of eq. (1).
  Vec2 c = c0, xi = xi0;
  EXPECT_EQ(line.predict(lipm, 2, c, xi), 2);
  for (int h = 0; h < 2; ++h) {
    Vec2 x(c0(h), xi0(h));
    x = lipm_propagate(omega, x, zmps[1](h), T);
    x = lipm_propagate(omega, x, zmps[2](h), T);
    EXPECT_NEAR(c(h), x(0), 1e-14);
    EXPECT_NEAR(xi(h), x(1), 1e-14);
  }
  // More cycles than held: only those held; none: unchanged.
  Vec2 c5 = c0, xi5 = xi0;
  EXPECT_EQ(line.predict(lipm, 5, c5, xi5), 3);
  Vec2 cn = c0, xin = xi0;
  EXPECT_EQ(line.predict(lipm, 0, cn, xin), 0);
  EXPECT_EQ(cn, c0);
  EXPECT_EQ(xin, xi0);
}

TEST(DelayLine, KeepsTheLastKMaxDelayCompensation) {
  DelayLine line;
  for (int k = 0; k < kMaxDelayCompensation + 3; ++k) line.push(Vec2(k, 0));
  EXPECT_EQ(line.size(), kMaxDelayCompensation);
  for (int a = 0; a < kMaxDelayCompensation; ++a)
    EXPECT_EQ(line.zmp(a).x(), kMaxDelayCompensation + 2 - a);
}

// ------------------------------------------------------------------------------------------
// FallbackPlan

TranslationMpcResult ramp_plan(int n) {
  TranslationMpcResult r;
  r.samples = n;
  for (VecX* v : {&r.zmp_x, &r.zmp_y, &r.com_x, &r.com_y, &r.cp_x, &r.cp_y}) v->setZero(n);
  for (int i = 0; i < n; ++i) {
    r.zmp_x(i) = i;
    r.com_y(i) = 10 + i;
    r.cp_x(i) = 20 + i;
  }
  return r;
}

TEST(FallbackPlan, ShiftsThePlanThenAgesOutAfterKMaxPlanAge) {
  const LipmDiscrete lipm = discretize_lipm(kRobot.omega(), 0.04);
  FallbackPlan plan(64);
  plan.keep(ramp_plan(64));
  const Polygon2 support = place_polygon(kRobot.sole_polygon, Pose2{});
  FallbackReference ref;
  for (int k = 1; k <= FallbackPlan::kMaxPlanAge; ++k) {
    ASSERT_EQ(plan.next(lipm, &support, Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), ref),
              FallbackRung::kShiftedPlan);
    EXPECT_EQ(ref.zmp.x(), k);
    EXPECT_EQ(ref.com.y(), 10 + k);
    EXPECT_EQ(ref.cp.x(), 20 + k);
  }
  // Aged out: the point of the support closest to the CP, then one LIPM step under it.
  const Vec2 c(0.05, 0.0), xi(0.3, 0.0);
  ASSERT_EQ(plan.next(lipm, &support, c, xi, Vec2::Zero(), ref), FallbackRung::kCapturePoint);
  EXPECT_NEAR(ref.zmp.x(), 0.08, 1e-12);  // the sole's front edge
  EXPECT_EQ(ref.cp, lipm_step(lipm, c, xi, ref.zmp).cp);
  // No usable state: the last ZMP held, the rest untouched.
  const Vec2 last(0.01, 0.02), cp_before = ref.cp;
  ASSERT_EQ(plan.next(lipm, nullptr, c, xi, last, ref), FallbackRung::kHoldZmp);
  EXPECT_EQ(ref.zmp, last);
  EXPECT_EQ(ref.cp, cp_before);
  // A new plan starts again at age 0; a short one ages out by its length.
  plan.keep(ramp_plan(3));
  EXPECT_EQ(plan.age(), 0);
  EXPECT_EQ(plan.next(lipm, &support, c, xi, last, ref), FallbackRung::kShiftedPlan);
  EXPECT_EQ(plan.next(lipm, &support, c, xi, last, ref), FallbackRung::kShiftedPlan);
  EXPECT_EQ(plan.next(lipm, &support, c, xi, last, ref), FallbackRung::kCapturePoint);
  plan.clear();
  EXPECT_EQ(plan.length(), 0);
}

// ------------------------------------------------------------------------------------------
// PushRecovery

TEST(PushRecovery, TriggersAtTheThresholdAndStaysOnForItsTime) {
  WalkingControllerSettings s;
  s.push_recovery_trigger = 0.01;
  s.push_recovery_time = 1.28;
  PushRecovery pr;
  // No prediction yet: no error.
  EXPECT_EQ(pr.measure(Vec2(1.0, 1.0), 0.0, s), 0.0);
  EXPECT_FALSE(pr.active(true, 0.0));
  pr.predict(Vec2(0.1, 0.0), true);
  EXPECT_NEAR(pr.measure(Vec2(0.109, 0.0), 1.0, s), 0.009, 1e-15);  // below: off
  EXPECT_FALSE(pr.active(true, 1.0));
  EXPECT_FALSE(pr.fresh(s));
  EXPECT_NEAR(pr.measure(Vec2(0.1, 0.011), 2.0, s), 0.011, 1e-15);  // above: on
  EXPECT_TRUE(pr.fresh(s));
  EXPECT_TRUE(pr.active(true, 2.0));
  EXPECT_TRUE(pr.active(true, 2.0 + 1.28));
  EXPECT_FALSE(pr.active(true, 2.0 + 1.28 + 1e-9));
  EXPECT_FALSE(pr.active(false, 2.0));  // only while stepping
  // A small error later keeps the end of the recovery.
  pr.measure(Vec2(0.1, 0.0), 2.5, s);
  EXPECT_DOUBLE_EQ(pr.recovery_until(), 2.0 + 1.28);
  // Trigger 0: the paper's controller, never on.
  s.push_recovery_trigger = 0.0;
  PushRecovery off;
  off.predict(Vec2::Zero(), true);
  off.measure(Vec2(1.0, 0.0), 0.0, s);
  EXPECT_FALSE(off.active(true, 0.0));
  // A non-finite difference is no measurement.
  PushRecovery nan;
  nan.predict(Vec2::Zero(), true);
  EXPECT_EQ(nan.measure(Vec2(std::nan(""), 0.0), 0.0, s), 0.0);
}

TEST(PushRecovery, ExtendsOnlyWhenWaitingTakesTheCpNoFartherOutside) {
  const WalkingControllerSettings s;
  const ControllerModel m(s, kRobot);
  const Pose2 landing{0.0, 0.1, 0.0};  // a left foot
  const double out = m.capture.outward[0];
  EXPECT_EQ(outside_capture_range(m.capture, landing, true, Vec2(0.0, 0.1)), 0.0);
  EXPECT_NEAR(outside_capture_range(m.capture, landing, true, Vec2(0.0, 0.1 + out + 0.02)), 0.02,
              1e-12);
  PushRecovery pr;
  StepExtensionQuery q;
  q.landing = landing;
  q.landing_left = true;
  // The CP outside, outwards, and the ZMP farther out still: waiting brings it back in.
  q.cp_end = Vec2(0.0, 0.1 + out + 0.02);
  q.zmp = Vec2(0.0, 0.1 + out + 0.05);
  EXPECT_TRUE(pr.should_extend(m, q));
  // The ZMP inside: the CP runs farther out while the step waits.
  q.zmp = Vec2(0.0, 0.1);
  EXPECT_FALSE(pr.should_extend(m, q));
  // The CP inside and the step neither pushed nor held back: no reason to wait.
  q.cp_end = q.zmp = Vec2(0.0, 0.1);
  EXPECT_FALSE(pr.should_extend(m, q));
  // Held back by the reach box, waiting harmless: wait.
  q.reach_binding = true;
  EXPECT_TRUE(pr.should_extend(m, q));
}

// ------------------------------------------------------------------------------------------
// CommandLimiter

TEST(CommandLimiter, ClipsThenRateLimits) {
  VelocityLimits l;
  l.vx = 0.2;
  l.ax = 0.25;
  const double T = 0.04;
  CommandLimiter lim;
  bool sat = false;
  VelocityCommand c = lim.limit({1.0, 0.0, 0.0}, l, T, sat);
  EXPECT_TRUE(sat);
  EXPECT_NEAR(c.vx, 0.25 * T, 1e-15);
  for (int k = 0; k < 100; ++k) c = lim.limit({1.0, 0.0, 0.0}, l, T, sat);
  EXPECT_DOUBLE_EQ(c.vx, 0.2);
  EXPECT_TRUE(sat);
  lim.limit({0.2, 0.0, 0.0}, l, T, sat);
  EXPECT_FALSE(sat);
  EXPECT_EQ(lim.applied().vx, 0.2);
}

// ------------------------------------------------------------------------------------------
// TranslationMpcResult::step1_bound: what holds Δf_1 at the optimum.

TEST(TranslationMpcStep1Bound, ReportsTheReachBoxOnlyWhenItBinds) {
  MpcSettings s;
  TranslationMpc mpc(s, kRobot);
  const int N = s.horizon_samples();
  std::vector<double> trunk(N + 1, 0.0);
  TranslationMpcInput in;
  in.layout = HorizonLayout{s.samples_per_step(), s.steps_in_horizon, 0, s.sampling_time};
  in.f0 = Vec2(0.0, 0.05);
  in.com = in.cp = in.previous_zmp = in.f0;
  for (int q = 0; q < s.steps_in_horizon; ++q)
    in.feet[q] = q % 2 == 0 ? Support::kLeft : Support::kRight;
  in.region0 = mpc.sole_region();
  in.trunk_yaw = trunk.data();
  in.velocity_ref = Vec2(0.2, 0.0);  // wants long forward steps
  // No reach box: the step bounds (or nothing) hold Δf_1.
  const TranslationMpcResult& free = mpc.solve(in);
  ASSERT_EQ(free.status, qp::QpStatus::kOptimal);
  EXPECT_FALSE(free.step1_reach_bound());
  // A reach box that stops the step short in x.
  in.step1_lo = Vec2(-0.02, -0.3);
  in.step1_hi = Vec2(0.02, 0.0);
  const TranslationMpcResult& held = mpc.solve(in);
  ASSERT_EQ(held.status, qp::QpStatus::kOptimal);
  EXPECT_EQ(held.step1_bound[0], Step1Bound::kReach);
  EXPECT_TRUE(held.step1_reach_bound());
  // Fixed.
  in.step1_fixed = true;
  in.step1_value = Vec2(0.05, -0.17);
  const TranslationMpcResult& fixed = mpc.solve(in);
  ASSERT_EQ(fixed.status, qp::QpStatus::kOptimal);
  EXPECT_EQ(fixed.step1_bound[0], Step1Bound::kFixed);
  EXPECT_FALSE(fixed.step1_reach_bound());
}

}  // namespace
