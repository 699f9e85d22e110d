#pragma once
/// @file
/// @brief `cpwalk robot import` and `cpwalk robot check` (docs/porting.md): a humanoid's URDF or
/// MJCF made into the MJCF cpwalk simulates (servos, sole sites, F/T sensors, IMU, floor,
/// standing keyframe), and the controller's settings derived from the model.

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/settings/controller_settings.hpp"
#include "cpwalk/settings/mpc_settings.hpp"
#include "cpwalk/settings/robot_import_settings.hpp"

namespace cpwalk::mujoco {

/// @brief The controller's settings derived from an imported model, with the model's facts they
/// come from (docs/porting.md, "Derived settings").
struct DerivedSettings {
  RobotDescription robot;      ///< mass, CoM height, sole polygon, foot separation
  double sampling_time = 0.0;  ///< s, T = τ/6 rounded to 10 ms (τ = 1/ω)
  double step_duration = 0.0;  ///< s, T_sp = 2.7 τ rounded to a multiple of T
  StepBounds step_bounds;      ///< from the leg reach and the hip yaw range
  double leg_length = 0.0;     ///< m, hip pitch axis to the sole, straight leg (qpos0)
  double hip_height = 0.0;     ///< m, hip pitch axis above the soles at the keyframe
  double reach = 0.0;  ///< m, √(leg_length² − hip_height²): a foot's reach at that height
  double straight_com_height = 0.0;  ///< m, CoM above the soles with straight legs
  double knee_bend = 0.0;            ///< rad, |knee| at the keyframe
  double omega = 0.0;                ///< 1/s, √(g / z_c)
  /** @brief The default command limits, each lowered (to 0.01 m/s or rad/s) where the step
   *  bounds above cannot reach it, so that controller.yaml loads (`vx · T_sp ≤ max_forward`,
   *  `vy · 2 T_sp ≤ max_width − min_width`, `wz · T_sp ≤ max_turn`). */
  VelocityLimits velocity_limits;
};

/// @brief What `import_robot` wrote.
struct ImportResult {
  std::string model_path;       ///< DIR/model.xml, the MJCF to simulate
  std::string robot_path;       ///< DIR/robot.yaml, the controller's RobotDescription
  std::string controller_path;  ///< DIR/controller.yaml, a scenario's derived `controller:`
  DerivedSettings derived;      ///< the settings written
};

/// @brief Imports `source` (a .urdf or an MJCF .xml) with `config` into `out_dir` (created).
/// Throws ConfigError naming the element or the config field on a bad model or config.
ImportResult import_robot(const std::string& source, const RobotImportSettings& config,
                          const std::string& out_dir);

/// @brief Derives the settings from an imported model (cpwalk's names, keyframe `walk_ready`).
DerivedSettings derive_settings(const mjModel* m, const std::string& name);

/// @brief robot.yaml: the RobotDescription with a comment per number saying where it came from.
std::string derived_robot_yaml(const DerivedSettings& d);
/// @brief controller.yaml: a scenario's `controller:` section (T, T_sp, step bounds), commented.
std::string derived_controller_yaml(const DerivedSettings& d);

/// @brief A joint's static torque at the standing keyframe and in single support.
struct JointLoad {
  std::string joint;            ///< joint name
  double double_support = 0.0;  ///< N·m, |τ| standing on both soles (half the weight on each)
  double single_support = 0.0;  ///< N·m, |τ| with the whole weight on this leg's sole centre
  double limit = 0.0;           ///< N·m, the actuator's torque limit (0: none)
};

/// @brief What `cpwalk robot check DIR` finds.
struct RobotCheck {
  DerivedSettings derived;       ///< from DIR/model.xml
  RobotDescription written;      ///< DIR/robot.yaml
  std::vector<JointLoad> loads;  ///< the 12 leg joints
  /** @brief The servos' explicit damping number h λ_max((M + h B)⁻¹ K_v) at walk_ready, floating
   *  (h the time step, M the mass matrix with the armature, B the joints' passive damping, K_v
   *  the servos' velocity gains): what the Euler integrator's velocity update removes per step
   *  (docs/mujoco.md, "The physics decision"; unstable at 2, smooth measured at 0.6, torque
   *  spikes at 0.9). */
  double servo_damping_number = 0.0;
  bool euler = false;                 ///< the model's integrator is Euler
  std::vector<std::string> warnings;  ///< what looks wrong (empty: nothing)
};

/// @brief RobotCheck::servo_damping_number of a model (at its `walk_ready` keyframe, or the
/// reference pose without one).
double servo_damping_number(const mjModel* m);
/// @brief Checks an import directory (model.xml, robot.yaml). Throws ConfigError when the
/// directory has no model or the model lacks cpwalk's names.
RobotCheck check_robot(const std::string& dir);
/// @brief The check as text: derived vs written settings, joint loads, warnings.
std::string format_check(const RobotCheck& c);

}  // namespace cpwalk::mujoco
