#pragma once
/// @file
/// @brief Settings of the full-robot simulation (the MuJoCo adapter, sim/mujoco).
///
/// Plain values only: the core library knows them so that scenario files can set them, but
/// nothing here needs MuJoCo.

#include <cstdint>
#include <string>

namespace cpwalk {

/// @brief Settings of the full-robot simulation (a scenario's `mujoco:` section).
struct MujocoSimSettings {
  std::string model;  ///< MJCF path; empty: the shipped models/icub_like/icub_like.xml
  std::string robot;  ///< robot description YAML; empty: robot.yaml next to the model
  std::string keyframe = "walk_ready";  ///< initial state
  double ik_period = 0.005;             ///< s, IK and joint setpoint update period
  /** @brief L in x̂ = x_ref + L (x_measured − x_ref): how much of the estimated CoM and CP
   *  the controller sees beyond its own reference (1: all of it; docs/mujoco.md). */
  double state_feedback_gain = 0.1;
  double yaw_feedback_gain = 0.1;  ///< the same for the trunk yaw and yaw rate
  /** @brief s, time constant of the filter that estimates the slowly varying part of the measured
   * yaw and yaw rate minus their references, which is not fed back (0: none; docs/mujoco.md) */
  double yaw_bias_time_constant = 1.28;
  double contact_threshold = 20.0;   ///< N, a foot is in contact above this normal force
  double fall_pelvis_height = 0.35;  ///< m, a fall below this pelvis height
  /** @brief m/s: a foot that should be on the ground and carries no load (late touch-down) is
   *  lowered below the ground at this speed (and raised back at it once in contact) … */
  double touchdown_descent_speed = 0.1;
  double touchdown_max_depth = 0.01;  ///< m, … down to at most this depth below the ground
  /** @brief The swing foot has touched down (early touch-down, controller.early_touchdown_window)
   *  when it carries more than this fraction of the total normal force. */
  double touchdown_load_fraction = 0.5;
  std::string push_body = "chest";  ///< body that receives pushes and `com` forces
  // Degraded state estimate (faults, docs/faults.md): applied to what the controller is given.
  double noise_com_velocity = 0.0;  ///< m/s, std-dev of Gaussian noise on the CoM velocity
  int delay_cycles = 0;             ///< control cycles of delay of the state estimate
  /** @brief s: from this time on the estimate is stuck at its last value for `freeze_cycles`
   *  control cycles (negative: never). */
  double freeze_time = -1.0;
  int freeze_cycles = 3;   ///< control cycles the frozen estimate lasts
  std::uint64_t seed = 1;  ///< noise seed (runs are deterministic)
  /** @brief Field-wise equality. */
  bool operator==(const MujocoSimSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, MujocoSimSettings& s) {
  v("model", s.model, "MJCF model path, empty = the shipped iCub-like model");
  v("robot", s.robot, "robot description YAML, empty = robot.yaml next to the model");
  v("keyframe", s.keyframe, "initial keyframe of the model");
  v("ik_period", s.ik_period, "s, IK and joint setpoint period");
  v("state_feedback_gain", s.state_feedback_gain, "share of the measured state fed back, 0-1");
  v("yaw_feedback_gain", s.yaw_feedback_gain, "share of the measured yaw fed back, 0-1");
  v("yaw_bias_time_constant", s.yaw_bias_time_constant,
    "s, slow measured-minus-reference yaw offset not fed back, 0 = off");
  v("contact_threshold", s.contact_threshold, "N, foot contact normal-force threshold");
  v("fall_pelvis_height", s.fall_pelvis_height, "m, pelvis height below which the robot fell");
  v("touchdown_descent_speed", s.touchdown_descent_speed,
    "m/s, a stance sole without contact is lowered at this speed");
  v("touchdown_max_depth", s.touchdown_max_depth, "m, down to this depth, in [0, 0.05]");
  v("touchdown_load_fraction", s.touchdown_load_fraction,
    "share of the normal force that makes a swing foot landed, in [0, 1]");
  v("push_body", s.push_body, "body receiving pushes and com forces");
  v("noise_com_velocity", s.noise_com_velocity, "m/s, noise std-dev on the estimated CoM velocity");
  v("delay_cycles", s.delay_cycles, "control cycles of delay of the state estimate");
  v("freeze_time", s.freeze_time, "s, estimate stuck from then on, negative = never");
  v("freeze_cycles", s.freeze_cycles, "control cycles the estimate stays stuck");
  v("seed", s.seed, "noise seed");
}

}  // namespace cpwalk
