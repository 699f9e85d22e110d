// Validation of the MPCs' settings (settings/mpc_settings.hpp).

#include "cpwalk/settings/mpc_settings.hpp"

#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"

namespace cpwalk {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSlack = 1e-12;  // absorbs rounding in the horizon's duration

/// A cost weight in [kMinWeight, kMaxWeight] (or 0 when `zero_ok`).
void weight(std::string_view field, double v, bool zero_ok = false) {
  if (zero_ok && v == 0.0) return;
  if (!std::isfinite(v) || !(v >= kMinWeight) || !(v <= kMaxWeight))
    fail_field(field, format_number(v),
               std::string(zero_ok ? "0 or " : "") + "a number in [" + format_number(kMinWeight) +
                   ", " + format_number(kMaxWeight) + "]");
}

}  // namespace

int MpcSettings::samples_per_step() const {
  return static_cast<int>(std::lround(step_duration / sampling_time));
}

int MpcSettings::horizon_samples() const { return steps_in_horizon * samples_per_step(); }

int MpcSettings::transfer_samples() const {
  return static_cast<int>(std::lround(double_support_share * samples_per_step()));
}

void MpcSettings::validate() const {
  // The cost of a cycle (docs/robustness.md F6): at most 1/kMinSamplingTime cycles per second,
  // each with dense QPs of at most kMaxHorizonSamples samples.
  if (!std::isfinite(sampling_time) || !(sampling_time >= kMinSamplingTime) ||
      !(sampling_time <= kMaxSamplingTime))
    fail_field("sampling_time", format_number(sampling_time),
               "a number in [" + format_number(kMinSamplingTime) + ", " +
                   format_number(kMaxSamplingTime) + "] s");
  require_positive("step_duration", step_duration);
  require_int_range("steps_in_horizon", steps_in_horizon, kMinSteps, kMaxSteps);
  {
    const double ratio = step_duration / sampling_time;  // finite: both are
    const double whole = std::round(ratio);
    if (whole < 1.0 || std::abs(ratio - whole) > 1e-9 * ratio)
      fail_field("step_duration", format_number(step_duration),
                 "a whole multiple of sampling_time (" + format_number(sampling_time) + ")");
    // Before samples_per_step() casts the ratio to int.
    if (whole * steps_in_horizon > kMaxHorizonSamples)
      fail_field("step_duration", format_number(step_duration),
                 "a horizon of at most " + std::to_string(kMaxHorizonSamples) +
                     " samples: steps_in_horizon (" + std::to_string(steps_in_horizon) +
                     ") * step_duration / sampling_time (" + format_number(sampling_time) +
                     ") is " + format_number(whole * steps_in_horizon));
    const double horizon = steps_in_horizon * step_duration;
    if (!(horizon <= kMaxHorizonDuration * (1.0 + kSlack)))
      fail_field("step_duration", format_number(step_duration),
                 "a horizon of at most " + format_number(kMaxHorizonDuration) +
                     " s: steps_in_horizon (" + std::to_string(steps_in_horizon) +
                     ") * step_duration is " + format_number(horizon) + " s");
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
  require_positive("step_bounds.max_forward", b.max_forward);
  require_positive("step_bounds.max_backward", b.max_backward);
  require_positive("step_bounds.min_width", b.min_width);
  require_positive("step_bounds.max_width", b.max_width);
  if (!(b.min_width < b.max_width))
    fail_field("step_bounds.max_width", format_number(b.max_width),
               "a number > step_bounds.min_width (" + format_number(b.min_width) + ")");
  require_nonnegative("step_bounds.sole_clearance", b.sole_clearance);
  if (!std::isfinite(b.max_turn) || !(b.max_turn > 0.0) || !(b.max_turn <= kPi / 2))
    fail_field("step_bounds.max_turn", format_number(b.max_turn), "a number in (0, pi/2]");

  require_nonnegative("cop_margin", cop_margin);
  // d = double_support_share · T_sp / T rounded to whole samples (transfer_samples()).
  require_range("double_support_share", double_support_share, 0.0, 0.5);
  with_prefix("qp.", [&] { qp::validate_settings(qp); });
}

}  // namespace cpwalk
