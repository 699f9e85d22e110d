// Validation of the plants' settings (settings/plant_settings.hpp).

#include "cpwalk/settings/plant_settings.hpp"

#include <cmath>
#include <string>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void MeasurementFaults::validate() const {
  require_nonnegative("noise_com_velocity", noise_com_velocity);
  require_range("bias_com_x", bias_com_x, -0.1, 0.1);
  require_range("bias_com_y", bias_com_y, -0.1, 0.1);
  require_int_range("delay_cycles", delay_cycles, 0, kMaxFaultCycles);
  require_finite("freeze_time", freeze_time);
  require_int_range("freeze_cycles", freeze_cycles, 0, kMaxFaultCycles);
}

void ModelErrors::validate() const {
  // Model mismatch, not another robot: a tiny scale would overflow the simulated pendulum.
  require_range("mass_scale", mass_scale, kMinModelScale, kMaxModelScale);
  require_range("com_height_scale", com_height_scale, kMinModelScale, kMaxModelScale);
  // The plants check it against the sole's width.
  require_range("sole_width_error", sole_width_error, 0.0, 0.1);
}

void LipmSimSettings::validate() const {
  // The substeps of a run (docs/robustness.md F6): at most 1/kMinLipmTimeStep per simulated
  // second.
  if (!std::isfinite(time_step) || !(time_step >= kMinLipmTimeStep))
    fail_field("time_step", format_number(time_step),
               "a finite number >= " + format_number(kMinLipmTimeStep) + " s");
  ModelErrors::validate();
  require_nonnegative("noise_com_position", noise_com_position);
  require_nonnegative("noise_zmp", noise_zmp);
  MeasurementFaults::validate();
  require_finite("contact_loss_time", contact_loss_time);
  require_positive("fall_com_distance", fall_com_distance);
  require_positive("hand_height", hand_height);
}

void StateEstimationSettings::validate() const {
  require_positive("estimation.anchor_force", anchor_force);
  require_range("estimation.release_force", release_force, 0.0, anchor_force);
  require_range("estimation.velocity_time_constant", velocity_time_constant, 0.0, 100.0);
  require_range("estimation.settle_speed", settle_speed, 0.0, 10.0);
  require_range("estimation.trust_time", trust_time, 0.0, 1.0);
  require_range("estimation.tilt_time_constant", tilt_time_constant, 0.0, 100.0);
}

void PushTriggerSettings::validate() const {
  require_range("push_trigger.deviation_gain", deviation_gain, 0.0, 100.0);
  require_range("push_trigger.time_constant", time_constant, 0.0, 600.0);
  require_range("push_trigger.initial_deviation", initial_deviation, 0.0, 1.0);
  require_range("push_trigger.dead_zone", dead_zone, 0.0, 1.0);
  require_int_range("push_trigger.touchdown_cycles", touchdown_cycles, 0, 1000);
}

void ContactHoldSettings::validate() const {
  require_range("contact_hold.settle_time", settle_time, 0.0, 60.0);
  require_range("contact_hold.min_load_fraction", min_load_fraction, 0.0, 1.0);
  require_range("contact_hold.cp_margin", cp_margin, 0.0, 0.1);
  require_positive("contact_hold.max_com_velocity", max_com_velocity);
  require_range("contact_hold.hold_speed", hold_speed, 1e-3, 10.0);
  require_range("contact_hold.carried_acceleration", carried_acceleration, 0.0, 20.0);
}

void VelocityIntegralSettings::validate() const {
  require_range("velocity_integral.gain", gain, 0.0, 10.0);
  require_range("velocity_integral.limit", limit, 1e-4, 0.5);
  require_range("velocity_integral.settle_time", settle_time, 0.0, 60.0);
  require_range("velocity_integral.change_threshold", change_threshold, 0.0, 1.0);
}

void TransferLoadSettings::validate() const {
  require_range("transfer.force_gain", force_gain, 0.0, 0.01);
  require_range("transfer.leak", leak, 1e-3, 10.0);
  require_range("transfer.limit", limit, 0.0, 0.05);
  require_range("transfer.landing_depth", landing_depth, 0.0, 0.02);
  require_range("transfer.unload_height", unload_height, 0.0, 0.02);
}

void MujocoSimSettings::validate() const {
  require_positive("ik_period", ik_period);
  require_range("state_feedback_gain", state_feedback_gain, 0.0, 1.0);
  require_range("yaw_feedback_gain", yaw_feedback_gain, 0.0, 1.0);
  require_nonnegative("yaw_bias_time_constant", yaw_bias_time_constant);
  require_nonnegative("contact_threshold", contact_threshold);
  require_positive("fall_pelvis_height", fall_pelvis_height);
  require_range("touchdown_descent_speed", touchdown_descent_speed, 0.0, 10.0);
  require_range("touchdown_max_depth", touchdown_max_depth, 0.0, 0.05);
  require_range("touchdown_load_fraction", touchdown_load_fraction, 0.0, 1.0);
  require_range("swing_clearance_slope", swing_clearance_slope, 0.0, 5.0);
  require_range("swing_landing_speed", swing_landing_speed, 0.0, 2.0);
  require_range("servo_velocity_lead", servo_velocity_lead, 0.0, 2.0);
  if (const double a = servo_ankle_velocity_lead; !(std::isfinite(a) && a <= 2.0))
    fail_field("servo_ankle_velocity_lead", format_number(a),
               "a number <= 2 (negative: servo_velocity_lead's)");
  if (keyframe.empty()) fail_field("keyframe", "\"\"", "a keyframe name of the model");
  if (push_body.empty()) fail_field("push_body", "\"\"", "a body name of the model");
  estimation.validate();
  imu.validate();
  require_range("friction", friction, 0.0, 5.0);
  integrator.check("integrator");
  ModelErrors::validate();
  contact_hold.validate();
  velocity_integral.validate();
  push_trigger.validate();
  transfer.validate();
  MeasurementFaults::validate();
}

void ImuNoiseSettings::validate() const {
  require_range("imu.gyro_noise", gyro_noise, 0.0, 1.0);
  require_range("imu.gyro_bias", gyro_bias, -1.0, 1.0);
  require_range("imu.accelerometer_noise", accelerometer_noise, 0.0, 10.0);
  require_range("imu.orientation_noise", orientation_noise, 0.0, 0.2);
  require_range("imu.orientation_noise_time", orientation_noise_time, 0.0, 100.0);
}

}  // namespace cpwalk
