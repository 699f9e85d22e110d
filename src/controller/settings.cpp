// Validation of the walking controller's settings (controller/settings.hpp).

#include "cpwalk/controller/settings.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"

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

void at_most(std::string_view field, double v, std::string_view product, double lhs,
             std::string_view bound_name, double bound) {
  if (!(lhs <= bound * (1.0 + kSlack) + kSlack))
    fail_field(field, num(v),
               std::string(product) + " (" + num(lhs) + ") <= " + std::string(bound_name) + " (" +
                   num(bound) + ") so that the command is reachable by the step bounds");
}

}  // namespace

void validate_qp_settings(const qp::QpSettings& s) {
  if (s.max_iterations < 1)
    fail_field("max_iterations", std::to_string(s.max_iterations), "an integer >= 1");
  nonnegative("time_limit", s.time_limit);
  positive("feasibility_tolerance", s.feasibility_tolerance);
  if (!std::isfinite(s.dependency_tolerance) || !(s.dependency_tolerance > 0.0) ||
      !(s.dependency_tolerance < 1.0))
    fail_field("dependency_tolerance", num(s.dependency_tolerance), "a number in (0, 1)");
}

int WalkingControllerSettings::samples_per_step() const {
  return static_cast<int>(std::lround(step_duration / sampling_time));
}

int WalkingControllerSettings::horizon_samples() const {
  return steps_in_horizon * samples_per_step();
}

void WalkingControllerSettings::validate() const {
  positive("sampling_time", sampling_time);
  positive("step_duration", step_duration);
  {
    const double ratio = step_duration / sampling_time;
    const double whole = std::round(ratio);
    if (whole < 1.0 || std::abs(ratio - whole) > 1e-9 * ratio)
      fail_field("step_duration", num(step_duration),
                 "a whole multiple of sampling_time (" + num(sampling_time) + ")");
  }
  // With 2 steps the stride-averaged velocity rows (eq. 4, 2·T_sp long) vanish for most of the step
  // and nothing anchors the free end-of-horizon CP: the ideal robot falls (cpwalk bench
  // --horizons).
  require_int_range("steps_in_horizon", steps_in_horizon, 3, 10);

  positive("weights.cp_tracking", weights.cp_tracking);
  positive("weights.com_velocity", weights.com_velocity);
  positive("weights.zmp_variation", weights.zmp_variation);
  positive("weights.yaw_rate", weights.yaw_rate);
  nonnegative("weights.yaw_rate_stride", weights.yaw_rate_stride);
  // κ_θ is the only term on the yaw jerks: without it the yaw QP is not strictly convex.
  if (!std::isfinite(weights.yaw_jerk) || !(weights.yaw_jerk > 0.0))
    fail_field("weights.yaw_jerk", num(weights.yaw_jerk),
               "a finite number > 0 (the yaw QP is strictly convex only with a yaw-jerk cost)");
  positive("weights.foot_yaw", weights.foot_yaw);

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
  positive("standing_cp_gain", standing_cp_gain);

  try {
    validate_qp_settings(qp);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("qp.") + e.what());
  }
}

}  // namespace cpwalk
