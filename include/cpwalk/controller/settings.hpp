#pragma once
/// @file
/// @brief Settings of the walking controller: plain structs with defaults, SI units in the
/// comments.
///
/// Defaults are the values that ran on iCub (formulation notes §1, §3), in the equations'
/// notation.

#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk {

/// @brief Largest WalkingControllerSettings::measurement_delay_cycles.
inline constexpr int kMaxDelayCompensation = 8;
/// @brief Largest WalkingControllerSettings::late_touchdown_max_cycles.
inline constexpr int kMaxLateTouchdownCycles = 25;
/// @brief Largest WalkingControllerSettings::push_recovery_extend_cycles.
inline constexpr int kMaxPushExtendCycles = 25;

/// @brief Cost weights of eqs. (7), (23), (24).
struct MpcWeights {
  double cp_tracking = 1.5;      ///< γ: CP against its self-generated reference (eq. 23)
  double com_velocity = 0.8;     ///< β: stride-averaged CoM velocity against the command (eq. 7)
  double zmp_variation = 0.2;    ///< κ: ZMP variation Δp (eq. 23)
  double yaw_rate = 1.0;         ///< α_θ: yaw rate against the command (eq. 7)
  double yaw_rate_stride = 0.1;  ///< stride-averaged yaw rate against the command
  double yaw_jerk = 1e-6;        ///< κ_θ: yaw jerk (eq. 23)
  double foot_yaw = 1.0;         ///< γ_θ: trunk yaw against the footstep yaws (eqs. 15, 23)
  /** @brief Field-wise equality. */
  bool operator==(const MpcWeights&) const = default;
};

/// @brief Step bounds of eqs. (26)–(28), in the frame of the stance foot.
struct StepBounds {
  double max_forward = 0.15;   ///< m, l_x: Δf_x ≤ max_forward
  double max_backward = 0.15;  ///< m: Δf_x ≥ −max_backward
  double min_width = 0.155;    ///< m, l_y,min ≤ |Δf_y| (sign fixed by the swinging foot)
  double max_width = 0.20;     ///< m, |Δf_y| ≤ l_y0
  double max_turn = 0.55;      ///< rad, l_θ: |θ_{s+1} − θ_s| ≤ max_turn
  /** @brief Field-wise equality. */
  bool operator==(const StepBounds&) const = default;
};

/// @brief Velocity command limits (robot frame). Commands beyond them are saturated and reported.
struct VelocityLimits {
  double vx = 0.22;   ///< m/s, |vx| ≤ vx (step bound: 0.15 m per 0.64 s step = 0.234 m/s)
  double vy = 0.035;  ///< m/s, |vy| ≤ vy ((max_width − min_width) per stride = 0.035 m/s)
  double wz = 0.3;    ///< rad/s, |wz| ≤ wz
  /** @brief Rate limits: the applied command moves towards the requested one by at most these per
   *  second (0: no limit). They keep a step change of the command from asking for a first step
   *  the robot cannot make. */
  double ax = 0.25;   ///< m/s², on vx
  double ay = 0.1;    ///< m/s², on vy
  double awz = 0.25;  ///< rad/s², on wz
  /** @brief Field-wise equality. */
  bool operator==(const VelocityLimits&) const = default;
};

