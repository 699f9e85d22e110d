// Validation of the stabilizer stage's settings (settings/stabilizer_settings.hpp).

#include "cpwalk/settings/stabilizer_settings.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void ContactMonitorSettings::validate() const {
  require_positive("on_force", on_force);
  require_nonnegative("off_force", off_force);
  if (!(off_force < on_force))
    fail_field("off_force", format_number(off_force),
               "a force below on_force = " + format_number(on_force) + " (hysteresis)");
  require_range("touchdown_window", touchdown_window, 0.0, 10.0);
  require_range("loss_time", loss_time, 0.0, 10.0);
}

void StabilizerSettings::validate() const {
  // k_p ≤ 1 does not stabilise the CP error (ė = −(k_p − 1) ω e, docs/stabilizer.md).
  require_range("dcm_gain", dcm_gain, 1.0, 20.0);
  require_range("dcm_integral_gain", dcm_integral_gain, 0.0, 100.0);
  require_nonnegative("dcm_integral_limit", dcm_integral_limit);
  require_positive("dcm_integral_leak", dcm_integral_leak);
  require_range("zmp_margin", zmp_margin, 0.0, 0.05);
  require_range("ankle_admittance", ankle_admittance, 0.0, 10.0);
  require_positive("ankle_leak", ankle_leak);
  require_range("ankle_limit", ankle_limit, 0.0, 0.5);
  require_range("force_difference_gain", force_difference_gain, 0.0, 0.01);
  require_positive("force_difference_leak", force_difference_leak);
  require_range("force_difference_limit", force_difference_limit, 0.0, 0.1);
  require_range("com_admittance", com_admittance, 0.0, 100.0);
  require_positive("com_leak", com_leak);
  require_range("com_limit", com_limit, 0.0, 0.2);
  require_positive("cop_min_force", cop_min_force);
  with_prefix("contact.", [&] { contact.validate(); });
}

}  // namespace cpwalk
