#pragma once
/// @file
/// @brief The closed loop, written once over any Plant: the command schedule, the interaction
/// feedback (compensator and admittance, paper Fig. 2), WalkingController::step, the named log
/// columns, the per-cycle counters and the run summary.
///
/// Steppable one control cycle at a time (step()); run() is a loop over it. Between cycles a
/// caller (a live viewer) may replace the scenario's command (set_command()), request or stop
/// stepping (set_walk()) and add pushes and forces at the current time (push_now(), force_now()).

#include <chrono>
#include <functional>
#include <memory>
#include <optional>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/sim/plant.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {

/// @brief A plant, the walking controller and the scenario's schedule (see the file comment).
class ClosedLoop {
 public:
  /// @brief Called after each controller cycle (cycle index, its start time, the controller).
  using CycleHook = std::function<void(long cycle, double t, const WalkingController&)>;

  /// @brief Runs `scenario` (validated here; throws ConfigError) on `plant`, whose robot
  /// description the controller uses.
  ClosedLoop(const Scenario& scenario, std::unique_ptr<Plant> plant);

  /// @brief Runs one control cycle; false (nothing done) once done().
  bool step();
  /// @brief step() until done(); returns the log (as finish()).
  RunLog run();
  /// @brief The scenario's duration is over, or the robot fell.
  bool done() const { return fallen_ || time() > (cycles_ - 0.5) * period_; }
  /// @brief Ends the run (closes the plant's outputs) and returns the log with its summary.
  RunLog finish();

  /// @brief From the next cycle on, `command` (robot frame) replaces the scenario's commands.
  void set_command(const VelocityCommand& command);
  /// @brief Back to the scenario's command schedule.
  void clear_command() { command_.reset(); }
  /// @brief From the next cycle on, request (or not) stepping instead of `start_stepping`.
  void set_walk(bool walk) { walk_ = walk; }
  /// @brief An impulse (N·s, world frame; duration 0) or a push of `duration` s starting at time().
  void push_now(const std::array<double, 3>& impulse, double duration = 0.0);
  /// @brief A sustained force (and torque) on `target` from time() for `duration` s.
  void force_now(const ExternalForce& force);
  /// @brief Runs cycles only until `seconds` of simulated time (0: the scenario's duration).
  void set_duration(double seconds);

  /// @brief Called after each controller cycle; may be empty.
  void set_cycle_hook(CycleHook hook) { hook_ = std::move(hook); }

  /// @brief Start time of the next cycle (s): k T, plus what cycles of another period (a plant
  /// with variable periods, Plant::supports_variable_period) added.
  double time() const { return k_ * period_ + offset_; }
  /// @brief Cycles run so far.
  long cycles_run() const { return k_; }
  /// @brief The controller.
  const WalkingController& controller() const { return ctrl_; }
  /// @brief The controller, e.g. to switch its profiling on (not during a cycle).
  WalkingController& controller() { return ctrl_; }
  /// @brief The plant.
  const Plant& plant() const { return *plant_; }
  /// @brief The log so far (rows and counters; the summary's statistics are set by finish()).
  const RunLog& log() const { return log_; }
  /// @brief The last row (all columns of the table; those the plant does not write are 0).
  const LogRow& last_row() const { return row_; }

 private:
  Scenario sc_;
  std::unique_ptr<Plant> plant_;
  WalkingController ctrl_;
  Compensator compensator_;
  Admittance admittance_;
  double period_;
  long cycles_, k_ = 0;
  double offset_ = 0.0;    // s, time() − k T (cycles shorter than T)
  bool variable_ = false;  // the plant supports variable periods
  bool fallen_ = false;
  std::optional<VelocityCommand> command_;
  std::optional<bool> walk_;
  CycleHook hook_;
  RunLog log_;
  LogRow row_;
  std::vector<double> cycle_us_;
  std::chrono::steady_clock::duration wall_{};

  VelocityCommand feedback(double t, const ControllerInput& in);
  void add_correction(ControllerInput& in, const VelocityCommand& vc) const;
  PlantStep advance_plant(const ControllerInput& in, const ControllerOutput& out, double& elapsed);
  void count(const ControllerInput& in, const ControllerOutput& out, const PlantStep& ps,
             double elapsed);
  void write_row(const CommandSegment& cmd, const VelocityCommand& fb, const ControllerInput& in,
                 const ControllerOutput& out);
};

/// @brief The plant named `sim` for `scenario`: "lipm" here; "mujoco" with the MuJoCo adapter
/// (mujoco::make_mujoco_plant). Throws ConfigError for another name.
std::unique_ptr<Plant> make_lipm_plant(const Scenario& scenario);

}  // namespace cpwalk
