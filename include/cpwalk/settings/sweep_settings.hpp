#pragma once
/// @file
/// @brief Settings of a push-recovery sweep (analysis/push_sweep.hpp, docs/sweep.md): the grid,
/// the bisection and the scenario every cell runs. A sweep file's keys (scenarios/sweep/).

#include <string>

#include "cpwalk/settings/scenario.hpp"

namespace cpwalk {

/// s, the longest step time a sweep file accepts (bound_min_step_time, bound_max_step_time) and
/// the free-timing bound's T_max on a plant whose touch-down is physical (any but the ideal
/// robot's, PushSweepSettings::bound_max_step_time_resolved()): no limit in effect, a stage of
/// the bound that waits this long weighs e^{−ω·10 s} < 1e-13 for the shipped robots (ω > 3 s⁻¹).
inline constexpr double kUnlimitedStepTime = 10.0;

/// What a sweep runs. Defaults: the 8 × 6 grid of issue 6 while stepping in place.
struct PushSweepSettings {
  /// Name written in cells.csv (lipm | mujoco), set by the caller (`cpwalk sweep --sim`): not a
  /// key of the file.
  SimulatorName sim{"lipm"};
  int directions = 8;           ///< push directions, evenly spaced CCW from 0 = world +x (forward)
  int phases = 6;               ///< push times per step, at fractions (i + 0.5)/phases of it
  bool walking = false;         ///< walk forward at walking_speed instead of stepping in place
  double walking_speed = 0.1;   ///< m/s, vx of the walking grid (robot frame)
  int push_step = 6;            ///< index of the pushed step (0 = the double-support start step)
  double push_duration = 0.05;  ///< s, the impulse is spread evenly over it (0 = instantaneous)
  double settle_time = 4.0;     ///< s after the end of the push that must pass without a fall
  double tolerance = 0.25;      ///< N·s, bisection stops when the bracket is this narrow
  double max_impulse = 64.0;    ///< N·s, upper end of the bisection bracket
  /// N of the capturability bound: the steps after the current one. 8: with the free timing's
  /// shortest steps (0.2 s) each further step adds e^{−ω·0.2} = 0.42 of the last one's reach, so
  /// 3 steps missed 5 % of the sagittal bound; 8 leave < 0.1 % (docs/sweep.md).
  int bound_steps = 8;
  /// s, T_min of the free-timing bound (the headline's; docs/sweep.md "Free step timing"): the
  /// shortest step (touch-down to touch-down) it allows; −1 (the default): the swing foot's own
  /// limit, the longest per-axis swing travel of the step bounds, max(max_forward + max_backward,
  /// max_width − min_width), at controller.swing_max_speed (0.2 s), at most step_duration.
  double bound_min_step_time = -1.0;
  /// s, T_max of the free-timing bound: the longest step; −1 (the default), by simulator: on the
  /// ideal robot (sim lipm), whose touch-down is the plan's switch, the controller's longest
  /// step, step_duration + controller.step_extension_max in whole cycles (0.88 s; just
  /// step_duration with neither push recovery nor step_timing_adaptation); on any other plant
  /// (the full robot, mujoco), whose swing foot lands by contact, none (kUnlimitedStepTime).
  double bound_max_step_time = -1.0;
  /// s, the walking push campaign (issue 18 §2, docs/sweep.md): a pushed run passes only when
  /// it also walks at the commanded velocity again this long after the end of the push: the CoM
  /// velocity averaged over the stride (2 step_duration) ending then, in the robot's frame,
  /// within speed_tolerance of the command. 0 (the default): passing is not falling.
  double recovery_time = 0.0;
  double speed_tolerance = 0.02;  ///< m/s, of each of vx and vy (with recovery_time > 0)
  int jobs = 2;                   ///< worker threads
  /// Everything else of a run (controller, robot, lipm, mujoco sections, start_stepping); its
  /// duration, commands and pushes are replaced per cell (the file's `scenario:` key).
  Scenario base;
  /** @brief Field-wise equality. */
  bool operator==(const PushSweepSettings&) const = default;

  /// Throws ConfigError naming the field (e.g. `sweep.phases = 0: expected an integer in ...`;
  /// the scenario's as `sweep.scenario.controller.step_duration = ...`).
  void validate() const;
  /// vx of the cells' constant command: walking_speed when walking, else 0.
  double command_vx() const { return walking ? walking_speed : 0.0; }
  /// Throws ConfigError unless recovery_time is 0 or in [2 step_duration, settle_time].
  void validate_recovery_time() const;
  /// s, bound_min_step_time with −1 resolved from the scenario's controller settings.
  double bound_min_step_time_resolved() const;
  /// s, bound_max_step_time with −1 resolved by `sim` (see bound_max_step_time): the one
  /// definition of the free-timing bound's T_max, for the sweep and the push scaling.
  double bound_max_step_time_resolved() const;
};

/// @brief Calls `v(key, field, description)` for every key of a sweep file (YAML I/O, bindings,
/// docs); `sim` is set by the caller, not read.
template <class V>
void visit_fields(V& v, PushSweepSettings& s) {
  v("directions", s.directions, "push directions, evenly spaced CCW from 0 deg = world +x");
  v("phases", s.phases, "push times per single-support step, at (i + 0.5)/phases of it");
  v("walking", s.walking, "walk forward at walking_speed instead of stepping in place");
  v("walking_speed", s.walking_speed, "m/s, vx of the walking grid");
  v("push_step", s.push_step, "the pushed step (0 = the double-support start step)");
  v("push_duration", s.push_duration, "s, the impulse is spread evenly over it");
  v("settle_time", s.settle_time, "s after the push that must pass without a fall");
  v("tolerance", s.tolerance, "N*s, bisection resolution");
  v("max_impulse", s.max_impulse, "N*s, upper end of the bisection bracket");
  v("bound_steps", s.bound_steps, "N of the capturability bound");
  v("bound_min_step_time", s.bound_min_step_time,
    "s, free-timing bound: shortest step; -1 = the step bounds' longest swing travel at "
    "controller.swing_max_speed (at most step_duration)");
  v("bound_max_step_time", s.bound_max_step_time,
    "s, free-timing bound: longest step; -1 = on the ideal robot (lipm) step_duration + "
    "controller.step_extension_max (whole cycles), on the full robot (mujoco: touch-down by "
    "contact) none (10 s)");
  v("recovery_time", s.recovery_time,
    "s, campaign: pass = no fall and the stride-averaged velocity within speed_tolerance of the "
    "command this long after the push; 0 = no fall only");
  v("speed_tolerance", s.speed_tolerance, "m/s, campaign: tolerance on each of vx and vy");
  v("jobs", s.jobs, "worker threads");
  v("scenario", s.base, "the rest of every run: scenario keys but duration, commands, pushes");
}

}  // namespace cpwalk
