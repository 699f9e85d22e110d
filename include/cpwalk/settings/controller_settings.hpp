#pragma once
/// @file
/// @brief Settings of the walking controller: the MPCs' (MpcSettings, settings/mpc_settings.hpp)
/// and the controller's own (command limits, swing foot, touch-down, push recovery, standing,
/// delay). Plain structs with defaults, SI units in the comments.
///
/// Defaults are the values that ran on iCub (formulation notes §1, §3), in the equations'
/// notation.

#include "cpwalk/settings/mpc_settings.hpp"

namespace cpwalk {

/// @brief Largest WalkingControllerSettings::measurement_delay_cycles.
inline constexpr int kMaxDelayCompensation = 8;
/// @brief Largest WalkingControllerSettings::late_touchdown_max_cycles.
inline constexpr int kMaxLateTouchdownCycles = 25;
/// @brief s, the largest WalkingControllerSettings::step_extension_max.
inline constexpr double kMaxStepExtension = 1.0;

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

/// @brief All settings of the walking controller (a scenario's `controller:` section): the MPCs'
/// (the base) and the controller's own.
struct WalkingControllerSettings : MpcSettings {
  VelocityLimits velocity_limits;     ///< command saturation and rate limits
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
  /** @brief s. Touch-down from measured contact (issue 14, docs/mujoco.md): a swing foot that the
   *  input reports loaded (SwingContact::kLoaded) this close to its planned touch-down ends the
   *  step: the support switches to it in that cycle and the next step starts. Outside the window
   *  the plan rules (a later touch-down: late_touchdown_max_cycles). 0 = the support switches on
   *  time. At most step_duration / 2. */
  double contact_switch_window = 0.0;
  /** @brief Cycles the end of a step waits, at most, for a swing foot that the input reports
   *  not in contact yet (late touch-down); 0 = the step ends on time. */
  int late_touchdown_max_cycles = 0;
  /** @brief m. Push recovery (docs/formulation.md): a measured CP farther than this from the
   *  CP that the last cycle's plan predicted for now starts push recovery; 0 = never. */
  double push_recovery_trigger = 0.01;
  /** @brief s. Push recovery lasts this long after the last cycle that triggered it: the ZMP may
   *  use the whole sole (no cop_margin) and the landing pose is never frozen. */
  double push_recovery_time = 1.28;
  /** @brief s. T_max = step_duration + this, rounded down to whole sampling_time cycles: the
   *  longest step (lift-off to touch-down; docs/formulation.md, "Step timing"). With
   *  step_timing_adaptation the current step's duration is chosen in [T_min, T_max] every cycle;
   *  without it a step in push recovery may wait one cycle at a time past step_duration, up to
   *  T_max (the step extension). 0 = never longer than step_duration. In [0, 1]. */
  double step_extension_max = 0.24;
  /** @brief s. T_min = min(this, step_duration), rounded up to whole cycles (at least one): the
   *  shortest step with step_timing_adaptation (the swing foot's reach box still bounds the
   *  landing). In [0, 10]. */
  double step_time_min = 0.2;
  /** @brief The duration of the current step is a decision (docs/formulation.md, "Step timing"):
   *  every single-support cycle the translation QP is solved for candidate touch-down times in
   *  [step_time_min, step_time_max] and the cheapest plan is kept. false: fixed timing with the
   *  push-recovery step extension. */
  bool step_timing_adaptation = true;
  /** @brief With step_timing_adaptation, the timing search also runs in a single-support cycle
   *  that follows one whose translation QP had more than this many active constraints (its plan
   *  saturated: the ZMP on the sole's edge over several samples, so another timing may be
   *  cheaper), not only in push recovery or off the nominal timing (docs/formulation.md, "Step
   *  timing"; docs/stabilizer.md, "The guided walk's sideways pull at the candidate"). 0 = off:
   *  the search only where push recovery or the timing asks for it. In [0, 10000]. */
  int timing_search_active_constraints = 0;
  /** @brief 1/s², weight of the step-duration change (T − step_duration)² added to the QP's
   *  cost when candidate timings are compared (≥ 0). */
  double step_timing_weight = 0.05;
  /** @brief Touch-down off the cycle grid (docs/formulation.md, "Step timing off the cycle
   *  grid"): with step_timing_adaptation, the search's best touch-down is refined to a
   *  continuous time between its grid neighbours (eq. T5), reached by shortening this control
   *  cycle, on a plant whose cycles may be shorter than sampling_time (the ideal robot;
   *  WalkingController::set_variable_period). No effect otherwise. Off by default (measured:
   *  docs/sweep.md, "Late forward pushes off the cycle grid"). */
  bool continuous_touchdown = false;
  /** @brief s. Sub-cycle re-planning after a push (docs/formulation.md, "Sub-cycle re-planning"):
   *  on a plant with variable cycles, the measured CP is compared with the plan's prediction every
   *  this many seconds inside a cycle, and a departure above push_recovery_trigger ends the cycle
   *  there (the controller re-plans at once, the cycle grid continues from that instant). 0 = off.
   *  Needs step_timing_adaptation; in [0, 1] (sampling_time or more: no check inside a cycle).
   * Default 0.01 s, chosen by the push sweep (docs/sweep.md, "Late forward pushes off the cycle
   * grid"). */
  double push_check_interval = 0.01;
  /** @brief m. During push recovery the step-width bound |Δf_y| ≤ max(step_bounds.max_width,
   *  this) (eq. 27): a wider step catches a capture point that a push carried to the side
   *  (docs/stabilizer.md, "Early landings after a push"); 0 (or any value up to max_width): no
   *  change. */
  double push_recovery_max_width = 0.0;
  double standing_cp_gain = 2.0;  ///< standing: p = ξ + k(ξ − ξ_d), dimensionless
  /** @brief Control cycles by which the measured CoM state is late (0: none). The controller
   *  predicts it forward through the LIPM (eq. 3) with its own ZMP references of those cycles
   *  (docs/faults.md). At most kMaxDelayCompensation. */
  int measurement_delay_cycles = 0;
  /** @brief Field-wise equality. */
  bool operator==(const WalkingControllerSettings&) const = default;

