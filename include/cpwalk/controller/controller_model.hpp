#pragma once
/// @file
/// @brief The walking controller's model: what is built once, at construction, from the settings
/// and the robot (Pinocchio's Model/Data split: the state parts in gait_clock.hpp,
/// push_recovery.hpp, delay_line.hpp, fallback_plan.hpp and command_limiter.hpp change every
/// cycle; the MPCs keep their own per-phase factorizations and workspaces).

#include "cpwalk/gait/swing_foot.hpp"
#include "cpwalk/model/capture_range.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk {

/// @brief Steps after the landing that push recovery's lateral capture range counts on
/// (docs/formulation.md, "Push recovery").
inline constexpr int kPushRecoveryCaptureSteps = 3;

/// @brief What the walking controller builds once (read-only in a cycle; only
/// WalkingController::set_qp_settings changes `settings.qp`, between cycles).
struct ControllerModel {
  /// @brief Validates settings and robot (validate_controller_setup: throws ConfigError naming
  /// the field) and derives the rest.
  ControllerModel(const WalkingControllerSettings& settings, const RobotDescription& robot);

  WalkingControllerSettings settings;  ///< the settings in use
  RobotDescription robot;              ///< the robot in use
  int samples_per_step;                ///< n_s = T_sp / T
  StepTimeCycles step_cycles;          ///< cycles of the shortest and the longest step
  int steps;                           ///< m, steps in the horizon
  double omega;                        ///< 1/s, √(g/z_c)
  LipmDiscrete lipm;                   ///< eq. (3) over one control cycle T
  double cp_growth;                    ///< e^{ωT}: the CP's growth over a cycle about a fixed ZMP
  /** @brief Push recovery's step extension: the CP offsets from a foot that has just landed that
   *  the kPushRecoveryCaptureSteps steps after it can still capture (model/capture_range.hpp). */
  LateralCaptureRange capture;
  /** @brief The swing path's keep-out (gait/swing_foot.hpp, eq. S2): the sole polygon and
   *  `step_bounds.sole_clearance`; the controller sets the stance pose every cycle. */
  SwingKeepOut swing_keep_out;
};

}  // namespace cpwalk
