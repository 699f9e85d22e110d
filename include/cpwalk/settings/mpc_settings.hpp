#pragma once
/// @file
/// @brief Settings of the two MPCs (the orientation QP and the translation QP): the horizon, the
/// cost weights, the step bounds, the ZMP's margin and the QP solver's settings. Plain structs with
/// defaults, SI units in the comments; WalkingControllerSettings extends MpcSettings, so each of
/// these fields and its default is defined here once.
///
/// Defaults are the values that ran on iCub (formulation notes §1, §3), in the equations'
/// notation.

#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk {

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
  /** @brief m, c: the landing sole is kept this far from the stance sole by the lateral keep-out
   *  bound |Δf_y| ≥ h(θ) of eq. (27a), and the swing path by the swing's lateral detour
   *  (docs/formulation.md, "Safe swing paths"). */
  double sole_clearance = 0.015;
  /** @brief Field-wise equality. */
  bool operator==(const StepBounds&) const = default;
};

/// @brief What both MPCs read (a scenario's `controller:` section holds these keys with the
/// controller's own).
struct MpcSettings {
  double sampling_time = 0.04;  ///< s, T: MPC sampling time and control period
  double step_duration = 0.64;  ///< s, T_sp: a whole multiple of T
  int steps_in_horizon = 4;     ///< m: footsteps in the horizon (current + m−1 future)
  MpcWeights weights;           ///< cost weights
  StepBounds step_bounds;       ///< step bounds (eqs. 26–28)
  double cop_margin = 0.005;    ///< m, ZMP reference kept this far inside the sole edges
  /** @brief Share of each step in double support, T_ds / T_sp (docs/formulation.md, "Double
   *  support with a continuous ZMP transfer"): the last T_ds of a step the ZMP reference moves
   *  linearly from the stance foot to the landed one. 0 = the paper's instantaneous switch. In
   *  [0, 0.5]; the transfer lasts share · T_sp / T samples rounded to a whole number. */
  double double_support_share = 0.0;
  /** @brief Both MPC QPs. The controller's own iteration cap, 500, not the general API's automatic
   *  one (docs/qp.md, "Iteration cap"). */
  qp::QpSettings qp{.max_iterations = 500};
  /** @brief Field-wise equality. */
  bool operator==(const MpcSettings&) const = default;

  int samples_per_step() const;  ///< T_sp / T
  int horizon_samples() const;   ///< m · T_sp / T (the maximal horizon N)
  int transfer_samples() const;  ///< d = double_support_share · T_sp / T (0: the paper's gait)
  /** @brief Throws ConfigError naming the field (e.g. "step_duration = 0.5: expected …"):
   *  sampling_time in [kMinSamplingTime, kMaxSamplingTime], steps_in_horizon in [kMinSteps,
   *  kMaxSteps], at most kMaxHorizonSamples horizon samples and kMaxHorizonDuration s, weights in
   *  [kMinWeight, kMaxWeight], positive step bounds, and the QP settings that
   *  qp::validate_settings() accepts ("qp." prefixed). Implemented in
   * src/settings/mpc_settings.cpp.
   */
  void validate() const;
};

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
  v("sole_clearance", s.sole_clearance,
    "m, landing sole and swing path kept this far from the stance sole (eq. 27a, swing detour)");
}

/// @brief Calls `v(key, field, description)` for every field of `s`, nested settings as one
/// field each (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, MpcSettings& s) {
  v("sampling_time", s.sampling_time, "s, T, in [0.005, 1]");
  v("step_duration", s.step_duration, "s, T_sp, a multiple of T; horizon <= 256 samples, 10 s");
  v("steps_in_horizon", s.steps_in_horizon, "footsteps in the horizon, m, in [3, 10]");
  v("weights", s.weights, "cost weights, each in [1e-6, 1e6]");
  v("step_bounds", s.step_bounds, "step bounds (eqs. 26-28)");
  v("cop_margin", s.cop_margin, "m, ZMP kept inside the sole edges by this margin");
  v("double_support_share", s.double_support_share,
    "T_ds/T_sp, share of each step in double support (ZMP transfer), in [0, 0.5], whole samples; "
    "0 = the paper's instantaneous switch");
  v("qp", s.qp, "QP solver settings");
}

}  // namespace cpwalk
