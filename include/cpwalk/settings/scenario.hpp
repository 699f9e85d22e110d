#pragma once
/// @file
/// @brief A scenario: what to run (duration, velocity commands, pushes, forces) and overrides of
/// the controller, robot and simulator settings.
///
/// Loaded from YAML (docs/scenarios.md).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "cpwalk/core/choice.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/settings/controller_settings.hpp"
#include "cpwalk/settings/interaction_settings.hpp"
#include "cpwalk/settings/plant_settings.hpp"
#include "cpwalk/settings/stabilizer_settings.hpp"

namespace cpwalk {

/// @brief The simulators a scenario runs on: the ideal robot (`lipm:`) and the full robot
/// (`mujoco:`). The one list behind `--sim` and the sweep's `sim`.
struct SimulatorNames {
  static constexpr std::array<std::string_view, 2> kNames{"lipm", "mujoco"};  ///< names
};
/// @brief A simulator's name.
using SimulatorName = Choice<SimulatorNames>;

/// @brief Piecewise-constant velocity command from time t on (robot frame).
struct CommandSegment {
  double t = 0.0;   ///< s
  double vx = 0.0;  ///< m/s
  double vy = 0.0;  ///< m/s
  double wz = 0.0;  ///< rad/s
  /** @brief Field-wise equality. */
  bool operator==(const CommandSegment&) const = default;
};

/// @brief A push: impulse (N·s, world frame) spread over `duration` (0 = instantaneous velocity
/// jump).
struct Push {
  double t = 0.0;                          ///< s
  std::array<double, 3> impulse{0, 0, 0};  ///< N·s, world frame
  double duration = 0.0;                   ///< s
  /** @brief Field-wise equality. */
  bool operator==(const Push&) const = default;
};

/// @brief A sustained external force and torque (world frame) applied from t for `duration`.
struct ExternalForce {
  double t = 0.0;                         ///< s
  double duration = 0.0;                  ///< s
  std::string target = "com";             ///< "com", "hands", or a body name (full robot)
  std::array<double, 3> force{0, 0, 0};   ///< N, world frame
  std::array<double, 3> torque{0, 0, 0};  ///< N·m, world frame
  /** @brief Field-wise equality. */
  bool operator==(const ExternalForce&) const = default;
};

/// @brief The robot lifted by its pelvis and put down again (full robot only: the ideal robot, a
/// point mass on a massless leg, ignores it; docs/mujoco.md, "Lifts"). From `t` the pelvis is
/// raised by `height` over `ramp`, held there for `duration`, and lowered over `ramp`. Lifts are
/// sorted by `t`; one that starts while another is on replaces it (from its own profile).
struct Lift {
  double t = 0.0;         ///< s, the raise starts
  double height = 0.05;   ///< m, above the pelvis height at `t`
  double duration = 2.0;  ///< s at full height
  double ramp = 0.5;      ///< s to raise, and again to lower
  /** @brief s, when the lowering ends (the lift is over). */
  double end() const { return t + 2.0 * ramp + duration; }
  /** @brief Field-wise equality. */
  bool operator==(const Lift&) const = default;
};

/// @brief What to run and the settings to run it with (a scenario YAML file, docs/scenarios.md).
struct Scenario {
  std::string name = "scenario";  ///< scenario name (in the summary)
  double duration = 10.0;         ///< s
  double start_stepping = 0.0;    ///< s: the robot stands on both feet until then, then steps
  std::vector<CommandSegment> commands;  ///< sorted by t; before the first: zero
  std::vector<Push> pushes;              ///< impulsive pushes
  std::vector<ExternalForce> forces;     ///< sustained external forces
  std::vector<Lift> lifts;               ///< the robot lifted by the pelvis (full robot only)
  WalkingControllerSettings controller;  ///< controller settings
  RobotDescription robot;                ///< the robot as the controller models it
  LipmSimSettings lipm;                  ///< the ideal robot (--sim lipm)
  MujocoSimSettings mujoco;              ///< the full robot (--sim mujoco)
  /** @brief Interaction (paper Fig. 2, Sec. III-B), feedback velocities added to the command: the
   *  ZMP/moment-error compensator. */
  CompensatorSettings compensator;
  AdmittanceSettings admittance;  ///< interaction: the hand-force admittance
  /** @brief The stabilizer between the controller and the full robot's IK (docs/stabilizer.md);
   *  off by default, ignored by the ideal robot. */
  StabilizerSettings stabilizer;
  /** @brief Field-wise equality. */
  bool operator==(const Scenario&) const = default;

  /// @brief Command in force at time t (zero before the first segment).
  CommandSegment command_at(double t) const;
  /// @brief Throws ConfigError naming the field: non-positive duration, unsorted commands, NaN
  /// values, negative push durations, unknown force target kinds, unsorted lifts, and the
  /// nested settings' validate().
  void validate() const;
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, CommandSegment& s) {
  v("t", s.t, "s");
  v("vx", s.vx, "m/s, robot frame");
  v("vy", s.vy, "m/s, robot frame");
  v("wz", s.wz, "rad/s");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, Push& s) {
  v("t", s.t, "s");
  v("impulse", s.impulse, "N*s, world frame");
  v("duration", s.duration, "s, 0 = instantaneous");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, ExternalForce& s) {
  v("t", s.t, "s");
  v("duration", s.duration, "s");
  v("target", s.target, "com | hands | body name");
  v("force", s.force, "N, world frame");
  v("torque", s.torque, "N*m, world frame");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, Lift& s) {
  v("t", s.t, "s, the raise starts");
  v("height", s.height, "m, pelvis raised by this, in [0.001, 0.3]");
  v("duration", s.duration, "s at full height");
  v("ramp", s.ramp, "s to raise, and to lower, >= 0.05");
}

/// @brief Calls `v(key, field, description)` for every field of `s`, nested settings as one
/// field each (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, Scenario& s) {
  v("name", s.name, "scenario name");
  v("duration", s.duration, "s");
  v("start_stepping", s.start_stepping, "s, stepping starts at this time");
  v("commands", s.commands, "piecewise-constant velocity commands");
  v("pushes", s.pushes, "impulsive pushes");
  v("forces", s.forces, "sustained external forces");
  v("lifts", s.lifts, "full robot only: lifted by the pelvis and put down (lipm ignores it)");
  v("controller", s.controller, "controller settings overrides");
  v("robot", s.robot, "robot description overrides");
  v("lipm", s.lipm, "ideal-robot simulator overrides");
  v("mujoco", s.mujoco, "full-robot simulator overrides");
  v("compensator", s.compensator, "ZMP/moment-error compensator (feedback velocity)");
  v("admittance", s.admittance, "hand-force admittance (velocity command)");
  v("stabilizer", s.stabilizer,
    "full robot only: the stabilizer at the IK rate (docs/stabilizer.md), off by default");
}

}  // namespace cpwalk