/// @brief All settings of the walking controller (a scenario's `controller:` section).
struct WalkingControllerSettings {
  double sampling_time = 0.04;        ///< s, T: MPC sampling time and control period
  double step_duration = 0.64;        ///< s, T_sp: a whole multiple of T
  int steps_in_horizon = 4;           ///< m: footsteps in the horizon (current + m−1 future)
  MpcWeights weights;                 ///< cost weights
  StepBounds step_bounds;             ///< step bounds (eqs. 26–28)
  VelocityLimits velocity_limits;     ///< command saturation and rate limits
  double cop_margin = 0.005;          ///< m, ZMP reference kept this far inside the sole edges
  double swing_apex = 0.028;          ///< m, apex height of the swing foot
  double landing_freeze_time = 0.08;  ///< s, the landing pose is fixed this long before touch-down
  /** @brief m/s, landing pose reachable from the swing foot's position in the time left
   *  (re-planning bound). */
  double swing_max_speed = 1.5;
  /** @brief s. Early touch-down, when the input reports the swing foot's contact
   *  (ControllerInput::swing_contact): a swing foot that carries load this close to its planned
   *  touch-down has landed: the next footstep is fixed where it is (the support still switches
   *  on time). 0 = never. */
  double early_touchdown_window = 0.0;
  /** @brief Cycles the end of a step waits, at most, for a swing foot that the input reports
   *  not in contact yet (late touch-down); 0 = the step ends on time. */
  int late_touchdown_max_cycles = 0;
  /** @brief m. Push recovery (docs/formulation.md): a measured CP farther than this from the
   *  CP that the last cycle's plan predicted for now starts push recovery; 0 = never. */
  double push_recovery_trigger = 0.01;
  /** @brief s. Push recovery lasts this long after the last cycle that triggered it: the ZMP may
   *  use the whole sole (no cop_margin) and the landing pose is never frozen. */
  double push_recovery_time = 1.28;
  /** @brief Cycles the end of a step may wait, at most, during push recovery while the swing foot
   *  cannot reach the landing the QP wants (the reach box of swing_max_speed binds); 0 = never. */
  int push_recovery_extend_cycles = 6;
  double standing_cp_gain = 2.0;  ///< standing: p = ξ + k(ξ − ξ_d), dimensionless
  /** @brief Control cycles by which the measured CoM state is late (0: none). The controller
   *  predicts it forward through the LIPM (eq. 3) with its own ZMP references of those cycles
   *  (docs/faults.md). At most kMaxDelayCompensation. */
  int measurement_delay_cycles = 0;
  qp::QpSettings qp{.max_iterations = 500};  ///< both MPC QPs (own cap: docs/qp.md)
  /** @brief Field-wise equality. */
  bool operator==(const WalkingControllerSettings&) const = default;

  int samples_per_step() const;  ///< T_sp / T
  int horizon_samples() const;   ///< m · T_sp / T (the maximal horizon N)
  /** @brief Throws ConfigError naming the field (e.g. "controller.step_duration = 0.5: expected
   *  …"). Beyond positivity: sampling_time in [kMinSamplingTime, kMaxSamplingTime], at most
   *  kMaxHorizonSamples horizon samples and kMaxHorizonDuration s, weights in [kMinWeight,
   *  kMaxWeight], and the QP settings that validate_qp_settings() accepts. */
  void validate() const;
};

/// @brief Throws ConfigError naming the field when QP settings are unusable; the same checks as
/// qp::DenseQpSolver's: max_iterations in [1, 10^8], time_limit >= 0, feasibility_tolerance in
/// (0, 1], dependency_tolerance in (0, 0.01] (all finite). Messages have no prefix
/// ("max_iterations = 0: expected ..."); WalkingControllerSettings::validate() adds "qp.".
/// Implemented in src/controller/settings.cpp.
void validate_qp_settings(const qp::QpSettings& s);

struct RobotDescription;

/// @brief Shortest MPC sampling time T, s (the MPC runs at 200 Hz at most; F6 in
/// docs/robustness.md: validation bounds the work of a run).
inline constexpr double kMinSamplingTime = 0.005;
/// @brief Longest MPC sampling time T, s.
inline constexpr double kMaxSamplingTime = 1.0;
/// @brief Most samples in the MPC horizon, steps_in_horizon · step_duration / sampling_time (the
/// QPs are dense: a cycle costs about the cube of it).
inline constexpr int kMaxHorizonSamples = 256;
/// @brief Longest MPC horizon, steps_in_horizon · step_duration, s: the yaw prediction grows like
/// the cube of it, and beyond it the yaw QP's Hessian is no longer positive definite in floating
/// point at the extreme weight ratios (measured: a 51 s horizon failed, 10 s did not).
inline constexpr double kMaxHorizonDuration = 10.0;
/// @brief Smallest cost weight (yaw_rate_stride may also be 0): the QP Hessians stay positive
/// definite in floating point (F4).
inline constexpr double kMinWeight = 1e-6;
/// @brief Largest cost weight.
inline constexpr double kMaxWeight = 1e6;
/// @brief Smallest ω·T (ω = √(g/z_c)): below, the discretised LIPM is numerically singular.
inline constexpr double kMinOmegaSamplingTime = 1e-3;
/// @brief Largest ω·T: the CP diverges by at most e per sampling period (F5: ω·T ≈ 1,250 gave
/// NaN references).
inline constexpr double kMaxOmegaSamplingTime = 1.0;
/// @brief Largest ω·T·N, ω times the horizon's duration: the CP prediction grows like e^(ω·T·N)
/// over the horizon and the QP loses precision with it.
inline constexpr double kMaxOmegaHorizon = 30.0;

