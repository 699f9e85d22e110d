// Validation of the walking controller's settings (settings/controller_settings.hpp).

#include "cpwalk/settings/controller_settings.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"

namespace cpwalk {
namespace {

constexpr double kSlack = 1e-12;  // absorbs rounding in products such as vx · T_sp

void at_most(std::string_view field, double v, std::string_view product, double lhs,
             std::string_view bound_name, double bound) {
  if (!(lhs <= bound * (1.0 + kSlack) + kSlack))
    fail_field(field, format_number(v),
               std::string(product) + " (" + format_number(lhs) +
                   ") <= " + std::string(bound_name) + " (" + format_number(bound) +
                   ") so that the command is reachable by the step bounds");
}

}  // namespace

void WalkingControllerSettings::validate() const {
  MpcSettings::validate();
  const StepBounds& b = step_bounds;
  const VelocityLimits& l = velocity_limits;
  require_nonnegative("velocity_limits.vx", l.vx);
  require_nonnegative("velocity_limits.vy", l.vy);
  require_nonnegative("velocity_limits.wz", l.wz);
  require_nonnegative("velocity_limits.ax", l.ax);
  require_nonnegative("velocity_limits.ay", l.ay);
  require_nonnegative("velocity_limits.awz", l.awz);
  at_most("velocity_limits.vx", l.vx, "vx * step_duration", l.vx * step_duration,
          "step_bounds.max_forward", b.max_forward);
  at_most("velocity_limits.vx", l.vx, "vx * step_duration", l.vx * step_duration,
          "step_bounds.max_backward", b.max_backward);
  at_most("velocity_limits.vy", l.vy, "vy * 2 * step_duration", l.vy * 2.0 * step_duration,
          "step_bounds.max_width - step_bounds.min_width", b.max_width - b.min_width);
  at_most("velocity_limits.wz", l.wz, "wz * step_duration", l.wz * step_duration,
          "step_bounds.max_turn", b.max_turn);

  require_nonnegative("swing_apex", swing_apex);
  require_nonnegative("landing_freeze_time", landing_freeze_time);
  if (!(landing_freeze_time < step_duration))
    fail_field("landing_freeze_time", format_number(landing_freeze_time),
               "a number < step_duration (" + format_number(step_duration) + ")");
  require_positive("swing_max_speed", swing_max_speed);
  const auto half_step = [&](const char* field, double w) {
    if (!(w >= 0.0 && w <= 0.5 * step_duration))
      fail_field(field, format_number(w),
                 "a number in [0, step_duration / 2 (" + format_number(0.5 * step_duration) + ")]");
  };
  half_step("early_touchdown_window", early_touchdown_window);
  half_step("contact_switch_window", contact_switch_window);
  require_int_range("late_touchdown_max_cycles", late_touchdown_max_cycles, 0,
                    kMaxLateTouchdownCycles);
  require_nonnegative("push_recovery_trigger", push_recovery_trigger);
  require_nonnegative("push_recovery_time", push_recovery_time);
  require_range("step_extension_max", step_extension_max, 0.0, kMaxStepExtension);
  require_range("step_time_min", step_time_min, 0.0, 10.0);
  require_nonnegative("step_timing_weight", step_timing_weight);
  require_int_range("timing_search_active_constraints", timing_search_active_constraints, 0, 10000);
  // At or above sampling_time no check falls inside a cycle (none is made).
  require_range("push_check_interval", push_check_interval, 0.0, 1.0);
  require_range("push_recovery_max_width", push_recovery_max_width, 0.0, 1.0);
  require_positive("standing_cp_gain", standing_cp_gain);
  require_int_range("measurement_delay_cycles", measurement_delay_cycles, 0, kMaxDelayCompensation);
}

StepTimeCycles step_time_cycles(const WalkingControllerSettings& s) {
  const int ns = s.samples_per_step();
  const double T = s.sampling_time;
  StepTimeCycles c;
  c.min = std::clamp(static_cast<int>(std::ceil(s.step_time_min / T - 1e-9)), 1, ns);
  c.max = ns + static_cast<int>(std::floor(s.step_extension_max / T + 1e-9));
  return c;
}

void validate_controller_setup(const WalkingControllerSettings& s, const RobotDescription& robot) {
  with_prefix("controller.", [&] { s.validate(); });
  with_prefix("robot.", [&] { robot.validate(); });

  // ω·T and ω·T·N (docs/robustness.md F5): the discretised LIPM (eq. 3) and the CP prediction
  // over the horizon (eq. 2) stay finite and well conditioned. The robot's values are named: the
  // sampling time has its own bounds.
  const double omega = robot.omega();
  const double wT = omega * s.sampling_time;
  const double wTN = wT * s.horizon_samples();
  if (!std::isfinite(wT) || !(wT >= kMinOmegaSamplingTime) || !(wT <= kMaxOmegaSamplingTime) ||
      !(wTN <= kMaxOmegaHorizon))
    fail_field("robot.com_height", format_number(robot.com_height),
               "omega * controller.sampling_time in [" + format_number(kMinOmegaSamplingTime) +
                   ", " + format_number(kMaxOmegaSamplingTime) +
                   "] and omega * the horizon's duration <= " + format_number(kMaxOmegaHorizon) +
                   ", omega = sqrt(robot.gravity (" + format_number(robot.gravity) +
                   ") / robot.com_height): omega * T is " + format_number(wT) + ", omega * T * N " +
                   format_number(wTN));

  // The lateral keep-out of eq. (27a) at the largest relative yaw the orientation QP allows
  // (eq. 28) must leave room below max_width.
  const StepBounds& b = s.step_bounds;
  const double h = max_lateral_keep_out(robot.sole_polygon, b.max_turn, b.sole_clearance);
  if (!(h < b.max_width))
    fail_field("controller.step_bounds.sole_clearance", format_number(b.sole_clearance),
               "a margin for which the keep-out bound h of eq. (27a) at |yaw| <= "
               "step_bounds.max_turn (" +
                   format_number(h) +
                   " m with robot.sole_polygon) stays < step_bounds.max_width (" +
                   format_number(b.max_width) + ")");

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
        "controller.cop_margin", format_number(s.cop_margin),
        "a margin that leaves the sole centre inside the sole shrunk by it (robot.sole_polygon)");
  }
}

}  // namespace cpwalk
