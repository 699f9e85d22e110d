#pragma once
/// @file
/// @brief Settings of the two plants the closed loop drives: the ideal robot (a linear inverted
/// pendulum integrated exactly, eq. 1, with the controller's ZMP clamped to the real support
/// polygon) and the full robot (the MuJoCo adapter, sim/mujoco), and the measurement faults both
/// apply to what the controller is given (docs/faults.md).
///
/// Plain values only: the core library knows them so that scenario files can set them, but
/// nothing here needs MuJoCo.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "cpwalk/core/choice.hpp"

namespace cpwalk {

/// @brief Smallest integration step of the ideal robot, s (bounds the work of a run: at most
/// 10^5 substeps per simulated second; docs/robustness.md F6).
inline constexpr double kMinLipmTimeStep = 1e-5;
/// @brief Smallest mass_scale and com_height_scale (model mismatch, not another robot).
inline constexpr double kMinModelScale = 0.01;
/// @brief Largest mass_scale and com_height_scale.
inline constexpr double kMaxModelScale = 100.0;
/// @brief Largest MeasurementFaults::delay_cycles and freeze_cycles.
inline constexpr int kMaxFaultCycles = 1000;

/// @brief A degraded measurement (docs/faults.md), applied by either plant to the state it gives
/// the controller: noise, delay, a frozen estimate. Keys of the `lipm:` and `mujoco:` sections.
struct MeasurementFaults {
  double noise_com_velocity = 0.0;  ///< m/s, std-dev of Gaussian noise on the CoM velocity
  /**@{*/
  /// @brief m, a constant offset of the measured CoM (world x, y): a biased estimate.
  double bias_com_x = 0.0, bias_com_y = 0.0;
  /**@}*/
  int delay_cycles = 0;  ///< control cycles of delay of the measurement
  /** @brief s: from this time on the measurement is stuck at its last value for
   *  `freeze_cycles` control cycles (a frozen state estimate; negative: never). */
  double freeze_time = -1.0;
  int freeze_cycles = 3;   ///< control cycles the frozen measurement lasts
  std::uint64_t seed = 1;  ///< noise seed (runs are deterministic)
  /** @brief Field-wise equality. */
  bool operator==(const MeasurementFaults&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief The simulated robot differs from what the controller believes (docs/faults.md), in
/// either plant. Keys of the `lipm:` and `mujoco:` sections.
struct ModelErrors {
  /** @brief Actual mass / the controller's (full robot: every body's mass and inertia scaled). */
  double mass_scale = 1.0;
  /** @brief Actual CoM height / the controller's z_c (full robot: the IK holds the CoM at the
   *  model's own height times this). */
  double com_height_scale = 1.0;
  /** @brief m: the simulated soles are this much narrower (in total width, both edges moving in
   *  by half of it) than the controller's sole polygon; < the sole's width. */
  double sole_width_error = 0.0;
  /** @brief Field-wise equality. */
  bool operator==(const ModelErrors&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Settings of LipmSimulator (a scenario's `lipm:` section), with its measurement faults
/// and model errors.
struct LipmSimSettings : MeasurementFaults, ModelErrors {
  double time_step = 0.001;         ///< s, integration step (pushes and forces are resolved at it)
  double noise_com_position = 0.0;  ///< m, std-dev of Gaussian noise on the measured CoM
  double noise_zmp = 0.0;           ///< m, std-dev on the measured ZMP
  /** @brief s: the feet lose contact for one control period from this time on: no horizontal
   *  force, the CoM moves on at constant velocity (negative: never). */
  double contact_loss_time = -1.0;
  /** @brief A fall is declared when the CoM is this far (horizontally) from the support polygon:
   * the LIPM no longer describes a robot whose leg cannot reach under its CoM (≈ z_c·tan 25°). */
  double fall_com_distance = 0.25;  ///< m
  /** @brief m, height above the soles at which `hands` forces act: a horizontal force F there moves
   *  the effective ZMP by F·h/(m g) (at the CoM height, h = z_c: F/(m ω²)). 0.70 m is the hand
   *  sites' height of the iCub-like model with the forearms forward. */
  double hand_height = 0.70;
  /** @brief Field-wise equality. */
  bool operator==(const LipmSimSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief The full robot's state estimator (sim/mujoco/state_estimator.hpp, docs/mujoco.md): which
/// method, and the constants of the fused one (a scenario's `mujoco.estimation:` section).
struct StateEstimationSettings {
  /** @brief true: the fused estimate (leg odometry weighted by the soles' measured normal forces,
   *  soles anchored by their load, the IMU's accelerometer fused with a complementary filter);
   *  false: the anchored one (the stance sole still at its ground pose, re-anchored on the
   *  controller's support switch, no accelerometer), the estimator before issue 14. */
  bool fused = false;
  /** @brief N: a sole is anchored (its pose held on the ground) once its normal force rises above
   *  this, and enters the position and velocity estimates … */
  double anchor_force = 60.0;
  /** @brief N: … and is released below this; each anchored sole weighs (f − release_force). */
  double release_force = 20.0;
  /** @brief s, time constant of the complementary filter: the accelerometer's integral is pulled
   *  towards the leg-odometry velocity with it (0: the odometry alone, no accelerometer). */
  double velocity_time_constant = 0.1;
  /** @brief true: a loaded sole is still at its measured CoP (the point it rocks about, from its
   *  F/T sensor); false: at the sole centre (the anchored estimator's assumption). */
  bool still_at_cop = true;
  /** @brief m/s. Two loaded soles that move against each other (by the kinematics) faster than
   *  this: the lighter one (a landing sole that still slides or settles, a leaving one that
   *  rolls off) is not trusted: it is followed (placed where the other one puts it, weight 0 in
   *  the position and velocity estimates) until they are still against each other, so that a sole
   *  is anchored where it comes to rest (docs/stabilizer.md, "Anchors that wait for the landing
   *  sole to settle"). 0: anchored once loaded. */
  double settle_speed = 0.0;
  /** @brief s. A sole enters the position and velocity estimates only once it has carried more
   *  than `anchor_force` for this long without a break; meanwhile it is followed (placed where
   *  the trusted soles, or dead reckoning on the accelerometer when there are none, put it), so
   *  that a landing sole that bounces or slides under its first load is anchored where it comes to
   *  rest (docs/stabilizer.md, "The stance sole's motion under its anchor"). 0: at once. */
  double trust_time = 0.0;
  /** @brief true: the pelvis's tilt (roll and pitch) is taken from the loaded soles, which lie
   *  flat on the floor: the IMU's orientation is turned by the smallest rotation that levels the
   *  flat soles' load-weighted normal (encoders only; see `tilt_time_constant`), keeping its yaw;
   *  before the first flat sole the IMU's orientation alone (docs/stabilizer.md, "candidate12 as
   * the defaults"). false: the IMU's orientation, whose tilt error moves the estimated CoM. */
  bool tilt_from_soles = false;
  /** @brief s, τ of the tilt from the soles: the IMU's tilt error is estimated as the rotation
   *  that levels the flat soles, low-pass filtered with this time constant, and the correction
   *  is applied to every reading (held while no sole is flat: in a lift or a flight, the last flat
   *  reading's). Only trusted soles level it (above `anchor_force`; with the fused estimator also
   *  loaded for `trust_time` and not settling). 0: each flat reading's rotation, unfiltered
   *  (docs/stabilizer.md, "The switch tried again"). */
  double tilt_time_constant = 0.0;
  /** @brief Field-wise equality. */
  bool operator==(const StateEstimationSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, StateEstimationSettings& s) {
  v("fused", s.fused,
    "true: odometry weighted by sole loads + accelerometer; false: anchored (old) estimator");
  v("anchor_force", s.anchor_force, "N, a sole is anchored on the ground above this normal force");
  v("release_force", s.release_force, "N, and released below this (< anchor_force)");
  v("velocity_time_constant", s.velocity_time_constant,
    "s, complementary filter of accelerometer and odometry velocity, 0 = odometry only");
  v("still_at_cop", s.still_at_cop, "a loaded sole is still at its measured CoP (else its centre)");
  v("settle_speed", s.settle_speed,
    "m/s, the lighter of two soles moving against each other faster is not anchored; 0 = off");
  v("trust_time", s.trust_time,
    "s, a sole is anchored once loaded above anchor_force this long unbroken; 0 = at once");
  v("tilt_from_soles", s.tilt_from_soles,
    "pelvis roll and pitch from the loaded soles (flat on the floor), yaw from the IMU");
  v("tilt_time_constant", s.tilt_time_constant,
    "s, low-pass of the soles' tilt correction of the IMU (held in the air); 0 = unfiltered");
}

/// @brief Errors of the full robot's simulated IMU (a scenario's `mujoco.imu:` section;
/// docs/faults.md names a real MEMS IMU's figures). The simulated IMU is exact; these are added to
/// its gyroscope, accelerometer and orientation readings at every physics step, before any
/// estimator reads them.
struct ImuNoiseSettings {
  /** @brief rad/s, std-dev of the white noise on each gyroscope axis per sample (the noise
   *  density times √(half the physics rate)). */
  double gyro_noise = 0.0;
  double gyro_bias = 0.0;  ///< rad/s, a constant offset on each gyroscope axis
  /** @brief m/s², std-dev of the white noise on each accelerometer axis per sample. */
  double accelerometer_noise = 0.0;
  /** @brief rad, stationary std-dev of the orientation's error about each axis (an AHRS's
   *  roll/pitch/yaw accuracy), a first-order Gauss–Markov process … */
  double orientation_noise = 0.0;
  /** @brief s, … with this correlation time (0: white, independent per sample). */
  double orientation_noise_time = 1.0;
  /** @brief Any error at all (false: the readings are untouched). */
  bool any() const {
    return gyro_noise > 0 || gyro_bias != 0 || accelerometer_noise > 0 || orientation_noise > 0;
  }
  /** @brief Field-wise equality. */
  bool operator==(const ImuNoiseSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, ImuNoiseSettings& s) {
  v("gyro_noise", s.gyro_noise, "rad/s, white-noise std-dev per gyro sample, in [0, 1]");
  v("gyro_bias", s.gyro_bias, "rad/s, constant gyro offset on each axis, in [-1, 1]");
  v("accelerometer_noise", s.accelerometer_noise,
    "m/s^2, white-noise std-dev per accelerometer sample, in [0, 10]");
  v("orientation_noise", s.orientation_noise,
    "rad, std-dev of the orientation error about each axis, in [0, 0.2]");
  v("orientation_noise_time", s.orientation_noise_time,
    "s, correlation time of the orientation error, 0 = white, in [0, 100]");
}

/// @brief The full robot's contact-loss hold (a scenario's `mujoco.contact_hold:` section;
/// docs/stabilizer.md, "Contact loss"): both soles unloaded (detected from the soles' F/T sensors
/// with `stabilizer.contact`'s thresholds and `loss_time`, whether or not the stabilizer is on)
/// stops stepping and holds the posture; once both soles carry the robot again and it is
/// balanced for `settle_time`, stepping resumes from standing.
struct ContactHoldSettings {
  bool enabled = true;  ///< contact loss stops stepping (false: the robot steps on, as before)
  /** @brief s: the robot must be balanced this long after it is put down before it steps. */
  double settle_time = 0.3;
  /** @brief Balanced: the soles carry at least this share of the robot's weight, … */
  double min_load_fraction = 0.8;
  double cp_margin = 0.01;  ///< m, … the estimated CP at least this far inside both soles' hull, …
  double max_com_velocity = 0.05;  ///< m/s, … and the estimated CoM slower than this
  /** @brief m/s: in the held posture the swing sole is lowered to the stance sole's plane and the
   *  CoM target moved over the middle of the soles at this speed. */
  double hold_speed = 0.05;
  /** @brief m/s²: both soles unloaded for `loss_time` are a lift only if the robot is carried:
   *  the IMU's upward specific force (accelerometer, rotated to the world by the IMU's
   *  orientation), averaged since both soles unloaded, is at least this. Carried by a harness it
   *  reads about g; in a flight phase between quick steps the robot is ballistic and it reads
   *  about 0 (Newton: m (c̈ + g) = the external forces, none but gravity in flight).
   *  4.9 (g / 2) lies between the two (measured per 5 ms: 6.2 to 14.6 m/s² in the shipped
   *  lift, −4.0 to +2.5 in a misfiring sweep cell's flight; docs/stabilizer.md, "Contact
   *  loss"); 4.9 is the value measured there). 0 (the default): off, any unloading for
   *  `loss_time` is a lift: the faults product's crouched robot survives 12 more of its 56
   *  pushes with the force-only hold (docs/faults.md). */
  double carried_acceleration = 0.0;
  /** @brief Field-wise equality. */
  bool operator==(const ContactHoldSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, ContactHoldSettings& s) {
  v("enabled", s.enabled, "both soles unloaded (stabilizer.contact) stops stepping, holds posture");
  v("settle_time", s.settle_time, "s, balanced this long after being put down, then steps again");
  v("min_load_fraction", s.min_load_fraction,
    "balanced: soles carry this share of the weight, 0-1");
  v("cp_margin", s.cp_margin, "m, balanced: estimated CP this far inside the soles' hull");
  v("max_com_velocity", s.max_com_velocity, "m/s, balanced: estimated CoM slower than this");
  v("hold_speed", s.hold_speed, "m/s, held posture: swing sole lowered, CoM centred at this speed");
  v("carried_acceleration", s.carried_acceleration,
    "m/s^2, unloaded soles are a lift only if the IMU's upward specific force since they "
    "unloaded averages this (carried ~g, flight ~0), 0 = off, in [0, 20]");
}

/// @brief The full robot's walking-velocity integral (a scenario's `mujoco.velocity_integral:`
/// section; docs/stabilizer.md, "The velocity integral"; docs/formulation.md): an outer loop that
/// adds Δv = k_i ∫(v_cmd − v_measured) dt to the commanded velocity, with v_measured from the
/// leg odometry's position (the fused or anchored estimate's CoM, stride-averaged), bounded
/// (anti-windup), re-based on command changes, push recovery and contact loss.
struct VelocityIntegralSettings {
  /** @brief 1/s, k_i: the correction per metre of integrated velocity error (the world-frame
   *  position error against the integrated command). 0: off. */
  double gain = 0.0;
  /** @brief m/s, largest correction |Δv| (the integral stops growing there: anti-windup). */
  double limit = 0.05;
  /** @brief s: after a change of the command (or a push recovery, a contact loss, the start)
   *  the integral is re-based (zero) and starts again this long after the last change. */
  double settle_time = 1.28;
  /** @brief m/s (or rad/s): a command that moved by more than this since the last cycle is a
   *  change (re-bases the integral). */
  double change_threshold = 0.002;
  /** @brief true: in push recovery (and for a stride after) the error and the correction are
   *  held and nothing is integrated, so a pushed robot is not walked back to where it was;
   *  false: the integral runs on. */
  bool freeze_in_push_recovery = true;
  /** @brief true: the command is limited to `controller.velocity_limits` before the correction
   *  is added, and the controller's limits are raised by the correction's magnitude this cycle
   *  (at most the step bounds' speeds), so that a command at its limit (walk_forward's 0.22 m/s,
   *  walk_fast's 0.30) is still corrected (docs/stabilizer.md, "The 0.22 m/s scenarios at the
   *  candidate"); false: the controller limits command plus correction. */
  bool beyond_limits = false;
  /** @brief Field-wise equality. */
  bool operator==(const VelocityIntegralSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, VelocityIntegralSettings& s) {
  v("gain", s.gain, "1/s, k_i of the command correction k_i * integral(v_cmd - v_meas), 0 = off");
  v("limit", s.limit, "m/s, largest correction (anti-windup), in (0, 0.5]");
  v("settle_time", s.settle_time, "s, re-based on a command change, acts again after this");
  v("change_threshold", s.change_threshold,
    "m/s or rad/s per cycle, a larger command change re-bases the integral");
  v("freeze_in_push_recovery", s.freeze_in_push_recovery,
    "hold the correction in push recovery and a stride after (false: integrate on)");
  v("beyond_limits", s.beyond_limits,
    "the correction passes controller.velocity_limits (up to the step bounds' speeds)");
}

/// @brief The full robot's push-recovery trigger relative to the measured state's normal
/// deviation from the plan (a scenario's `mujoco.push_trigger:` section; docs/stabilizer.md,
/// "A push trigger relative to the measured state's normal deviation";
/// include/cpwalk/stabilizer/push_trigger.hpp): in each cycle of the step the trigger is
/// `controller.push_recovery_trigger` + k σ, σ the RMS of the CP error in that cycle of the step
/// over the steps that did not trigger there.
struct PushTriggerSettings {
  /** @brief k, dimensionless: the allowance in RMS deviations of the CP error. 0: off (the
   *  fixed trigger). */
  double deviation_gain = 0.0;
  /** @brief s, time constant of each cycle's mean square (updated once a step). */
  double time_constant = 2.56;
  /** @brief m, σ of every cycle at the start. */
  double initial_deviation = 0.0;
  /** @brief m, d: the allowance is k max(0, σ − d), so a cycle whose normal deviation is under
   *  d keeps the fixed trigger. 0: k σ everywhere. */
  double dead_zone = 0.0;
  /** @brief Cycles, n: the allowance only in the first n cycles of the step (those after a
   *  touch-down; the fixed trigger in the others and standing). 0: in every cycle. */
  int touchdown_cycles = 0;
  /** @brief Field-wise equality. */
  bool operator==(const PushTriggerSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, PushTriggerSettings& s) {
  v("deviation_gain", s.deviation_gain,
    "k: push recovery triggers above push_recovery_trigger + k * RMS CP error there, 0 = off");
  v("time_constant", s.time_constant, "s, of the per-cycle-of-step mean square of the CP error");
  v("initial_deviation", s.initial_deviation, "m, the RMS CP error assumed at the start");
  v("dead_zone", s.dead_zone,
    "m, d: the allowance is k * max(0, RMS - d); a cycle whose RMS is under d keeps the fixed "
    "trigger");
  v("touchdown_cycles", s.touchdown_cycles,
    "cycles, the allowance only in the first n cycles after a touch-down, 0 = in every cycle");
}

/// @brief The full robot's load transfer in the double support of a walking step
/// (`controller.double_support_share` > 0; a scenario's `mujoco.transfer:` section;
/// docs/formulation.md, eq. D8): the foot force difference control of Kajita et al. (IROS 2010,
/// eq. 27) on the two soles' height targets, so that the measured normal forces split as the
/// planned ZMP moves from the old stance sole to the landed one. Acts only in the transfer and
/// when the stabilizer is not applied (its own law 4 then acts); σ = 0 is unchanged.
struct TransferLoadSettings {
  /** @brief m/(N·s), K of ż = K (Δf_m − Δf_d) − z / T_leak, Δf = f_left − f_right, the desired
   *  split from the planned ZMP's position between the soles; the left sole's height target
   *  rises by z/2, the right's sinks by z/2. 0: off. */
  double force_gain = 1.0e-4;
  double leak = 0.1;    ///< s, T_leak: z leaks back to zero with this time constant
  double limit = 0.01;  ///< m, |z| bound
  /** @brief m, e of eq. D9: with a transfer after it, the swing sole's height target ends its
   *  descent e below the ground (a quintic blend over the descent), the landed sole holds −e
   *  through the transfer and leaks back to the ground with T_leak in the next single support.
   *  0: off (lands at the ground). */
  double landing_depth = 0.0;
  /** @brief m, h of eq. D9: over the transfer the old stance sole's height target rises to h
   *  (a quintic of the transfer's progress), so that it carries no load when it lifts off; the
   *  swing's height target then starts at h (max with its profile). 0: off. */
  double unload_height = 0.0;
  /** @brief Field-wise equality. */
  bool operator==(const TransferLoadSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, TransferLoadSettings& s) {
  v("force_gain", s.force_gain,
    "m/(N*s), K of z' = K (df_measured - df_planned) on the soles' heights in the double-support "
    "transfer, 0 = off, in [0, 0.01]");
  v("leak", s.leak, "s, z leaks back to zero with this time constant, in [0.001, 10]");
  v("limit", s.limit, "m, bound of z (each sole moves by z/2), in [0, 0.05]");
  v("landing_depth", s.landing_depth,
    "m, the swing sole's descent ends this far below the ground when a transfer follows, the "
    "landed sole holds it through the transfer (eq. D9), 0 = off, in [0, 0.02]");
  v("unload_height", s.unload_height,
    "m, the old stance sole's height target rises to this over the transfer, so that it is "
    "unloaded at lift-off (eq. D9), 0 = off, in [0, 0.02]");
}

/// @brief The values of `mujoco.integrator`: the MJCF's own, or MuJoCo's implicit or Euler.
struct MujocoIntegratorNames {
  static constexpr std::array<std::string_view, 3> kNames{"model", "implicit", "Euler"};  ///< names
};

/// @brief Settings of the full-robot simulation (a scenario's `mujoco:` section), with its
/// measurement faults (applied to the state estimate).
struct MujocoSimSettings : MeasurementFaults, ModelErrors {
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
  /** @brief Swing clearance (docs/stabilizer.md, "Early landings after a push"): in the second
   *  half of a swing the swing sole's height target is kept at least this many metres per metre
   *  of horizontal distance between its target and the planned landing (at most the swing apex),
   *  so that a landing re-planned far late in the swing is not touched down short of. 0: off. */
  double swing_clearance_slope = 0.0;
  /** @brief m/s: swing landing speed (docs/stabilizer.md, "Sideways pushes at L = 1"): in the
   *  second half of a swing and until its planned touch-down, the swing sole's height target is
   *  at least this speed times the time left (at most the swing apex), so that the sole comes
   *  down at about this speed at the planned touch-down instead of skimming the floor for the
   *  last tenth of the step (and landing early). 0: off. */
  double swing_landing_speed = 0.0;
  /** @brief Servo setpoints between IK solves: false holds each solve's joint setpoint (the pose
   *  at the end of the IK period) for the whole period; true moves it linearly from the previous
   *  solve's to the new one at every physics step, so the PD servo does not see the period's
   *  whole motion as an error at its start (docs/mujoco.md, "Servo setpoints between IK solves").
   */
  bool servo_interpolation = false;
  /** @brief The stabilizer reads the soles' F/T wrenches averaged over the IK period (every
   *  physics step since the last IK tick) instead of the one sample at the tick (false). Held
   *  setpoints (servo_interpolation off) make a walking stance sole's CoP ramp by about 15 mm
   *  within each period, and the tick's sample is the ramp's end: the ankle admittance then holds
   *  the real CoP behind the desired one (docs/stabilizer.md, "stop_and_go's 0.15 m/s segments
   *  at the candidate"). Without the stabilizer nothing changes. */
  bool foot_wrench_period_mean = false;
  /** @brief The IMU's accelerometer reads the acceleration the integrator applied over each
   *  physics step (true), instead of MuJoCo's sensor, which is computed from the explicit
   *  acceleration and, under the implicit integrator, does not integrate to the simulated
   *  velocity (docs/stabilizer.md, "The stance sole's motion under its anchor"; the IMU must be
   *  on the root body). Errors of `imu` are added on top. */
  bool accelerometer_from_step = false;
  /** @brief Share ℓ of the joint setpoints' velocity fed forward to the PD servos, in [0, 2]:
   *  the servo's command is q_ref + ℓ (kv/kp) q̇_ref, q̇_ref the change of the IK's setpoint over
   *  its period (the stabilizer's ankle offsets keep ℓ = 1). 1: all of it (the servo does not
   *  damp the planned motion); 0: none (its kv damps the joint's whole velocity), which keeps the
   *  differentiated IK noise (e.g. the trailing knee near its stretch at lift-off) out of the
   *  torques; above 1 more than the setpoint's velocity (docs/mujoco.md, "The servos' velocity
   *  lead"). */
  double servo_velocity_lead = 1.0;
  /** @brief The same share for the ankle joints (l_ankle_pitch, l_ankle_roll, r_…), ≤ 2; negative
   *  (the default −1): the others' (servo_velocity_lead). Without the lead a stance ankle's servo
   * damps the body's planned rotation over the sole, an ankle torque kv q̇ that moves the ZMP by kv
   * q̇ / (m g), several cm at a push's speeds (docs/mujoco.md, "The servos' velocity lead"): 1 keeps
   * the ankles' whole lead while the other joints go without. */
  double servo_ankle_velocity_lead = -1.0;
  std::string push_body = "chest";  ///< body that receives pushes and `com` forces
  /** @brief Sliding friction coefficient between the soles and the floor (both geoms'; MuJoCo
   *  takes the larger of a pair's), 0: the model's own (0.9). */
  double friction = 0.0;
  /** @brief MuJoCo's integrator: `model` (the MJCF's own: implicit for the shipped robots),
   *  `implicit` or `Euler` (the physics decision, docs/mujoco.md: Euler integrates the joints'
   *  passive damping implicitly and the servos' velocity gain explicitly; about twice as fast). */
  Choice<MujocoIntegratorNames> integrator{"model"};
  StateEstimationSettings estimation;          ///< the state estimator's method and constants
  ImuNoiseSettings imu;                        ///< errors of the simulated IMU (none by default)
  ContactHoldSettings contact_hold;            ///< contact loss (the robot lifted) stops stepping
  VelocityIntegralSettings velocity_integral;  ///< integral action on the walking velocity
  PushTriggerSettings push_trigger;  ///< push recovery's trigger against the normal deviation
  TransferLoadSettings transfer;     ///< the load transfer in double support (eq. D8)
  /** @brief Field-wise equality. */
  bool operator==(const MujocoSimSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, ModelErrors& s) {
  v("mass_scale", s.mass_scale, "actual/model mass, in [0.01, 100]");
  v("com_height_scale", s.com_height_scale, "actual/model CoM height, in [0.01, 100]");
  v("sole_width_error", s.sole_width_error,
    "m, simulated soles narrower than the controller's polygon, in [0, 0.1)");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, MeasurementFaults& s) {
  v("noise_com_velocity", s.noise_com_velocity, "m/s, noise std-dev on the measured CoM velocity");
  v("bias_com_x", s.bias_com_x, "m, constant offset of the measured CoM x, in [-0.1, 0.1]");
  v("bias_com_y", s.bias_com_y, "m, constant offset of the measured CoM y, in [-0.1, 0.1]");
  v("delay_cycles", s.delay_cycles, "control cycles of measurement delay");
  v("freeze_time", s.freeze_time, "s, measurement stuck from then on, negative = never");
  v("freeze_cycles", s.freeze_cycles, "control cycles the measurement stays stuck");
  v("seed", s.seed, "noise seed");
}

/// @brief Calls `v(key, field, description)` for every field of `s`, the measurement faults' at
/// the same level (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, LipmSimSettings& s) {
  v("time_step", s.time_step, "s, integration step, >= 1e-5");
  visit_fields(v, static_cast<ModelErrors&>(s));
  v("noise_com_position", s.noise_com_position, "m, measurement noise std-dev");
  v("noise_zmp", s.noise_zmp, "m, measurement noise std-dev");
  v("hand_height", s.hand_height, "m, height at which hands forces act");
  visit_fields(v, static_cast<MeasurementFaults&>(s));
  v("contact_loss_time", s.contact_loss_time, "s, no contact for one cycle, negative = never");
  v("fall_com_distance", s.fall_com_distance, "m, CoM distance from support that is a fall");
}

/// @brief Calls `v(key, field, description)` for every field of `s`, the measurement faults' at
/// the same level (YAML I/O, bindings, docs).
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
  v("swing_clearance_slope", s.swing_clearance_slope,
    "m/m, late in a swing the sole stays this high per metre from its landing, 0 = off, in [0, 5]");
  v("swing_landing_speed", s.swing_landing_speed,
    "m/s, late in a swing the sole stays this high per second before its planned touch-down, "
    "0 = off, in [0, 2]");
  v("servo_interpolation", s.servo_interpolation,
    "servo setpoints interpolated at each physics step between IK solves (false: held)");
  v("foot_wrench_period_mean", s.foot_wrench_period_mean,
    "the stabilizer reads the soles' F/T wrenches averaged over the IK period (false: the "
    "tick's sample)");
  v("accelerometer_from_step", s.accelerometer_from_step,
    "the IMU's accelerometer reads each physics step's applied acceleration (false: MuJoCo's)");
  v("servo_velocity_lead", s.servo_velocity_lead,
    "share of the setpoints' velocity fed forward to the servos, 1 = all, 0 = none, in [0, 2]");
  v("servo_ankle_velocity_lead", s.servo_ankle_velocity_lead,
    "the same share for the ankle joints, <= 2; negative = servo_velocity_lead's");
  v("push_body", s.push_body, "body receiving pushes and com forces");
  v("friction", s.friction, "sole-floor sliding friction, 0 = the model's, in [0, 5]");
  v("integrator", s.integrator, "MuJoCo integrator: model (the MJCF's), implicit or Euler");
  v("estimation", s.estimation, "the state estimator's method and constants");
  v("imu", s.imu, "errors of the simulated IMU's readings");
  v("contact_hold", s.contact_hold, "contact loss (robot lifted): stop stepping, hold, resume");
  v("velocity_integral", s.velocity_integral, "integral action on the walking velocity (odometry)");
  v("push_trigger", s.push_trigger, "push recovery's trigger relative to the normal CP error");
  v("transfer", s.transfer, "the load transfer in a walking step's double support (eq. D8)");
  visit_fields(v, static_cast<ModelErrors&>(s));
  visit_fields(v, static_cast<MeasurementFaults&>(s));
}

}  // namespace cpwalk
