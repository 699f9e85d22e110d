#pragma once
/// @file
/// @brief The import config of `cpwalk robot import` (docs/porting.md): what a program cannot
/// guess from a humanoid's URDF or MJCF — which joints are the legs, which geoms are the soles,
/// the hands, the servo gains and torque limits, the standing knee bend.
///
/// Names are the source model's. The imported model renames the elements of these roles to the
/// names cpwalk's MuJoCo plant looks up (`pelvis`, `root`, `l_knee`, `l_foot`, `l_sole_geom`, …;
/// docs/robot_model.md); every other element keeps its name. All values SI, angles in radians.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "cpwalk/core/choice.hpp"

namespace cpwalk {

/// @brief One leg of the source model: its six joints (hip to ankle), the foot and its sole.
struct ImportLeg {
  std::string hip_pitch;    ///< hip pitch joint (axis along y with every joint at 0)
  std::string hip_roll;     ///< hip roll joint
  std::string hip_yaw;      ///< hip yaw joint
  std::string knee;         ///< knee joint (axis along y)
  std::string ankle_pitch;  ///< ankle pitch joint (axis along y)
  std::string ankle_roll;   ///< ankle roll joint
  std::string foot;         ///< the body that carries the sole (the ankle roll joint's body)
  /** @brief the sole's box geom in `foot`; empty: `sole_box` is added, or without a sole_box
   *  the foot body's one box geom is the sole (a URDF's collision boxes have no names). */
  std::string sole_geom;
  /** @brief m, full sizes (x, y, z) of a collision box added to `foot` as its sole when
   *  `sole_geom` is empty (a URDF whose feet are meshes). */
  std::array<double, 3> sole_box{0.0, 0.0, 0.0};
  std::array<double, 3> sole_box_pos{0.0, 0.0, 0.0};  ///< m, that box's centre in `foot`'s frame
  /** @brief Field-wise equality. */
  bool operator==(const ImportLeg&) const = default;
};

/// @brief The PD position servo of every joint whose name contains `match` (the first group that
/// matches wins; "" matches every joint).
struct ServoGroup {
  std::string match;          ///< substring of the joint names of this group
  double kp = 3000.0;         ///< N·m/rad, position gain
  double kv = 30.0;           ///< N·m·s/rad, velocity gain
  double torque_limit = 0.0;  ///< N·m, the actuator's force range; 0: each joint's URDF `effort`
  double damping = 0.0;       ///< N·m·s/rad, the joint's passive damping
  double armature = 0.0;      ///< kg·m², the joint's armature (reflected rotor inertia)
  /** @brief Field-wise equality. */
  bool operator==(const ServoGroup&) const = default;
};

/// @brief A joint's value in the standing keyframe (joints not listed: 0, clamped to the range).
struct PostureJoint {
  std::string joint;   ///< joint name
  double value = 0.0;  ///< rad
  /** @brief Field-wise equality. */
  bool operator==(const PostureJoint&) const = default;
};

/// @brief The values of `integrator` in an import config: MuJoCo's implicit or Euler.
struct ImportIntegratorNames {
  static constexpr std::array<std::string_view, 2> kNames{"implicit", "Euler"};  ///< names
};

/// @brief The import config (`--config ROBOT.yaml` of `cpwalk robot import`).
struct RobotImportSettings {
  std::string name;        ///< robot name (robot.yaml's `name`)
  std::string root_body;   ///< the floating base: gets the free joint and the IMU
  std::string chest;       ///< the upper-body body that receives pushes
  std::string torso_yaw;   ///< the torso's yaw joint (optional, follows the commanded yaw)
  std::string left_hand;   ///< the left hand's body (wrist sensors); empty: no hands
  std::string right_hand;  ///< the right hand's body; both hands or none
  std::array<double, 3> imu_pos{0.0, 0.0, 0.0};  ///< m, the IMU site in the root body's frame
  ImportLeg left_leg;                            ///< the left leg
  ImportLeg right_leg;                           ///< the right leg
  std::vector<ServoGroup> servos;                ///< servo of every hinge joint
  std::vector<PostureJoint> posture;             ///< keyframe values of non-leg joints
  /** @brief rad, knee bend of the standing keyframe: the CoM height follows from it and the leg
   *  lengths (docs/porting.md); ignored when `com_height` is set. */
  double knee_bend = 0.47;
  double com_height = 0.0;  ///< m, the keyframe's CoM height above the soles; 0: from knee_bend
  double friction = 0.9;    ///< sliding friction of every robot geom and the floor
  double timestep = 0.001;  ///< s, MuJoCo's time step
  /** @brief MuJoCo's integrator, `implicit` or `Euler` (docs/mujoco.md, "The physics decision":
   *  Euler is about twice as fast; it damps the servos explicitly, smoothly while the servo
   *  damping number `cpwalk robot check` prints stays below 0.75, unstable from 2). */
  Choice<ImportIntegratorNames> integrator{"implicit"};
  /** @brief Field-wise equality. */
  bool operator==(const RobotImportSettings&) const = default;
  /// @brief Throws ConfigError naming the field (a missing name, a non-positive gain, …).
  void validate() const;
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, docs).
template <class V>
void visit_fields(V& v, ImportLeg& s) {
  v("hip_pitch", s.hip_pitch, "hip pitch joint");
  v("hip_roll", s.hip_roll, "hip roll joint");
  v("hip_yaw", s.hip_yaw, "hip yaw joint");
  v("knee", s.knee, "knee joint");
  v("ankle_pitch", s.ankle_pitch, "ankle pitch joint");
  v("ankle_roll", s.ankle_roll, "ankle roll joint");
  v("foot", s.foot, "body carrying the sole");
  v("sole_geom", s.sole_geom, "the sole's box geom; empty = add sole_box, or the foot's one box");
  v("sole_box", s.sole_box, "m, full sizes of a sole box added when sole_geom is empty");
  v("sole_box_pos", s.sole_box_pos, "m, that box's centre in the foot frame");
}

/// @brief Calls `v(key, field, description)` for every field of `s`.
template <class V>
void visit_fields(V& v, ServoGroup& s) {
  v("match", s.match, "substring of the joint names, \"\" = all");
  v("kp", s.kp, "N*m/rad, position gain");
  v("kv", s.kv, "N*m*s/rad, velocity gain");
  v("torque_limit", s.torque_limit, "N*m, actuator force range, 0 = the URDF joint's effort");
  v("damping", s.damping, "N*m*s/rad, joint damping");
  v("armature", s.armature, "kg*m^2, joint armature");
}

/// @brief Calls `v(key, field, description)` for every field of `s`.
template <class V>
void visit_fields(V& v, PostureJoint& s) {
  v("joint", s.joint, "joint name");
  v("value", s.value, "rad, value in the standing keyframe");
}

/// @brief Calls `v(key, field, description)` for every field of `s`.
template <class V>
void visit_fields(V& v, RobotImportSettings& s) {
  v("name", s.name, "robot name");
  v("root_body", s.root_body, "floating-base body (free joint, IMU)");
  v("chest", s.chest, "upper-body body receiving pushes");
  v("torso_yaw", s.torso_yaw, "torso yaw joint, optional");
  v("left_hand", s.left_hand, "left hand body, empty = no hands");
  v("right_hand", s.right_hand, "right hand body");
  v("imu_pos", s.imu_pos, "m, IMU site in the root body frame");
  v("left_leg", s.left_leg, "left leg joints, foot and sole");
  v("right_leg", s.right_leg, "right leg joints, foot and sole");
  v("servos", s.servos, "servo groups, first match wins");
  v("posture", s.posture, "keyframe values of other joints");
  v("knee_bend", s.knee_bend, "rad, standing knee bend, in (0, 1.5]");
  v("com_height", s.com_height, "m, standing CoM height, 0 = from knee_bend");
  v("friction", s.friction, "sliding friction, in (0, 5]");
  v("timestep", s.timestep, "s, MuJoCo time step, in [1e-4, 0.01]");
  v("integrator", s.integrator, "MuJoCo integrator: implicit or Euler");
}

/// @brief The leg's joint names in the order hip pitch, hip roll, hip yaw, knee, ankle pitch,
/// ankle roll.
std::array<std::string, 6> leg_joints(const ImportLeg& leg);

}  // namespace cpwalk
