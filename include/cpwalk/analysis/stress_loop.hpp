#pragma once
/// @file
/// @brief A long closed loop of varied walking on the ideal robot, for worst-case timing
/// (`cpwalk bench --worst`) and allocation tests: commands that change every few seconds
/// (forward, backward, sideways, turning, standing still, beyond the limits), pushes in random
/// directions and occasional invalid inputs, restarting after a fall.

#include <cstdint>
#include <memory>
#include <random>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

namespace cpwalk {

/// @brief What the stress loop does (SI units).
struct StressLoopSettings {
  double segment_duration = 4.0;  ///< s, a new command every segment
  double push_period = 5.0;       ///< s between pushes (the push lands mid-period)
  double min_impulse = 1.0;       ///< N·s, smallest push
  double max_impulse = 4.0;       ///< N·s, largest push
  int invalid_every = 1009;       ///< cycles between inputs with a NaN CoM (0: none)
  std::uint64_t seed = 12345;     ///< random commands, push directions and sizes
  /// @brief Throws ConfigError naming the field.
  void validate() const;
};

/// @brief The loop: prepare() gives the next input, the caller runs the controller's step() on
/// it (timing or counting that call only), finish() advances the robot. Neither prepare() nor
/// finish() allocates, except finish() after a fall, which restarts robot and controller.
class StressLoop {
 public:
  /// @brief Throws ConfigError on bad settings (the controller's or the loop's).
  StressLoop(const WalkingControllerSettings& controller, const RobotDescription& robot,
             const StressLoopSettings& settings = {});
  /// @brief The input of the next cycle.
  const ControllerInput& prepare();
  /// @brief The controller to step with prepare()'s input (replaced after a fall).
  WalkingController& controller() { return *controller_; }
  /// @brief Advances the ideal robot by one control period with the controller's output.
  /// Returns true when the robot fell and loop restarted from standing.
  bool finish(const ControllerOutput& out);

  long cycles() const { return cycles_; }      ///< cycles finished
  long restarts() const { return restarts_; }  ///< falls (each restarted the loop)
  /// @brief Cycles since the last push (a large number before the first).
  long cycles_since_push() const { return since_push_; }
  /// @brief The current controller's first cycle (lazy set-up; not representative).
  bool first_cycle() const { return since_start_ == 0; }

 private:
  void restart();
  WalkingControllerSettings cs_;
  RobotDescription robot_;
  StressLoopSettings s_;
  std::unique_ptr<WalkingController> controller_;
  std::unique_ptr<LipmSimulator> sim_;
  std::mt19937_64 rng_;
  ControllerInput in_;
  VelocityCommand command_{};
  long cycles_ = 0, restarts_ = 0, since_start_ = 0, since_push_ = 1L << 40;
  int per_segment_ = 1, push_every_ = 1;
};

}  // namespace cpwalk
