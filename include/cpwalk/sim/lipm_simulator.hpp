#pragma once
// The ideal robot: the exact CoM–CP dynamics of eq. (1) integrated with the ZMP the controller
// commands, clamped to the real support polygon (an infeasible command has physical
// consequences), external pushes and forces, model mismatch, measurement noise and delay.
//
// External horizontal force F on the CoM: c̈ = ω²(c − p) + F/m = ω²(c − (p − F/(mω²))), so it is
// integrated exactly as a shifted ZMP. An instantaneous push J changes ċ by J/m.
// Yaw and feet are kinematic: the trunk follows the controller's yaw reference and the swing foot
// is placed at the planned landing pose at touch-down.

#include <array>
#include <random>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/sim/lipm_simulator_settings.hpp"

namespace cpwalk {

/// True (not measured) state of the ideal robot.
struct LipmState {
  double time = 0.0;
  Vec2 com{0, 0}, cp{0, 0};  ///< m
  Vec2 zmp{0, 0};            ///< m, the ZMP actually applied during the last cycle
  double yaw = 0.0, yaw_rate = 0.0;
  Pose2 left_foot, right_foot;
  Support support = Support::kDouble;
  bool fallen = false;
};

class LipmSimulator {
 public:
  /// `robot` is the controller's model; the actual robot differs by the settings' scales.
  LipmSimulator(const RobotDescription& robot, const LipmSimSettings& settings);

  /// Standing on both feet, CoM above the midpoint of the soles, at rest.
  void reset(const Pose2& mid = Pose2{});

  /// The estimated state a robot would have now (noise, delay), without the command.
  ControllerInput measure() const;
  /// Measured ZMP of the last cycle (noisy, delayed like the rest of the measurement).
  Vec2 measured_zmp() const;

  /// Horizontal external force (N, world) at time t; set by the runner from the scenario.
  using ForceFunction = Vec2 (*)(double t, const void* user);
  void set_external_force(ForceFunction f, const void* user) {
    force_ = f;
    force_user_ = user;
  }
  /// An instantaneous push (N·s, world, horizontal) applied at the next advance() at time t.
  void add_impulse(double t, const Vec2& impulse);

  /// Integrate one control period with the controller's output.
  void advance(const ControllerOutput& out, double period);

  const LipmState& state() const { return state_; }
  double actual_omega() const { return omega_; }
  double actual_mass() const { return mass_; }
  /// The real support polygon now (stance sole, or hull of both soles).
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
  std::mt19937_64 rng_;
  void push_sample();
};

}  // namespace cpwalk
