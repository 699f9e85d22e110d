// Validation of the walking controller's settings (controller/settings.hpp).

#include "cpwalk/controller/settings.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"

namespace cpwalk {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlack = 1e-12;  // absorbs rounding in products such as vx · T_sp

/// Shortest text that reads back to v ("0.04", not "0.040000000000000001").
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void positive(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail_field(field, num(v), "a finite number > 0");
}

void nonnegative(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail_field(field, num(v), "a finite number >= 0");
}

/// A cost weight in [kMinWeight, kMaxWeight] (or 0 when `zero_ok`).
void weight(std::string_view field, double v, bool zero_ok = false) {
  if (zero_ok && v == 0.0) return;
  if (!std::isfinite(v) || !(v >= kMinWeight) || !(v <= kMaxWeight))
    fail_field(field, num(v),
               std::string(zero_ok ? "0 or " : "") + "a number in [" + num(kMinWeight) + ", " +
                   num(kMaxWeight) + "]");
}

template <class F>
void prefixed(const char* prefix, F&& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(prefix) + e.what());
  }
}

void at_most(std::string_view field, double v, std::string_view product, double lhs,
             std::string_view bound_name, double bound) {
  if (!(lhs <= bound * (1.0 + kSlack) + kSlack))
    fail_field(field, num(v),
               std::string(product) + " (" + num(lhs) + ") <= " + std::string(bound_name) + " (" +
                   num(bound) + ") so that the command is reachable by the step bounds");
}

}  // namespace

// One check for every user of QpSettings (qp::validate_settings, src/qp/dense_qp.cpp), so that
// settings that validate always construct the solvers (docs/robustness.md F4).
void validate_qp_settings(const qp::QpSettings& s) { qp::validate_settings(s); }

int WalkingControllerSettings::samples_per_step() const {
  return static_cast<int>(std::lround(step_duration / sampling_time));
}

int WalkingControllerSettings::horizon_samples() const {
  return steps_in_horizon * samples_per_step();
}

void WalkingControllerSettings::validate() const {
  // The cost of a cycle (docs/robustness.md F6): at most 1/kMinSamplingTime cycles per second,
  // each with dense QPs of at most kMaxHorizonSamples samples.
  if (!std::isfinite(sampling_time) || !(sampling_time >= kMinSamplingTime) ||
      !(sampling_time <= kMaxSamplingTime))
    fail_field("sampling_time", num(sampling_time),
               "a number in [" + num(kMinSamplingTime) + ", " + num(kMaxSamplingTime) + "] s");
  positive("step_duration", step_duration);
  // With 2 steps the stride-averaged velocity rows (eq. 4, 2·T_sp long) vanish for most of the step
  // and nothing anchors the free end-of-horizon CP: the ideal robot falls (cpwalk bench
  // --horizons).
  require_int_range("steps_in_horizon", steps_in_horizon, 3, 10);
  {
    const double ratio = step_duration / sampling_time;  // finite: both are
    const double whole = std::round(ratio);
    if (whole < 1.0 || std::abs(ratio - whole) > 1e-9 * ratio)
      fail_field("step_duration", num(step_duration),
                 "a whole multiple of sampling_time (" + num(sampling_time) + ")");
    // Before samples_per_step() casts the ratio to int.
    if (whole * steps_in_horizon > kMaxHorizonSamples)
      fail_field("step_duration", num(step_duration),
                 "a horizon of at most " + std::to_string(kMaxHorizonSamples) +
                     " samples: steps_in_horizon (" + std::to_string(steps_in_horizon) +
                     ") * step_duration / sampling_time (" + num(sampling_time) + ") is " +
                     num(whole * steps_in_horizon));
    const double horizon = steps_in_horizon * step_duration;
    if (!(horizon <= kMaxHorizonDuration * (1.0 + kSlack)))
      fail_field("step_duration", num(step_duration),
                 "a horizon of at most " + num(kMaxHorizonDuration) + " s: steps_in_horizon (" +
                     std::to_string(steps_in_horizon) + ") * step_duration is " + num(horizon) +
                     " s");
  }

  // Weights within kMaxWeight / kMinWeight of each other keep both QP Hessians positive definite
  // in floating point (docs/robustness.md F4).
  weight("weights.cp_tracking", weights.cp_tracking);
  weight("weights.com_velocity", weights.com_velocity);
  weight("weights.zmp_variation", weights.zmp_variation);
  weight("weights.yaw_rate", weights.yaw_rate);
  weight("weights.yaw_rate_stride", weights.yaw_rate_stride, true);
  // κ_θ is the only term on the yaw jerks: without it the yaw QP is not strictly convex.
  weight("weights.yaw_jerk", weights.yaw_jerk);
  weight("weights.foot_yaw", weights.foot_yaw);

  const StepBounds& b = step_bounds;
  positive("step_bounds.max_forward", b.max_forward);
  positive("step_bounds.max_backward", b.max_backward);
  positive("step_bounds.min_width", b.min_width);
  positive("step_bounds.max_width", b.max_width);
  if (!(b.min_width < b.max_width))
    fail_field("step_bounds.max_width", num(b.max_width),
               "a number > step_bounds.min_width (" + num(b.min_width) + ")");
  if (!std::isfinite(b.max_turn) || !(b.max_turn > 0.0) || !(b.max_turn <= kPi / 2))
    fail_field("step_bounds.max_turn", num(b.max_turn), "a number in (0, pi/2]");

  const VelocityLimits& l = velocity_limits;
  nonnegative("velocity_limits.vx", l.vx);
  nonnegative("velocity_limits.vy", l.vy);
  nonnegative("velocity_limits.wz", l.wz);
  nonnegative("velocity_limits.ax", l.ax);
  nonnegative("velocity_limits.ay", l.ay);
  nonnegative("velocity_limits.awz", l.awz);
  at_most("velocity_limits.vx", l.vx, "vx * step_duration", l.vx * step_duration,
          "step_bounds.max_forward", b.max_forward);
  at_most("velocity_limits.vx", l.vx, "vx * step_duration", l.vx * step_duration,
          "step_bounds.max_backward", b.max_backward);
  at_most("velocity_limits.vy", l.vy, "vy * 2 * step_duration", l.vy * 2.0 * step_duration,
          "step_bounds.max_width - step_bounds.min_width", b.max_width - b.min_width);
  at_most("velocity_limits.wz", l.wz, "wz * step_duration", l.wz * step_duration,
          "step_bounds.max_turn", b.max_turn);

  nonnegative("cop_margin", cop_margin);
  nonnegative("swing_apex", swing_apex);
  nonnegative("landing_freeze_time", landing_freeze_time);
  if (!(landing_freeze_time < step_duration))
    fail_field("landing_freeze_time", num(landing_freeze_time),
               "a number < step_duration (" + num(step_duration) + ")");
  positive("swing_max_speed", swing_max_speed);
  if (!(early_touchdown_window >= 0.0 && early_touchdown_window <= 0.5 * step_duration))
    fail_field("early_touchdown_window", num(early_touchdown_window),
               "a number in [0, step_duration / 2 (" + num(0.5 * step_duration) + ")]");
  require_int_range("late_touchdown_max_cycles", late_touchdown_max_cycles, 0,
                    kMaxLateTouchdownCycles);
  nonnegative("push_recovery_trigger", push_recovery_trigger);
  nonnegative("push_recovery_time", push_recovery_time);
  require_int_range("push_recovery_extend_cycles", push_recovery_extend_cycles, 0,
                    kMaxPushExtendCycles);
  positive("standing_cp_gain", standing_cp_gain);
  require_int_range("measurement_delay_cycles", measurement_delay_cycles, 0, kMaxDelayCompensation);

  prefixed("qp.", [&] { validate_qp_settings(qp); });
}

