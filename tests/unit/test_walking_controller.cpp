// WalkingController: construction errors, standing and gait initiation, command saturation, bad
// input inside the cycle (statuses, never NaN), the fallback ladder, and the outputs' contract.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

using namespace cpwalk;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

void expect_finite(const ControllerOutput& o) {
  const double vals[] = {o.zmp_ref.x(),
                         o.zmp_ref.y(),
                         o.com_ref.x(),
                         o.com_ref.y(),
                         o.com_ref.z(),
                         o.cp_ref.x(),
                         o.cp_ref.y(),
                         o.com_velocity_ref.x(),
                         o.com_velocity_ref.y(),
                         o.yaw_ref,
                         o.yaw_rate_ref,
                         o.landing.x,
                         o.landing.y,
                         o.landing.yaw,
                         o.swing.position.x(),
                         o.swing.position.y(),
                         o.swing.position.z(),
                         o.swing.velocity.x(),
                         o.swing.acceleration.x(),
                         o.phase};
  for (double v : vals) ASSERT_TRUE(std::isfinite(v));
}

std::string error_of(const WalkingControllerSettings& s, const RobotDescription& r = {}) {
  try {
    WalkingController c(s, r);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WalkingController, ConstructorNamesTheBadField) {
  WalkingControllerSettings s;
  s.step_duration = 0.5;  // not a multiple of T = 0.04
  EXPECT_NE(error_of(s).find("step_duration"), std::string::npos) << error_of(s);
  s = {};
  s.sampling_time = -0.04;
  EXPECT_NE(error_of(s).find("sampling_time"), std::string::npos);
  s = {};
  s.weights.cp_tracking = kNan;
  EXPECT_NE(error_of(s).find("cp_tracking"), std::string::npos);
  s = {};
  s.step_bounds.min_width = 0.3;  // above max_width
  EXPECT_NE(error_of(s).find("width"), std::string::npos);
  s = {};
  // The keep-out of eq. (27a) at the largest relative yaw must stay below max_width: with a
  // 0.1 m clearance it is 0.1085 + 0.1 m > 0.2 m.
  s.step_bounds.sole_clearance = 0.1;
  EXPECT_NE(error_of(s).find("controller.step_bounds.sole_clearance = 0.1: expected a margin"),
            std::string::npos)
      << error_of(s);
  s.step_bounds.sole_clearance = 0.09;  // 0.1985 < 0.2: satisfiable
  EXPECT_EQ(error_of(s), "");
  RobotDescription r;
  r.com_height = 0.0;
  EXPECT_NE(error_of({}, r).find("com_height"), std::string::npos);
  EXPECT_EQ(error_of({}), "");
}

struct Loop {
  explicit Loop(bool rate_limits = true) : cs(settings(rate_limits)) {}
  static WalkingControllerSettings settings(bool rate_limits) {
    WalkingControllerSettings s;
    if (!rate_limits) s.velocity_limits.ax = s.velocity_limits.ay = s.velocity_limits.awz = 0.0;
    return s;
  }
  WalkingControllerSettings cs;
  RobotDescription robot;
  WalkingController ctrl{cs, robot};
  LipmSimulator sim{robot, LipmSimSettings{}};
  int k = 0;
  const ControllerOutput& cycle(VelocityCommand cmd, bool walk = true) {
    ControllerInput in = sim.measure();
    in.time = k++ * cs.sampling_time;
    in.command = cmd;
    in.walk = walk;
    const ControllerOutput& out = ctrl.step(in);
    sim.advance(out, cs.sampling_time);
    return out;
  }
};

TEST(WalkingController, StandsUntilAskedThenInitiatesWithDoubleSupport) {
  Loop L;
  for (int i = 0; i < 20; ++i) {
    const ControllerOutput& o = L.cycle({}, false);
    EXPECT_EQ(o.mode, GaitMode::kStanding);
    EXPECT_EQ(o.support, Support::kDouble);
    expect_finite(o);
  }
  // Asked to step: one double-support step of T_sp, then single support alternating.
  const int n = L.cs.samples_per_step();
  for (int i = 0; i < n; ++i) {
    const ControllerOutput& o = L.cycle({});
    EXPECT_EQ(o.mode, GaitMode::kStepping);
    EXPECT_EQ(o.support, Support::kDouble) << i;
    EXPECT_EQ(o.status, CycleStatus::kOk);
  }
  Support prev = Support::kDouble;
  for (int step = 0; step < 6; ++step) {
    for (int i = 0; i < n; ++i) {
      const ControllerOutput& o = L.cycle({});
      ASSERT_NE(o.support, Support::kDouble);
      if (i == 0) {
        EXPECT_NE(o.support, prev);
        prev = o.support;
      }
      EXPECT_EQ(o.touchdown_at_cycle_end, i == n - 1);
      EXPECT_NEAR(o.phase, static_cast<double>(i) / n, 1e-12);
      expect_finite(o);
    }
  }
  EXPECT_FALSE(L.sim.state().fallen);
}

TEST(WalkingController, FirstSwingFootFollowsTheLateralCommand) {
  Loop left, right;
  const int n = left.cs.samples_per_step();
  for (int i = 0; i <= n; ++i) {
    left.cycle({0, 0.02, 0});
    right.cycle({0, -0.02, 0});
  }
  // After the double-support step, stepping left means standing on the right foot first.
  EXPECT_EQ(left.ctrl.output().support, Support::kRight);
  EXPECT_EQ(right.ctrl.output().support, Support::kLeft);
}

TEST(WalkingController, RateLimitsTheCommandAndReportsIt) {
  Loop L;
  const VelocityLimits& l = L.cs.velocity_limits;
  const double T = L.cs.sampling_time;
  ASSERT_GT(l.ax, 0.0);
  double prev = 0.0;
  for (int i = 0; i < 100; ++i) {
    const ControllerOutput& o = L.cycle({0.2, 0, 0});
    EXPECT_LE(o.command.vx - prev, l.ax * T + 1e-12);
    EXPECT_EQ(o.command_saturated, o.command.vx != 0.2);
    prev = o.command.vx;
  }
  EXPECT_DOUBLE_EQ(prev, 0.2);  // reached after 0.2 / ax seconds
  for (int i = 0; i < 3; ++i) L.cycle({0.0, 0, -0.3});
  EXPECT_NEAR(L.ctrl.output().command.vx, 0.2 - 3 * l.ax * T, 1e-12);
  EXPECT_NEAR(L.ctrl.output().command.wz, -3 * l.awz * T, 1e-12);
}

TEST(WalkingController, SaturatesCommandsAndReportsIt) {
  Loop L(/*rate_limits=*/false);
  const ControllerOutput& o = L.cycle({1.0, -1.0, 2.0});
  EXPECT_TRUE(o.command_saturated);
  EXPECT_DOUBLE_EQ(o.command.vx, L.cs.velocity_limits.vx);
  EXPECT_DOUBLE_EQ(o.command.vy, -L.cs.velocity_limits.vy);
  EXPECT_DOUBLE_EQ(o.command.wz, L.cs.velocity_limits.wz);
  const ControllerOutput& o2 = L.cycle({0.05, 0, 0});
  EXPECT_FALSE(o2.command_saturated);
}

// ControllerInput::command_limit_margin (the full robot's velocity integral with
// `mujoco.velocity_integral.beyond_limits`): the margin raises this cycle's limits, at most to the
// step bounds' speeds; without it a command at its limit stays there.
TEST(WalkingController, ACommandLimitMarginPassesTheLimitUpToTheStepBound) {
  Loop L(/*rate_limits=*/false);
  const VelocityLimits& l = L.cs.velocity_limits;
  const StepBounds& b = L.cs.step_bounds;
  const double bound_x = std::min(b.max_forward, b.max_backward) / L.cs.step_duration;
  ASSERT_LT(l.vx + 0.005, bound_x);  // room between the limit and the step bound
  EXPECT_DOUBLE_EQ(L.cycle({l.vx + 0.005, 0, 0}).command.vx, l.vx);  // no margin: the limit
  auto with_margin = [&](double vx, double margin) {
    ControllerInput in = L.sim.measure();
    in.time = L.k++ * L.cs.sampling_time;
    in.command = VelocityCommand{vx, 0.0, 0.0};
    in.command_limit_margin = VelocityCommand{margin, 0.0, 0.0};
    const ControllerOutput& out = L.ctrl.step(in);
    L.sim.advance(out, L.cs.sampling_time);
    return out;
  };
  const ControllerOutput& o = with_margin(l.vx + 0.005, 0.005);
  EXPECT_NEAR(o.command.vx, l.vx + 0.005, 1e-12);  // within limit + margin: passed
  EXPECT_FALSE(o.command_saturated);
  const ControllerOutput& o2 = with_margin(1.0, 0.5);  // a margin beyond the step bound
  EXPECT_NEAR(o2.command.vx, bound_x, 1e-12);
  EXPECT_TRUE(o2.command_saturated);
  // The other components: vy by the step widths, wz by max_turn; a negative margin counts by
  // its magnitude; a zero margin is the limits themselves.
  const VelocityLimits m = command_limits_with_margin(L.cs, VelocityCommand{0.0, -1.0, 1.0});
  EXPECT_DOUBLE_EQ(m.vx, l.vx);
  EXPECT_NEAR(m.vy, std::max(l.vy, (b.max_width - b.min_width) / (2.0 * L.cs.step_duration)),
              1e-12);
  EXPECT_NEAR(m.wz, std::max(l.wz, b.max_turn / L.cs.step_duration), 1e-12);
  EXPECT_EQ(command_limits_with_margin(L.cs, VelocityCommand{0.0, 0.0, 0.0}), l);
}

TEST(WalkingController, BadInputGivesStatusAndFiniteOutputs) {
  Loop L;
  for (int i = 0; i < 60; ++i) L.cycle({0.05, 0, 0});
  const Vec2 last_zmp = L.ctrl.output().zmp_ref;
  struct Case {
    const char* what;
    void (*spoil)(ControllerInput&);
  };
  const Case cases[] = {
      {"NaN command", [](ControllerInput& in) { in.command.vx = kNan; }},
      {"inf yaw rate command", [](ControllerInput& in) { in.command.wz = kInfinity; }},
      {"NaN CoM", [](ControllerInput& in) { in.com.x() = kNan; }},
      {"inf CoM velocity", [](ControllerInput& in) { in.com_velocity.y() = -kInfinity; }},
      {"NaN yaw", [](ControllerInput& in) { in.yaw = kNan; }},
      {"NaN foot", [](ControllerInput& in) { in.left_foot.y = kNan; }},
      {"feet 10 m apart", [](ControllerInput& in) { in.right_foot.x += 10.0; }},
      {"NaN time", [](ControllerInput& in) { in.time = kNan; }},
  };
  for (const Case& c : cases) {
    ControllerInput in = L.sim.measure();
    in.time = L.k * L.cs.sampling_time;
    in.command = {0.05, 0, 0};
    c.spoil(in);
    const ControllerOutput& o = L.ctrl.step(in);
    EXPECT_EQ(o.status, CycleStatus::kInvalidInput) << c.what;
    expect_finite(o);
    EXPECT_LT((o.zmp_ref - last_zmp).norm(), 0.2) << c.what << ": not the last safe plan";
  }
  // Valid input again: back to normal operation.
  for (int i = 0; i < 3; ++i) L.cycle({0.05, 0, 0});
  EXPECT_EQ(L.ctrl.output().status, CycleStatus::kOk);
}

TEST(WalkingController, FallbackLadderWhenTheQpFails) {
  // Walk, then starve the QPs (one active-set change, no warm start) right after a push that
  // activates many constraints: each cycle whose QP fails uses the previous plan shifted (at
  // most 5 cycles in a row), then the ZMP closest to the CP; outputs stay finite; a cycle whose
  // QPs succeed is ok; restoring the settings restores normal operation.
  Loop L;
  for (int i = 0; i < 56; ++i) L.cycle({0.05, 0, 0});
  ASSERT_EQ(L.ctrl.output().status, CycleStatus::kOk);
  qp::QpSettings starved = L.cs.qp;
  starved.max_iterations = 1;
  starved.warm_start = false;
  L.ctrl.set_qp_settings(starved);
  L.sim.add_impulse(L.k * L.cs.sampling_time, Vec2(8.0, 0.0));
  int run = 0, previous_plan = 0, capture = 0;
  for (int i = 0; i < 24; ++i) {
    const ControllerOutput& o = L.cycle({0.05, 0, 0});
    expect_finite(o);
    const bool solved = o.translation_status == qp::QpStatus::kOptimal &&
                        o.orientation_status == qp::QpStatus::kOptimal;
    if (solved) {
      EXPECT_EQ(o.status, CycleStatus::kOk);
      run = 0;
      continue;
    }
    ++run;
    EXPECT_EQ(o.status,
              run <= 5 ? CycleStatus::kFallbackPreviousPlan : CycleStatus::kFallbackCapture)
        << "failure " << run << " in a row";
    previous_plan += o.status == CycleStatus::kFallbackPreviousPlan;
    capture += o.status == CycleStatus::kFallbackCapture;
  }
  EXPECT_GT(previous_plan, 0);
  EXPECT_GT(capture, 0) << "the starved QPs never failed 6 times in a row";
  L.ctrl.set_qp_settings(L.cs.qp);
  L.cycle({0.05, 0, 0});
  EXPECT_EQ(L.cycle({0.05, 0, 0}).status, CycleStatus::kOk);
  qp::QpSettings bad = L.cs.qp;
  bad.max_iterations = -1;
  EXPECT_THROW(L.ctrl.set_qp_settings(bad), ConfigError);
}

TEST(WalkingController, LandingPoseAndSwingFootContract) {
  Loop L;
  const int n = L.cs.samples_per_step();
  for (int i = 0; i < 3 * n; ++i) L.cycle({0.1, 0, 0});
  // Through a single-support step: the swing foot is at the apex at mid-step and on the ground
  // at the landing pose at touch-down; the landing is frozen in the last cycles.
  Pose2 frozen;
  for (int i = 0; i < n; ++i) {
    const ControllerOutput& o = L.cycle({0.1, 0, 0});
    ASSERT_NE(o.support, Support::kDouble);
    if (i == n / 2) EXPECT_NEAR(o.swing.position.z(), L.cs.swing_apex, 1e-9);
    const double left = (n - i) * L.cs.sampling_time;
    if (left <= L.cs.landing_freeze_time + 1e-9) {
      if (left > L.cs.landing_freeze_time - L.cs.sampling_time + 1e-9) frozen = o.landing;
      EXPECT_NEAR(o.landing.x, frozen.x, 1e-12);
      EXPECT_NEAR(o.landing.y, frozen.y, 1e-12);
    }
    if (i == n - 1) {
      const SwingFootState end = o.swing_trajectory.evaluate(o.swing_trajectory.t_end());
      EXPECT_NEAR(end.position.x(), o.landing.x, 1e-9);
      EXPECT_NEAR(end.position.y(), o.landing.y, 1e-9);
      EXPECT_NEAR(end.position.z(), 0.0, 1e-12);
      EXPECT_NEAR(end.velocity.norm(), 0.0, 1e-9);
    }
  }
}

}  // namespace

