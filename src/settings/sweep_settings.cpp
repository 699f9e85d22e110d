// Validation of a sweep's settings (settings/sweep_settings.hpp).

#include "cpwalk/settings/sweep_settings.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void PushSweepSettings::validate() const {
  if (sim.empty()) fail_field("sweep.sim", "\"\"", "a simulator name (lipm or mujoco)");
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
  require_range("sweep.bound_early_time", bound_early_time, 0.0, 10.0);
  if (bound_late_time != -1.0 && !(bound_late_time >= 0.0 && bound_late_time <= 10.0))
    fail_field("sweep.bound_late_time", format_number(bound_late_time),
               "-1 (the controller's step extension) or a number in [0, 10]");
  require_int_range("sweep.jobs", jobs, 1, 256);
  with_prefix("sweep.scenario.", [&] { base.validate(); });
  const double T = base.controller.step_duration;
  if (push_duration >= T / phases)
    fail_field("sweep.push_duration", format_number(push_duration),
               "a duration shorter than step_duration / phases (" + format_number(T / phases) +
                   " s), so that every push ends in its step");
}

double PushSweepSettings::bound_late_time_resolved() const {
  if (bound_late_time != -1.0) return bound_late_time;
  const WalkingControllerSettings& c = base.controller;  // no push recovery: no extension
  return c.push_recovery_trigger > 0.0 ? c.push_recovery_extend_cycles * c.sampling_time : 0.0;
}

}  // namespace cpwalk
