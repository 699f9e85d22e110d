#pragma once
/// @file
/// @brief The ideal robot: the exact CoM–CP dynamics of eq. (1) integrated with the ZMP the
/// controller commands, clamped to the real support polygon.
///
/// Clamping means an infeasible command has physical consequences. Also simulated: external
/// pushes and forces, model mismatch, measurement noise and delay.
///
/// External horizontal force F on the CoM: c̈ = ω²(c − p) + F/m = ω²(c − (p − F/(mω²))), so it
/// is integrated exactly as a shifted ZMP. An instantaneous push J changes ċ by J/m. Yaw and
/// feet are kinematic: the trunk follows the controller's yaw reference and the swing foot is
/// placed at the planned landing pose at touch-down.

#include <array>
#include <random>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/settings/plant_settings.hpp"

namespace cpwalk {

/// @brief True (not measured) state of the ideal robot (world frame).
struct LipmState {
  double time = 0.0;  ///< s
  /**@{*/
  Vec2 com{0, 0}, cp{0, 0};  ///< m, CoM and capture point
  /**@}*/
  Vec2 zmp{0, 0};  ///< m, the ZMP actually applied during the last cycle
  /**@{*/
  double yaw = 0.0, yaw_rate = 0.0;  ///< rad, rad/s: trunk yaw
  /**@}*/
  /**@{*/
  Pose2 left_foot, right_foot;  ///< sole-centre poses on the ground
  /**@}*/
  Support support = Support::kDouble;  ///< current support
  bool fallen = false;  ///< the CoM went LipmSimSettings::fall_com_distance beyond the support
};

/// @brief The ideal robot (see the file comment): a LIPM driven by the controller's output.
class LipmSimulator {
 public:
  /// @brief `robot` is the controller's model; the actual robot differs by the settings' scales.
  LipmSimulator(const RobotDescription& robot, const LipmSimSettings& settings);

  /// @brief Standing on both feet, CoM above the midpoint of the soles, at rest.
  void reset(const Pose2& mid = Pose2{});

  /// @brief The estimated state a robot would have now (noise, delay), without the command.
  ControllerInput measure() const;
  /// @brief Measured ZMP of the last cycle (noisy, delayed like the rest of the measurement).
  Vec2 measured_zmp() const;

  /// @brief Horizontal external force (N, world) at time t; set by the runner from the scenario.
  using ForceFunction = Vec2 (*)(double t, const void* user);
  /// @brief Sets the external force `f` (called with `user`); nullptr: none.
  void set_external_force(ForceFunction f, const void* user) {
    force_ = f;
    force_user_ = user;
  }
  /// @brief An instantaneous push (N·s, world, horizontal) applied at the next advance() at time t.
  void add_impulse(double t, const Vec2& impulse);

  /// @brief Integrate one control period with the controller's output (begin_cycle(),
  /// advance_within() the whole period, end_cycle()).
  void advance(const ControllerOutput& out, double period);
  /// @brief Starts a control cycle of `period` s under `out` (its substeps: period / time_step
  /// rounded, at least one). A cycle may end part-way (sub-cycle re-planning, docs/formulation.md).
  void begin_cycle(const ControllerOutput& out, double period);
  /// @brief Integrates whole substeps of the cycle, about `duration` s (at least one, at most
  /// the rest of the cycle); returns the cycle's time advanced so far, s.
  double advance_within(double duration);
  /// @brief The cycle's substeps are all done (its whole period advanced).
  bool cycle_complete() const { return cycle_done_ >= cycle_steps_; }
  /// @brief Ends the cycle where it is: the clock, the yaw (the reference at a complete cycle,
  /// interpolated part-way), the swing foot put down at `out.landing` when `touchdown` and
  /// out.touchdown_at_cycle_end (so exactly at the cycle's end, whatever its period), the fall
  /// check and the measurement sample.
  void end_cycle(const ControllerOutput& out, bool touchdown);
  /// @brief The true state now as a controller input (no noise, no delay; inside a cycle: the
  /// sub-cycle push check's fast signal). Time: the simulator's.
  ControllerInput true_input() const;

  /// @brief The true state.
  const LipmState& state() const { return state_; }
  /// @brief ω of the simulated robot (1/s), which differs from the controller's by the scales.
  double actual_omega() const { return omega_; }
  /// @brief Mass of the simulated robot (kg), the controller's times mass_scale.
  double actual_mass() const { return mass_; }
  /// @brief The real support polygon now (stance sole, or hull of both soles).
  Polygon2 support_polygon() const;

 private:
  RobotDescription robot_;
  LipmSimSettings s_;
  double omega_, mass_;
  LipmState state_;
  ForceFunction force_ = nullptr;
  const void* force_user_ = nullptr;
  std::vector<std::pair<double, Vec2>> impulses_;
  // measurement delay line of (com, com velocity, zmp, yaw, yaw rate)
  struct Sample {
    Vec2 com, vel, zmp;
    double yaw, yaw_rate;
  };
  std::vector<Sample> delay_;
  int delay_head_ = 0;
  double period_ = 0.0;  ///< s, the last control period advanced (for the freeze window)
  // the cycle being advanced (begin_cycle … end_cycle)
  double cycle_t0_ = 0.0, cycle_dt_ = 0.0, cycle_period_ = 0.0, cycle_yaw0_ = 0.0;
  int cycle_steps_ = 0, cycle_done_ = 0;
  Vec2 cycle_zmp_{0, 0};
  bool cycle_no_contact_ = false;
  Polygon2 cycle_poly_;
  std::mt19937_64 rng_;
  void push_sample();
};

}  // namespace cpwalk
