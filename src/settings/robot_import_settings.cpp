#include "cpwalk/settings/robot_import_settings.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {

void require_name(const std::string& field, const std::string& value) {
  if (value.empty()) fail_field(field, "\"\"", "the name of an element of the source model");
}

void validate_leg(const std::string& side, const ImportLeg& leg) {
  static const char* const kJoints[6] = {"hip_pitch", "hip_roll",    "hip_yaw",
                                         "knee",      "ankle_pitch", "ankle_roll"};
  const std::array<std::string, 6> names = leg_joints(leg);
  for (int i = 0; i < 6; ++i) require_name(side + "." + kJoints[i], names[i]);
  require_name(side + ".foot", leg.foot);
  if (!leg.sole_geom.empty()) return;
  // No sole_box (all zeros): the foot body's one box geom is the sole (checked at import).
  if (leg.sole_box == std::array<double, 3>{0.0, 0.0, 0.0}) return;
  for (int i = 0; i < 3; ++i)
    if (!(leg.sole_box[i] > 0.0))
      fail_field(side + ".sole_geom", "\"\"",
                 "the sole's box geom, or a sole_box with three sizes > 0");
}

void validate_servos(const std::vector<ServoGroup>& servos) {
  if (servos.empty()) fail_field("servos", "[]", "at least one servo group");
  for (std::size_t i = 0; i < servos.size(); ++i) {
    const std::string f = "servos[" + std::to_string(i) + "].";
    require_positive(f + "kp", servos[i].kp);
    require_nonnegative(f + "kv", servos[i].kv);
    require_nonnegative(f + "torque_limit", servos[i].torque_limit);
    require_nonnegative(f + "damping", servos[i].damping);
    require_nonnegative(f + "armature", servos[i].armature);
  }
}

}  // namespace

std::array<std::string, 6> leg_joints(const ImportLeg& leg) {
  return {leg.hip_pitch, leg.hip_roll, leg.hip_yaw, leg.knee, leg.ankle_pitch, leg.ankle_roll};
}

void RobotImportSettings::validate() const {
  require_name("name", name);
  require_name("root_body", root_body);
  require_name("chest", chest);
  if (left_hand.empty() != right_hand.empty())
    fail_field(left_hand.empty() ? "left_hand" : "right_hand", "\"\"",
               "both hands named, or neither");
  for (double p : imu_pos) require_finite("imu_pos", p);
  validate_leg("left_leg", left_leg);
  validate_leg("right_leg", right_leg);
  validate_servos(servos);
  for (std::size_t i = 0; i < posture.size(); ++i) {
    require_name("posture[" + std::to_string(i) + "].joint", posture[i].joint);
    require_finite("posture[" + std::to_string(i) + "].value", posture[i].value);
  }
  require_range("knee_bend", knee_bend, 1e-3, 1.5);
  require_nonnegative("com_height", com_height);
  require_range("friction", friction, 1e-3, 5.0);
  require_range("timestep", timestep, 1e-4, 0.01);
  integrator.check("integrator");
}

}  // namespace cpwalk