  /** @brief Throws ConfigError naming the field (e.g. "step_duration = 0.5: expected …"):
   *  MpcSettings::validate(), then the controller's own fields, and command limits that the step
   *  bounds can reach. */
  void validate() const;
};

struct RobotDescription;

/// @brief Smallest ω·T (ω = √(g/z_c)): below, the discretised LIPM is numerically singular.
inline constexpr double kMinOmegaSamplingTime = 1e-3;
/// @brief Largest ω·T: the CP diverges by at most e per sampling period (F5: ω·T ≈ 1,250 gave
/// NaN references).
inline constexpr double kMaxOmegaSamplingTime = 1.0;
/// @brief Largest ω·T·N, ω times the horizon's duration: the CP prediction grows like e^(ω·T·N)
/// over the horizon and the QP loses precision with it.
inline constexpr double kMaxOmegaHorizon = 30.0;

/// @brief Cycles of the shortest and the longest step (docs/formulation.md, "Step timing"):
/// T_min = min(step_time_min, step_duration) rounded up, at least 1; T_max = step_duration +
/// step_extension_max rounded down. samples_per_step() lies between them.
struct StepTimeCycles {
  int min = 1;   ///< cycles of the shortest step
  int max = 16;  ///< cycles of the longest step
};
/// @brief The step's cycle limits of `s` (validated settings).
StepTimeCycles step_time_cycles(const WalkingControllerSettings& s);

/// @brief Every check of the WalkingController constructor, in one place (the constructor calls
/// it, and so does Scenario::validate(), so that a loaded file is never rejected later): `s`'s
/// validate() (messages prefixed "controller."), `robot`'s ("robot."), and what depends on both:
/// ω·T in [kMinOmegaSamplingTime, kMaxOmegaSamplingTime], ω·T·N <= kMaxOmegaHorizon, and a
/// cop_margin that leaves a support region inside the sole. Throws ConfigError naming the key
/// path and the value ("robot.com_height = 1e-08: expected ..."). In
/// src/settings/controller_settings.cpp.
void validate_controller_setup(const WalkingControllerSettings& s, const RobotDescription& robot);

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

/// @brief Calls `v(key, field, description)` for every field of `s`, the MPCs' first, nested
/// settings as one field each (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, WalkingControllerSettings& s) {
  visit_fields(v, static_cast<MpcSettings&>(s));
  v("velocity_limits", s.velocity_limits, "command saturation");
  v("swing_apex", s.swing_apex, "m, swing-foot apex height");
  v("landing_freeze_time", s.landing_freeze_time, "s, landing pose frozen before touch-down");
  v("swing_max_speed", s.swing_max_speed, "m/s, re-planning reach of the swing foot");
  v("early_touchdown_window", s.early_touchdown_window,
    "s before touch-down in which a loaded swing foot has landed, 0 = off");
  v("contact_switch_window", s.contact_switch_window,
    "s before touch-down in which a loaded swing foot ends the step (support switch), 0 = off");
  v("late_touchdown_max_cycles", s.late_touchdown_max_cycles,
    "cycles a step may wait for a late swing contact, 0 = none");
  v("push_recovery_trigger", s.push_recovery_trigger,
    "m, CP error against the last plan that starts push recovery, 0 = off");
  v("push_recovery_time", s.push_recovery_time, "s, push recovery lasts this long after a trigger");
  v("step_extension_max", s.step_extension_max,
    "s, longest step minus step_duration (adaptation, or the push-recovery extension), 0 = none");
  v("step_time_min", s.step_time_min, "s, shortest step with step_timing_adaptation");
  v("step_timing_adaptation", s.step_timing_adaptation,
    "choose the current step's duration in [T_min, T_max] every cycle (docs/formulation.md)");
  v("timing_search_active_constraints", s.timing_search_active_constraints,
    "with step_timing_adaptation, search the timing also after a plan with more active "
    "constraints, 0 = off");
  v("step_timing_weight", s.step_timing_weight,
    "1/s^2, cost of (T - step_duration)^2 between candidate timings");
  v("continuous_touchdown", s.continuous_touchdown,
    "touch-down off the cycle grid: the timing search's best refined to a continuous time");
  v("push_check_interval", s.push_check_interval,
    "s, sub-cycle CP check after which a push ends the cycle and re-plans, 0 = off");
  v("push_recovery_max_width", s.push_recovery_max_width,
    "m, step-width bound in push recovery if wider than step_bounds.max_width, in [0, 1]");
  v("standing_cp_gain", s.standing_cp_gain, "standing balance CP gain");
  v("measurement_delay_cycles", s.measurement_delay_cycles,
    "cycles of measurement delay to predict forward, 0 = none");
}

}  // namespace cpwalk
