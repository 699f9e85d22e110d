#pragma once
/// @file
/// @brief What a robot implements to be driven by the closed loop (ClosedLoop): measure, apply
/// the controller's output for one control period, report contacts and falls, the forces the
/// interaction feedback reads, and write its own log columns.
///
/// A plant runs its own inner rates inside advance(): the ideal robot (LipmPlant) integrates the
/// LIPM at `lipm.time_step`; the full robot (mujoco::MujocoPlant) steps the physics at 1 kHz and
/// the whole-body IK at `mujoco.ik_period`. Measurement faults (noise, delay, a frozen estimate)
/// are the plant's: they degrade what measure() returns (docs/faults.md).

#include <cstddef>
#include <string>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/sim/log_columns.hpp"
#include "cpwalk/sim/run_summary.hpp"

namespace cpwalk {

/// @brief What the interaction feedback reads this cycle, robot frame (docs/interaction.md).
struct InteractionSensing {
  Vec2 zmp_error{0, 0};      ///< m, the ZMP compensator's input (a felt force as F/(m ω²))
  double moment = 0.0;       ///< N·m, vertical moment the compensator reads
  Vec2 hand_force{0, 0};     ///< N, horizontal force on the hands (the admittance's input)
  double hand_moment = 0.0;  ///< N·m, vertical moment on the hands
};

/// @brief What happened during one control period.
struct PlantStep {
  bool touchdown = false;  ///< a swing foot landed (a footstep was placed)
  bool fallen = false;     ///< the robot has fallen (the loop stops)
};

/// @brief A robot driven by ClosedLoop (see the file comment). Not copyable.
class Plant {
 public:
  Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;
  virtual ~Plant() = default;

  /// @brief "lipm" or "mujoco" (summary.json's `sim`).
  virtual std::string name() const = 0;
  /// @brief The robot description the controller is built with.
  virtual const RobotDescription& robot() const = 0;
  /// @brief How many columns of the table (a prefix, log_columns.hpp) this plant writes.
  virtual std::size_t log_column_count() const = 0;

  /// @brief The controller's input at time `t` (the start of a cycle): CoM, velocity, yaw, feet,
  /// swing-foot contact; `last` is the controller's previous output. The command is not set.
  virtual ControllerInput measure(double t, const ControllerOutput& last) = 0;
  /// @brief The interaction feedback's input for the cycle just measured (`in`: measure()'s).
  virtual InteractionSensing sense_interaction(double t, const ControllerInput& in) = 0;
  /// @brief Applies `out` (computed from `in`) and advances one control period.
  virtual PlantStep advance(const ControllerInput& in, const ControllerOutput& out) = 0;
  /// @brief The plant runs a cycle of any period up to the control period and can end one
  /// part-way (advance_checked()): ClosedLoop then honours ControllerOutput::cycle_period and
  /// the sub-cycle push checks (docs/formulation.md, "Step timing off the cycle grid"). Default:
  /// false (the full robot: its physics, IK and estimator run on the fixed cycle).
  virtual bool supports_variable_period() const { return false; }
  /// @brief Applies `out` for `period` s, checking every `check_interval` s (0: never) whether
  /// `ctrl.replan_due()` on the true state at that instant: then the cycle ends there (no
  /// touch-down). Sets `elapsed` to the time advanced. Default: advance() (elapsed = period).
  virtual PlantStep advance_checked(const ControllerInput& in, const ControllerOutput& out,
                                    double period, double check_interval,
                                    const WalkingController& ctrl, double& elapsed) {
    (void)check_interval;
    (void)ctrl;
    elapsed = period;
    return advance(in, out);
  }
  /// @brief Writes the plant's columns of the cycle just advanced: the state at the cycle's
  /// start, the applied ZMP, feet, contacts, external force, `fallen` and its own extra columns.
  virtual void write_log(LogRow& row) const = 0;

  /// @brief A push (or an instantaneous impulse when its duration is 0) from now on.
  virtual void add_push(const Push& push) = 0;
  /// @brief A sustained external force from now on (throws ConfigError on an unknown target).
  virtual void add_force(const ExternalForce& force) = 0;

  /// @brief False while the robot may not step (the full robot lifted, or put down and not yet
  /// balanced: docs/stabilizer.md, "Contact loss"): the loop then stops the controller's stepping
  /// and does not request it. Read at the start of each cycle, after measure(). Default: true.
  virtual bool stepping_allowed() const { return true; }
  /// @brief A correction the plant adds to the velocity command (robot frame) this cycle, from
  /// `in` (measure()'s, with the command and `walk` set): the full robot's velocity integral
  /// (mujoco.velocity_integral, docs/stabilizer.md). Called once per cycle after
  /// stepping_allowed(). Default: none (the ideal robot).
  virtual VelocityCommand command_correction(const ControllerInput& in) {
    (void)in;
    return VelocityCommand{};
  }
  /// @brief Adds the plant's numbers to the summary at the end of a run (default: none).
  virtual void summarize(RunSummary&) const {}
  /// @brief Ends the run (e.g. closes a video); called once by ClosedLoop::finish().
  virtual void finish() {}
};

}  // namespace cpwalk
