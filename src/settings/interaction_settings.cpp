// Validation of the interaction stage's settings (settings/interaction_settings.hpp).

#include "cpwalk/settings/interaction_settings.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void CompensatorSettings::validate() const {
  require_positive("rate", rate);
  require_finite("gain", gain);
  require_positive("yaw_rate", yaw_rate);
  require_finite("yaw_gain", yaw_gain);
  require_nonnegative("dead_zone", dead_zone);
  require_nonnegative("yaw_dead_zone", yaw_dead_zone);
  require_finite("enable_time", enable_time);
  require_range("average_time", average_time, 0.0, 60.0);
}

void AdmittanceSettings::validate() const {
  require_positive("mass", mass);
  require_nonnegative("damping", damping);
  require_nonnegative("stiffness", stiffness);
  require_positive("inertia", inertia);
  require_nonnegative("yaw_damping", yaw_damping);
  require_nonnegative("yaw_stiffness", yaw_stiffness);
  require_nonnegative("dead_zone", dead_zone);
  require_nonnegative("yaw_dead_zone", yaw_dead_zone);
  if (damping == 0.0 && stiffness == 0.0)
    fail_field("damping", "0", "> 0 when stiffness is 0 (a pure mass drifts forever)");
  if (yaw_damping == 0.0 && yaw_stiffness == 0.0)
    fail_field("yaw_damping", "0", "> 0 when yaw_stiffness is 0");
}

}  // namespace cpwalk