// A plant that reports its yaws wrapped to (−π, π] (a real robot's estimator does) gives the same
// plan, modulo 2π, as one that reports them continuous: turning past ±π changes nothing. (Before
// the unwrap, the stance foot's yaw jumped by 2π at the crossing and the orientation QP turned
// the robot back: the full robot fell at 16–18 s walking 0.05 m/s turning 0.2 rad/s.)
TEST(WalkingController, YawsInAnotherBranchOfTwoPiGiveTheSamePlan) {
  Loop L;
  WalkingController wrapped_ctrl{L.cs, L.robot};
  const VelocityCommand cmd{0.05, 0.0, 0.3};
  int crossings = 0;
  double last_in_yaw = 0.0;
  for (int i = 0; i < 600; ++i) {  // 24 s at 0.3 rad/s: past π and 2π
    ControllerInput in = L.sim.measure();
    in.time = L.k++ * L.cs.sampling_time;
    in.command = cmd;
    ControllerInput w = in;
    w.yaw = wrap_angle(in.yaw);
    w.left_foot.yaw = wrap_angle(in.left_foot.yaw) + 2.0 * std::numbers::pi;  // another branch
    w.right_foot.yaw = wrap_angle(in.right_foot.yaw);
    if (i > 0 && std::abs(w.yaw - last_in_yaw) > std::numbers::pi) ++crossings;
    last_in_yaw = w.yaw;
    const ControllerOutput& b = wrapped_ctrl.step(w);
    const ControllerOutput& a = L.ctrl.step(in);
    ASSERT_EQ(b.status, a.status) << "t " << in.time;
    ASSERT_NEAR(wrap_angle(b.yaw_ref - a.yaw_ref), 0.0, 1e-6) << "t " << in.time;
    ASSERT_NEAR(wrap_angle(b.landing.yaw - a.landing.yaw), 0.0, 1e-6) << "t " << in.time;
    ASSERT_LT((b.zmp_ref - a.zmp_ref).norm(), 1e-6) << "t " << in.time;
    ASSERT_LT((b.landing.position() - a.landing.position()).norm(), 1e-6) << "t " << in.time;
    L.sim.advance(a, L.cs.sampling_time);
  }
  EXPECT_GE(crossings, 1);  // the wrapped yaw did jump by 2π
  EXPECT_GT(L.sim.measure().yaw, 1.5 * std::numbers::pi);
  EXPECT_FALSE(L.sim.state().fallen);
}