/// @brief Every check of the WalkingController constructor, in one place (the constructor calls
/// it, and so does Scenario::validate(), so that a loaded file is never rejected later): `s`'s
/// validate() (messages prefixed "controller."), `robot`'s ("robot."), and what depends on both:
/// ω·T in [kMinOmegaSamplingTime, kMaxOmegaSamplingTime], ω·T·N <= kMaxOmegaHorizon, and a
/// cop_margin that leaves a support region inside the sole. Throws ConfigError naming the key
/// path and the value ("robot.com_height = 1e-08: expected ..."). In src/controller/settings.cpp.
void validate_controller_setup(const WalkingControllerSettings& s, const RobotDescription& robot);

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, MpcWeights& s) {
  v("cp_tracking", s.cp_tracking, "gamma, CP tracking (eq. 23)");
  v("com_velocity", s.com_velocity, "beta, stride-averaged CoM velocity (eq. 7)");
  v("zmp_variation", s.zmp_variation, "kappa, ZMP variation (eq. 23)");
  v("yaw_rate", s.yaw_rate, "alpha_theta, yaw rate (eq. 7)");
  v("yaw_rate_stride", s.yaw_rate_stride, "stride-averaged yaw rate");
  v("yaw_jerk", s.yaw_jerk, "kappa_theta, yaw jerk (eq. 23)");
  v("foot_yaw", s.foot_yaw, "gamma_theta, trunk yaw vs footstep yaws (eq. 23)");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, StepBounds& s) {
  v("max_forward", s.max_forward, "m, l_x (eq. 26)");
  v("max_backward", s.max_backward, "m (eq. 26)");
  v("min_width", s.min_width, "m, l_y,min (eq. 27)");
  v("max_width", s.max_width, "m, l_y0 (eq. 27)");
  v("max_turn", s.max_turn, "rad, l_theta (eq. 28)");
}

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, VelocityLimits& s) {
  v("vx", s.vx, "m/s");
  v("vy", s.vy, "m/s");
  v("wz", s.wz, "rad/s");
  v("ax", s.ax, "m/s^2, rate limit on vx, 0 = none");
  v("ay", s.ay, "m/s^2, rate limit on vy, 0 = none");
  v("awz", s.awz, "rad/s^2, rate limit on wz, 0 = none");
}

/// @brief Calls `v(key, field, description)` for every field of `s`, nested settings as one
/// field each (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, WalkingControllerSettings& s) {
  v("sampling_time", s.sampling_time, "s, T, in [0.005, 1]");
  v("step_duration", s.step_duration, "s, T_sp, a multiple of T; horizon <= 256 samples, 10 s");
  v("steps_in_horizon", s.steps_in_horizon, "footsteps in the horizon, m");
  v("weights", s.weights, "cost weights, each in [1e-6, 1e6]");
  v("step_bounds", s.step_bounds, "step bounds (eqs. 26-28)");
  v("velocity_limits", s.velocity_limits, "command saturation");
  v("cop_margin", s.cop_margin, "m, ZMP kept inside the sole edges by this margin");
  v("swing_apex", s.swing_apex, "m, swing-foot apex height");
  v("landing_freeze_time", s.landing_freeze_time, "s, landing pose frozen before touch-down");
  v("swing_max_speed", s.swing_max_speed, "m/s, re-planning reach of the swing foot");
  v("early_touchdown_window", s.early_touchdown_window,
    "s before touch-down in which a loaded swing foot has landed, 0 = off");
  v("late_touchdown_max_cycles", s.late_touchdown_max_cycles,
    "cycles a step may wait for a late swing contact, 0 = none");
  v("push_recovery_trigger", s.push_recovery_trigger,
    "m, CP error against the last plan that starts push recovery, 0 = off");
  v("push_recovery_time", s.push_recovery_time, "s, push recovery lasts this long after a trigger");
  v("push_recovery_extend_cycles", s.push_recovery_extend_cycles,
    "cycles a step may wait for a swing foot that cannot reach in push recovery, 0 = none");
  v("standing_cp_gain", s.standing_cp_gain, "standing balance CP gain");
  v("measurement_delay_cycles", s.measurement_delay_cycles,
    "cycles of measurement delay to predict forward, 0 = none");
  v("qp", s.qp, "QP solver settings");
}

}  // namespace cpwalk
