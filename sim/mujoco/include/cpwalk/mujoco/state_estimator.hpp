#pragma once
/// @file
/// @brief State estimation on the simulated robot, as a robot would have it: from joint encoders
/// (joint positions and velocities), the pelvis IMU (orientation, angular velocity, linear
/// acceleration), the soles' force/torque sensors and the sole contact forces.
///
/// Nothing else of the simulator's state is read. The pelvis orientation is the IMU's and leg
/// kinematics give the rest; two methods (`StateEstimationSettings::fused`, docs/mujoco.md):
///  - *anchored* (the estimator before issue 14): the floating base is anchored at the stance
///    foot, its sole assumed flat on the ground at its ground pose (set by `reanchor` when the
///    controller switches support); the base velocity follows from the stance sole being still:
///    J_sole [v_base; ω; q̇] = 0.
///  - *fused*: every sole whose F/T sensor measures more than `anchor_force` is anchored at its
///    estimated pose (z = 0) and stays so until its force falls below `release_force`; the base
///    position is the average of what the anchored soles give, weighted by (f − release_force);
///    the leg-odometry base velocity is the same weighted average of the velocities that make
///    each loaded sole still at its measured CoP (the point it rocks about); a complementary
///    filter (time constant `velocity_time_constant`) integrates the IMU's accelerometer (rotated
///    to the world, gravity removed) and pulls the result towards the odometry (Bloesch et al.,
///    "State estimation for legged robots", RSS 2012, in its simplest, linear form). Call `update`
///    at every physics step (the accelerometer is integrated between calls); the anchored method
///    gives the same at any rate.
/// CoM velocity = J_com q̇. Per-foot normal force and CoP, and the measured ZMP, come from the
/// contact forces on the sole geoms (mj_contactForce). The simulated IMU is exact unless
/// `mujoco.imu` adds a real IMU's noise and orientation error to its readings (imu_noise.hpp).

#include <mujoco/mujoco.h>

#include <string>

#include "cpwalk/core/types.hpp"
#include "cpwalk/mujoco/fast_kinematics.hpp"
#include "cpwalk/mujoco/foot_wrench.hpp"
#include "cpwalk/settings/plant_settings.hpp"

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
  /**@{*/
  /// @brief Fused method: the soles' weights in the position and velocity estimates (sum 1, both
  /// 0 when no sole is loaded); anchored method: 1 for the anchor, 0 for the other.
  double left_weight = 0.0, right_weight = 0.0;
  /**@}*/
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
  std::string root_body = "pelvis";        ///< floating-base body
  double contact_threshold = 20.0;         ///< N, a foot is in contact above this normal force
  std::string imu_acc_sensor = "imu_acc";  ///< accelerometer of the IMU (fused method)
  StateEstimationSettings estimation;      ///< the method and its constants (scenario's mujoco)
  FootWrenchSettings foot_wrench;          ///< the soles' F/T sensors (fused method)
};

/// @brief Estimates the state from encoders, IMU and contact forces (see the file comment).
class StateEstimator {
 public:
  /// @brief Throws ConfigError naming a missing site, geom, sensor or body.
  StateEstimator(const mjModel* model, const StateEstimatorSettings& settings = {});
  ~StateEstimator();                                          ///< Frees the kinematic copy.
  StateEstimator(const StateEstimator&) = delete;             ///< Not copyable.
  StateEstimator& operator=(const StateEstimator&) = delete;  ///< Not copyable.

  /// @brief The stance foot whose sole anchors the base, and its ground pose (z = 0, flat). Fused
  /// method: the initial anchor (the other sole is anchored by its load).
  void set_anchor(bool left, const Pose2& ground_pose);
  /// @brief Anchored method: anchor on `left` at its current estimated pose (call at touch-down).
  /// Fused method: nothing (the soles' loads anchor them).
  void reanchor(bool left);
  /// @brief The anchor (stance) foot is the left one.
  bool anchor_left() const { return anchor_left_; }

  /// @brief Estimate from the simulation's encoders (qpos/qvel of the hinge joints), IMU sensors
  /// and contacts. Does not modify `sim`.
  const EstimatedState& update(const mjData* sim);
  /// @brief The last estimate.
  const EstimatedState& state() const { return state_; }

 private:
  /// @brief One sole of the fused method: anchored (pose held), where, its weight.
  struct Anchor {
    bool on = false;
    Vec3 position = Vec3::Zero();  // world, z = 0
    double yaw = 0.0;
    double weight = 0.0;
    bool settling = false;    // loaded, followed until it has settled (weight 0)
    double loaded_for = 0.0;  // s, carried more than anchor_force this long without a break
  };
  FootContact foot_contact(const mjData* sim, int geom) const;
  void load_kinematics(const mjData* sim, const FootWrenches& fw, mjtNum* w_pelvis);
  void level_on_soles(const FootWrenches& fw, double time);  // estimation.tilt_from_soles
  bool flat_sole(int i, double force) const;
  void anchored_base();
  void fused_base(const mjData* sim, const FootWrenches& fw);
  void update_anchors(const FootWrenches& fw, double dt);
  void settle_anchors(const double f[2], double dt);    // estimation.settle_speed > 0
  void follow_untrusted(const double f[2], double dt);  // estimation.trust_time > 0
  void follow(int i);                            // sole i placed where the base puts it (z = 0)
  Vec3 anchored_base_position(double dt) const;  // weighted anchored soles, or dead reckoning
  Vec3 odometry_velocity(const FootWrenches& fw);
  void fuse_accelerometer(const mjData* sim, const Vec3& v_odo, bool have_odo);
  void com_and_feet(const mjtNum* w_pelvis);
  Vec3 site_position(int site) const;
  const mjModel* m_;
  mjData* d_;        // kinematic copy
  mjModel kin_m_{};  // m_ without geoms, for d_'s FK (fast_kinematics.hpp; reads no geom)
  SubtreeComJacobian com_jac_;  // = mj_jacSubtreeCom bit for bit
  StateEstimatorSettings s_;
  int lsite_, rsite_, lgeom_, rgeom_, floor_, imu_site_, quat_adr_, gyro_adr_, acc_adr_, root_;
  int lbody_, rbody_;
  bool anchor_left_ = true;
  Pose2 anchor_;
  FootWrenchEstimator foot_wrench_;
  Anchor feet_[2];                // fused method: left, right
  Vec3 rel_prev_ = Vec3::Zero();  // fused: left minus right sole by kinematics, last update
  bool have_rel_ = false;
  Vec3 base_ = Vec3::Zero();           // fused: the last base position (world)
  Vec3 imu_velocity_ = Vec3::Zero();   // fused: the IMU site's filtered velocity (world)
  Vec3 base_velocity_ = Vec3::Zero();  // fused: the last base velocity (world)
  double last_time_ = 0.0;
  bool started_ = false;
  Vec3 tilt_correction_ = Vec3::Zero();  // tilt from the soles: the filtered rotation vector
  double tilt_time_ = 0.0;               // its last update's time
  bool tilt_started_ = false;
  mjtNum* jac_;   // 3×nv
  mjtNum* jacr_;  // 3×nv
  EstimatedState state_;
};

}  // namespace cpwalk::mujoco
