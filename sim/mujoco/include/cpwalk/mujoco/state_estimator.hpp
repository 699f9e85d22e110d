#pragma once
/// @file
/// @brief State estimation on the simulated robot, as a robot would have it: from joint encoders
/// (joint positions and velocities), the pelvis IMU (orientation and angular velocity) and the
/// sole contact forces.
///
/// Nothing else of the simulator's state is read. The floating base is anchored at the stance
/// foot: its sole is assumed flat on the ground at its ground pose (set when it touched down),
/// the pelvis orientation is the IMU's, and leg kinematics give everything else (CoM, the other
/// foot). The base velocity follows from the stance sole being still: J_sole [v_base; ω; q̇] = 0.
/// CoM velocity = J_com q̇. Per-foot normal force and CoP, and the measured ZMP, come from the
/// contact forces on the sole geoms (mj_contactForce). Yaw drift of a real IMU is not modelled
/// (the simulated IMU's orientation is exact).

#include <mujoco/mujoco.h>

#include <string>

#include "cpwalk/core/types.hpp"

namespace cpwalk::mujoco {

/// @brief Contact of one sole with the floor.
struct FootContact {
  double normal_force = 0.0;  ///< N, sum over the sole's contacts with the floor
  Vec2 cop{0, 0};             ///< m, world, valid when normal_force > 0
  bool in_contact = false;    ///< normal_force above the threshold
};

/// @brief The estimated state of the robot (world frame).
struct EstimatedState {
  Vec3 com{0, 0, 0};           ///< m
  Vec3 com_velocity{0, 0, 0};  ///< m/s
  /**@{*/
  double yaw = 0.0, yaw_rate = 0.0;  ///< rad, rad/s: pelvis yaw from the IMU
  /**@}*/
  /**@{*/
  Pose2 left_foot, right_foot;  ///< sole poses from kinematics (stance foot: its anchor)
  /**@}*/
  /**@{*/
  double left_foot_z = 0.0, right_foot_z = 0.0;  ///< m, sole heights
  /**@}*/
  /**@{*/
  FootContact left, right;  ///< contacts of the left and right soles
  /**@}*/
  Vec2 zmp{0, 0};                 ///< m, measured ZMP (CoP of both feet)
  bool zmp_valid = false;         ///< total normal force above the threshold: zmp is defined
  Vec3 pelvis_position{0, 0, 0};  ///< m, from the kinematics of the anchored base
};

/// @brief Names of the model's sites, geoms, sensors and root body the estimator reads.
struct StateEstimatorSettings {
  /**@{*/
  /// @brief Sites at the sole centres.
  std::string left_sole_site = "l_sole", right_sole_site = "r_sole";
  /**@}*/
  /**@{*/
  /// @brief Collision geoms of the soles.
  std::string left_sole_geom = "l_sole_geom", right_sole_geom = "r_sole_geom";
  /**@}*/
  std::string floor_geom = "floor";  ///< the floor's geom
  std::string imu_site = "imu";      ///< site of the pelvis IMU
  /**@{*/
  /// @brief Orientation and angular-velocity sensors of the IMU.
  std::string imu_quat_sensor = "imu_quat", imu_gyro_sensor = "imu_gyro";
  /**@}*/
  std::string root_body = "pelvis";  ///< floating-base body
  double contact_threshold = 20.0;   ///< N, a foot is in contact above this normal force
};

/// @brief Estimates the state from encoders, IMU and contact forces (see the file comment).
class StateEstimator {
 public:
  /// @brief Throws ConfigError naming a missing site, geom, sensor or body.
  StateEstimator(const mjModel* model, const StateEstimatorSettings& settings = {});
  ~StateEstimator();                                          ///< Frees the kinematic copy.
  StateEstimator(const StateEstimator&) = delete;             ///< Not copyable.
  StateEstimator& operator=(const StateEstimator&) = delete;  ///< Not copyable.

  /// @brief The stance foot whose sole anchors the base, and its ground pose (z = 0, flat).
  void set_anchor(bool left, const Pose2& ground_pose);
  /// @brief Anchor on `left` at its current estimated pose (call at touch-down).
  void reanchor(bool left);
  /// @brief The anchor (stance) foot is the left one.
  bool anchor_left() const { return anchor_left_; }

  /// @brief Estimate from the simulation's encoders (qpos/qvel of the hinge joints), IMU sensors
  /// and contacts. Does not modify `sim`.
  const EstimatedState& update(const mjData* sim);
  /// @brief The last estimate.
  const EstimatedState& state() const { return state_; }

 private:
  FootContact foot_contact(const mjData* sim, int geom) const;
  const mjModel* m_;
  mjData* d_;  // kinematic copy
  StateEstimatorSettings s_;
  int lsite_, rsite_, lgeom_, rgeom_, floor_, imu_site_, quat_adr_, gyro_adr_, root_;
  bool anchor_left_ = true;
  Pose2 anchor_;
  mjtNum* jac_;   // 3×nv
  mjtNum* jacr_;  // 3×nv
  EstimatedState state_;
};

}  // namespace cpwalk::mujoco
