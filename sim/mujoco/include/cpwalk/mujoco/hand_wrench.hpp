#pragma once
/// @file
/// @brief The external wrench a partner applies to the hands, measured by the wrist force/torque
/// sensors of the full robot (issue 4: the admittance input), with the hands' own weight and
/// inertial load removed.

#include <mujoco/mujoco.h>

#include <string>

#include "cpwalk/core/types.hpp"

namespace cpwalk::mujoco {

/// @brief Names of the hand bodies and wrist sensors in the model, and the body about whose
/// vertical axis the moment is taken.
struct HandWrenchSettings {
  /**@{*/
  /// @brief Hand bodies (each carries its wrist sensors' site).
  std::string left_hand_body = "l_hand", right_hand_body = "r_hand";
  /**@}*/
  /**@{*/
  /// @brief Wrist force sensors (MuJoCo `force`, site frame).
  std::string left_force_sensor = "l_wrist_force", right_force_sensor = "r_wrist_force";
  /**@}*/
  /**@{*/
  /// @brief Wrist torque sensors (MuJoCo `torque`, site frame).
  std::string left_torque_sensor = "l_wrist_torque", right_torque_sensor = "r_wrist_torque";
  /**@}*/
  std::string root_body = "pelvis";  ///< the vertical moment is taken about this body's z axis
};

/// @brief The measured external wrench on both hands, world frame.
struct HandWrench {
  Vec3 force = Vec3::Zero();     ///< N, sum over both hands
  double vertical_moment = 0.0;  ///< N·m, about the vertical through the root body
};

/// @brief Wrist F/T sensors → external wrench on the hands.
///
/// Newton's law for a hand of mass m whose wrist sensor reads f (site frame, rotation R):
/// F_ext = m (a − g) − R f, with a − g the hand's proper acceleration (`mj_objectAcceleration`,
/// from the model's kinematics). The external torque about the hand's CoM is
/// −R τ − (p_site − p_com) × R f, neglecting the hand's rotational inertia (0.15 kg hands). The
/// vertical moment sums both hands' torques and the moments of their forces about the root body's
/// vertical axis. Checked against forces applied through `xfrc_applied` in
/// tests/mujoco/test_interaction_mujoco.cpp.
class HandWrenchEstimator {
 public:
  /// @brief Throws ConfigError naming a missing body or sensor, or a sensor on another body.
  explicit HandWrenchEstimator(const mjModel* model, const HandWrenchSettings& settings = {});
  /// @brief The wrench of the state whose sensors `d` holds (after mj_forward or mj_step: the
  /// sensor values and the accelerations then belong to the same, pre-integration state).
  HandWrench measure(const mjData* d) const;

 private:
  struct Hand {
    int body = -1, site = -1, force_adr = -1, torque_adr = -1;
  };
  const mjModel* m_;
  Hand hands_[2];
  int root_ = -1;
};

}  // namespace cpwalk::mujoco
