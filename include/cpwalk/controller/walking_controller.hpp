#pragma once
/// @file
/// @brief The walking controller: one call per control cycle (Fig. 2 of the paper without the
/// compensator).
///
/// Given the estimated state and a velocity command it solves the orientation QP, substitutes
/// its footstep yaws into the translation QP, and returns the CoM/CP/ZMP references, the support
/// foot, the re-planned landing pose and the swing-foot trajectory.
///
/// Gait: the robot starts standing on both feet (a CP balance law keeps the ZMP in the hull of
/// the soles). When stepping is requested, one double-support step (T_sp, CoP free in the hull
/// of both soles) shifts the weight, then single-support steps of T_sp alternate. Support
/// switches at step boundaries (fixed step timing, as in the paper).
///
/// Errors: the constructor throws ConfigError on bad settings; step() never throws and never
/// returns NaN: bad input or a failed QP gives a status and the last safe plan.

#include <array>

#include "cpwalk/gait/swing_foot.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"
#include "cpwalk/settings/controller_settings.hpp"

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
  int late_cycles = 0;  ///< cycles the current step's end has waited for a late swing contact
  /** @brief m: the distance of the measured CP (after the delay compensation) from the CP the
   *  last cycle predicted for now (out.cp_ref of the last cycle); 0 when there is no prediction. */
  double cp_error = 0.0;
  /** @brief Push recovery is on this cycle (WalkingControllerSettings::push_recovery_trigger):
   *  whole sole, no landing freeze, and the step may wait for the swing foot. */
  bool push_recovery = false;
  int extended_cycles = 0;  ///< cycles the current step's end has waited in push recovery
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

/// @brief The walking controller (see the file comment): construct once, call step() every T.
class WalkingController {
 public:
  /// @brief Validates settings and robot (throws ConfigError naming the field), allocates
  /// everything.
  WalkingController(const WalkingControllerSettings& settings, const RobotDescription& robot);

  /// @brief One control cycle. Allocates nothing, never throws.
  const ControllerOutput& step(const ControllerInput& in);

  /// @brief Re-configure both QPs' solver settings (e.g. the iteration cap or time budget) between
  /// cycles. Throws ConfigError naming the bad field; not for use inside a cycle.
  void set_qp_settings(const qp::QpSettings& s);

  /// @brief The output of the last cycle.
  const ControllerOutput& output() const { return out_; }
  /// @brief The settings in use.
  const WalkingControllerSettings& settings() const { return s_; }
  /// @brief The robot description in use.
  const RobotDescription& robot() const { return robot_; }
  /// @brief The orientation QP (its last problem and result).
  const OrientationMpc& orientation_mpc() const { return orientation_; }
  /// @brief The translation QP (its last problem and result).
  const TranslationMpc& translation_mpc() const { return translation_; }
  /// @brief True when the last cycle solved both QPs (so their last_problem() is this cycle's).
  bool solved_qps_last_cycle() const { return solved_last_; }

 private:
  bool input_valid(const ControllerInput& in) const;
  VelocityCommand saturate(const VelocityCommand& c, bool& saturated);
  void standing_cycle(const ControllerInput& in);
  void stepping_cycle(const ControllerInput& in);
  void fallback(const ControllerInput& in, CycleStatus why);
  Polygon2 support_polygon(const ControllerInput& in) const;

  WalkingControllerSettings s_;
  RobotDescription robot_;
  int ns_, m_;
  double omega_;
  LipmDiscrete lipm_;
  OrientationMpc orientation_;
  TranslationMpc translation_;
  SupportRegion sole_region_;
  ControllerOutput out_;
  // gait state
  GaitMode mode_ = GaitMode::kStanding;
  Support step0_ = Support::kDouble;  // support of the current step
  Support first_stance_ = Support::kLeft;
  int j_ = 0;
  int late_wait_ = 0;    // cycles the end of the current step has waited (late touch-down)
  int extend_wait_ = 0;  // cycles the end of the current step has waited (push recovery)
  SupportRegion full_sole_region_;
  // Push recovery: the CP that the last cycle predicted for this one, the end of the recovery,
  // and whether the last solve's landing was held back by the swing foot's reach.
  Vec2 cp_prediction_{0, 0};
  bool have_cp_prediction_ = false;
  double recovery_until_ = -kInf;
  // m: outward / inward CP offset from a left (0) / right (1) foot that has just landed that the
  // steps after it can still capture (push recovery's step extension).
  std::array<double, 2> capture_out_{}, capture_in_{};
  double cp_growth_ = 1.0;  // e^{ωT}: the CP's growth over a cycle about a fixed ZMP (eq. 1)
  Vec2 cp_error_{0, 0};     // measured CP minus the last cycle's prediction for it (m)
  long cycle_ = 0, step_id_ = 0;
  bool have_landing_ = false;
  VelocityCommand applied_command_{0, 0, 0};  // last command after rate limiting
  Pose2 landing_;
  SwingFootTrajectory swing_;
  Vec2 last_zmp_{0, 0};
  bool have_last_zmp_ = false;
  // ZMP references of the last cycles (measurement delay compensation), newest at zmp_head_.
  std::array<Vec2, kMaxDelayCompensation> zmp_history_{};
  int zmp_head_ = 0, zmp_count_ = 0;
  /** @brief The input with its CoM state predicted `measurement_delay_cycles` forward. */
  ControllerInput compensate_delay(const ControllerInput& in) const;
  /** @brief One cycle on a validated input: command saturation, gait initiation, the MPCs. */
  void step_valid(const ControllerInput& in);
  double yaw_acc_ = 0.0;
  bool solved_last_ = false;
  // last safe plan (for fallback)
  VecX plan_zmp_x_, plan_zmp_y_, plan_com_x_, plan_com_y_, plan_cp_x_, plan_cp_y_;
  int plan_len_ = 0, plan_age_ = 0;
  static constexpr int kMaxPlanAge = 5;
};

/// @brief Name of a cycle status, e.g. "fallback_capture" (for logs and messages).
std::string_view to_string(CycleStatus s);

}  // namespace cpwalk
