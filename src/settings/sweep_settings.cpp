// Validation of a sweep's settings (settings/sweep_settings.hpp).

#include "cpwalk/settings/sweep_settings.hpp"

#include <algorithm>
#include <utility>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void PushSweepSettings::validate() const {
  sim.check("sweep.sim");
  require_int_range("sweep.directions", directions, 1, 360);
  require_int_range("sweep.phases", phases, 1, 100);
  require_range("sweep.walking_speed", walking_speed, -1.0, 1.0);
  require_int_range("sweep.push_step", push_step, 1, 1000);
  require_nonnegative("sweep.push_duration", push_duration);
  require_nonnegative("sweep.settle_time", settle_time);
  require_positive("sweep.tolerance", tolerance);
  require_positive("sweep.max_impulse", max_impulse);
  if (max_impulse < tolerance)
    fail_field("sweep.max_impulse", format_number(max_impulse),
               "a number >= sweep.tolerance (" + format_number(tolerance) + ")");
  require_int_range("sweep.bound_steps", bound_steps, 0, 100);
  for (const auto& [key, value] : {std::pair{"sweep.bound_min_step_time", bound_min_step_time},
                                   std::pair{"sweep.bound_max_step_time", bound_max_step_time}})
    if (value != -1.0 && !(value >= 0.0 && value <= kUnlimitedStepTime))
      fail_field(key, format_number(value),
                 "-1 (from the controller settings) or a number in [0, " +
                     format_number(kUnlimitedStepTime) + "]");
  require_positive("sweep.speed_tolerance", speed_tolerance);
  require_int_range("sweep.jobs", jobs, 1, 256);
  with_prefix("sweep.scenario.", [&] { base.validate(); });
  validate_recovery_time();
  if (bound_max_step_time_resolved() < bound_min_step_time_resolved())
    fail_field("sweep.bound_max_step_time", format_number(bound_max_step_time_resolved()),
               "a step time >= sweep.bound_min_step_time (" +
                   format_number(bound_min_step_time_resolved()) + " s)");
  const double T = base.controller.step_duration;
  if (push_duration >= T / phases)
    fail_field("sweep.push_duration", format_number(push_duration),
               "a duration shorter than step_duration / phases (" + format_number(T / phases) +
                   " s), so that every push ends in its step");
}

void PushSweepSettings::validate_recovery_time() const {
  const double stride = 2.0 * base.controller.step_duration;
  if (recovery_time != 0.0 && !(recovery_time >= stride && recovery_time <= settle_time))
    fail_field("sweep.recovery_time", format_number(recovery_time),
               "0 (no speed criterion) or a time in [2 step_duration (" + format_number(stride) +
                   " s), settle_time (" + format_number(settle_time) +
                   " s)]: the stride it averages over starts after the push, and the run lasts "
                   "that long");
}

double PushSweepSettings::bound_min_step_time_resolved() const {
  if (bound_min_step_time != -1.0) return bound_min_step_time;
  const WalkingControllerSettings& c = base.controller;
  const StepBounds& b = c.step_bounds;
  // The swing foot lifts off where the previous step put it (anywhere in the mirrored box) and
  // may land anywhere in the box: per axis at most this far, at most swing_max_speed (the
  // controller's reach box, docs/formulation.md).
  const double travel = std::max(b.max_forward + b.max_backward, b.max_width - b.min_width);
  return std::min(c.step_duration, travel / c.swing_max_speed);
}

double PushSweepSettings::bound_max_step_time_resolved() const {
  if (bound_max_step_time != -1.0) return bound_max_step_time;
  // Only on the ideal robot does the step end when the controller switches its plan. On the full
  // robot the swing foot lands by contact, after the switch when the CoM is pushed over the
  // stance sole (h1_2_like: 0.85 s single supports against the controller's 0.7 s; docs/sweep.md,
  // "Free step timing"): the controller's T_max is not the robot's, so there is none.
  if (sim != "lipm") return kUnlimitedStepTime;
  // The controller's longest step (no push recovery and no adaptation: no extension).
  const WalkingControllerSettings& c = base.controller;
  const bool longer = c.push_recovery_trigger > 0.0 || c.step_timing_adaptation;
  return longer ? step_time_cycles(c).max * c.sampling_time : c.step_duration;
}

}  // namespace cpwalk
