#include "cpwalk/sim/mujoco_sim_settings.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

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
  if (keyframe.empty()) fail_field("keyframe", "\"\"", "a keyframe name of the model");
  if (push_body.empty()) fail_field("push_body", "\"\"", "a body name of the model");
  require_nonnegative("noise_com_velocity", noise_com_velocity);
  require_int_range("delay_cycles", delay_cycles, 0, 1000);
  require_finite("freeze_time", freeze_time);
  require_int_range("freeze_cycles", freeze_cycles, 0, 1000);
}

}  // namespace cpwalk
