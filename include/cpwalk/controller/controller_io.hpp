#pragma once
/// @file
/// @brief The walking controller's input and output (ControllerInput, ControllerOutput, their
/// enums); walking_controller.hpp includes it.

#include <string_view>

#include "cpwalk/core/types.hpp"
#include "cpwalk/gait/swing_foot.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk {

/// @brief What the robot measures of the swing foot's contact with the ground.
enum class SwingContact : int {
  kUnknown = 0,    ///< not measured (ideal robot): touch-down is time-driven
  kNoContact = 1,  ///< the swing foot is off the ground: the end of the step may wait for it
  kTouching = 2,   ///< in contact, carrying little of the weight
  kLoaded = 3,     ///< carrying its share of the weight: landed (late in a step: early)
};

/// @brief The estimated state and the command for one cycle (world frame).
struct ControllerInput {
  double time = 0.0;        ///< s
  Vec3 com{0, 0, 0};        ///< m (z is informative; the LIPM uses z_c)
  Vec2 com_velocity{0, 0};  ///< m/s
  double yaw = 0.0;         ///< rad, trunk (CoM frame) yaw
  double yaw_rate = 0.0;    ///< rad/s
  /**@{*/
  Pose2 left_foot, right_foot;  ///< sole-centre poses on the ground (or as last placed)
  /**@}*/
  VelocityCommand command;  ///< robot frame
  bool walk = true;         ///< request stepping (latched: once stepping, the robot steps)
  /** @brief The swing foot's measured contact at the start of the cycle (contact-triggered
   *  touch-down: WalkingControllerSettings::early_touchdown_window, late_touchdown_max_cycles). */
  SwingContact swing_contact = SwingContact::kUnknown;
  /** @brief m, ≥ 0: added to WalkingControllerSettings::push_recovery_trigger this cycle, the
   *  measured CP's normal deviation from the plan as the plant measures it (the full robot's
   *  `mujoco.push_trigger`; docs/stabilizer.md). 0: the fixed trigger (the ideal robot). */
  double push_trigger_allowance = 0.0;
  /** @brief m/s (vx, vy) and rad/s (wz), ≥ 0: this cycle's command limits are
   *  WalkingControllerSettings::velocity_limits plus these, at most the step bounds' speeds
   *  (command_limits_with_margin(); the full robot's velocity integral with
   *  `mujoco.velocity_integral.beyond_limits`, docs/stabilizer.md). 0: the limits. */
  VelocityCommand command_limit_margin{0.0, 0.0, 0.0};
};

/// @brief Outcome of a control cycle (log.csv writes the integer value).
enum class CycleStatus : int {
  kOk = 0,                    ///< both QPs solved: the new plan
  kFallbackPreviousPlan = 1,  ///< a QP failed: the previous plan, shifted by one cycle
  kFallbackCapture = 2,       ///< no usable plan: ZMP at the point of the support closest to ξ
  kInvalidInput = 3,          ///< NaN/inf or inconsistent input: last safe plan kept
};

/// @brief Standing on both feet (CP balance law) or stepping (the MPC).
enum class GaitMode : int {
  kStanding = 0,  ///< standing on both feet, ZMP from the CP balance law
  kStepping = 1   ///< stepping, references from the two MPC QPs
};

/// @brief The references and diagnostics of one cycle (world frame).
struct ControllerOutput {
  CycleStatus status = CycleStatus::kOk;  ///< outcome of the cycle
  GaitMode mode = GaitMode::kStanding;    ///< gait mode during the cycle
  bool command_saturated = false;         ///< clipped by the velocity limits or their rate limits
  VelocityCommand command;                ///< the command after saturation and rate limiting
  Support support = Support::kDouble;     ///< support during the cycle
  long step_index = 0;                    ///< steps started since the controller was created
  double phase = 0.0;                     ///< elapsed fraction of the current step, [0, 1)
  bool touchdown_at_cycle_end = false;    ///< the swing foot lands at the end of this cycle
  /** @brief The input reported the swing foot in contact late in the step (early touch-down):
   *  the next footstep is fixed where the foot is; the support switches on time. */
  bool early_touchdown = false;
  /** @brief The step ended at the swing foot's measured touch-down, before its planned end
   *  (WalkingControllerSettings::contact_switch_window): the support switched in this cycle. */
  bool contact_switch = false;
  int late_cycles = 0;  ///< cycles the current step's end has waited for a late swing contact
  /** @brief m: the distance of the measured CP (after the delay compensation) from the CP the
   *  last cycle predicted for now (out.cp_ref of the last cycle); 0 when there is no prediction. */
  double cp_error = 0.0;
  /** @brief Push recovery is on this cycle (WalkingControllerSettings::push_recovery_trigger):
   *  whole sole, no landing freeze, and the step may wait for the swing foot. */
  bool push_recovery = false;
  /** @brief Cycles the current step lasts beyond step_duration (push recovery's extension, or
   *  the step timing adaptation's later touch-down); 0 when it ends on time or early. */
  int extended_cycles = 0;
  /** @brief s, from this cycle's start to the current step's planned touch-down (the step timing
   *  adaptation's decision; 0 in double support). */
  double step_time_left = 0.0;
  /** @brief s, how long this cycle lasts: sampling_time, or less when the step timing's
   *  touch-down is off the cycle grid (WalkingControllerSettings::continuous_touchdown, on a
   *  plant with variable periods: WalkingController::set_variable_period). */
  double cycle_period = 0.0;
  // References: ZMP over [t, t+T]; CoM, CP and yaw at t+T.
  Vec2 zmp_ref{0, 0};           ///< m, ZMP reference over [t, t+T]
  Vec3 com_ref{0, 0, 0};        ///< m, CoM reference at t+T (z = z_c)
  Vec2 com_velocity_ref{0, 0};  ///< m/s, CoM velocity reference at t+T
  Vec2 cp_ref{0, 0};            ///< m, CP reference at t+T
  /**@{*/
  double yaw_ref = 0.0, yaw_rate_ref = 0.0;  ///< rad, rad/s: trunk yaw references at t+T
  /**@}*/
  Pose2 stance_foot;                     ///< current footstep (in double support: the mid pose)
  Pose2 landing;                         ///< planned landing pose of the swing foot (next footstep)
  SwingFootState swing;                  ///< at time t (in double support: the next lifting foot)
  SwingFootTrajectory swing_trajectory;  ///< evaluate at any t in [t, t+T] for the IK
  qp::QpStatus orientation_status = qp::QpStatus::kOptimal;  ///< status of the orientation QP
  qp::QpStatus translation_status = qp::QpStatus::kOptimal;  ///< status of the translation QP
  /**@{*/
  /// @brief QP iterations of both QPs, and active constraints of the translation QP at its optimum.
  int orientation_iterations = 0, translation_iterations = 0, active_constraints = 0;
  /**@}*/
  /**@{*/
  double orientation_us = 0.0, translation_us = 0.0, total_us = 0.0;  ///< wall time, µs
  /**@}*/
};

/// @brief Name of a cycle status, e.g. "fallback_capture" (for logs and messages).
std::string_view to_string(CycleStatus s);

}  // namespace cpwalk