void validate_controller_setup(const WalkingControllerSettings& s, const RobotDescription& robot) {
  prefixed("controller.", [&] { s.validate(); });
  prefixed("robot.", [&] { robot.validate(); });

  // ω·T and ω·T·N (docs/robustness.md F5): the discretised LIPM (eq. 3) and the CP prediction
  // over the horizon (eq. 2) stay finite and well conditioned. The robot's values are named: the
  // sampling time has its own bounds.
  const double omega = robot.omega();
  const double wT = omega * s.sampling_time;
  const double wTN = wT * s.horizon_samples();
  if (!std::isfinite(wT) || !(wT >= kMinOmegaSamplingTime) || !(wT <= kMaxOmegaSamplingTime) ||
      !(wTN <= kMaxOmegaHorizon))
    fail_field("robot.com_height", num(robot.com_height),
               "omega * controller.sampling_time in [" + num(kMinOmegaSamplingTime) + ", " +
                   num(kMaxOmegaSamplingTime) + "] and omega * the horizon's duration <= " +
                   num(kMaxOmegaHorizon) + ", omega = sqrt(robot.gravity (" + num(robot.gravity) +
                   ") / robot.com_height): omega * T is " + num(wT) + ", omega * T * N " +
                   num(wTN));

  // The ZMP region of the sole (TranslationMpc): the polygon must make one, and the margin must
  // leave it non-empty.
  const Polygon2 sole = place_polygon(robot.sole_polygon, Pose2{});
  try {
    (void)region_of(sole, Vec2::Zero(), 0.0);
  } catch (const ConfigError&) {
    fail_field("robot.sole_polygon", std::to_string(robot.sole_polygon.size()) + " vertices",
               "a polygon that gives a support region of at most " +
                   std::to_string(SupportRegion::kMax) +
                   " slabs (pairs of parallel edges count once)");
  }
  try {
    (void)region_of(sole, Vec2::Zero(), s.cop_margin);
  } catch (const ConfigError&) {
    fail_field(
        "controller.cop_margin", num(s.cop_margin),
        "a margin that leaves the sole centre inside the sole shrunk by it (robot.sole_polygon)");
  }
}

}  // namespace cpwalk
