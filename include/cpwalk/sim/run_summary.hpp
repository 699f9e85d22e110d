#pragma once
/// @file
/// @brief A run's summary (summary.json), defined once: its fields and their meaning in
/// `visit_fields`, written by the generic JSON writer (io/json_writer.hpp), bound to Python by the
/// same reflection and listed in docs/log_columns.md from it.

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/settings/scenario.hpp"

namespace cpwalk {

/// @brief |torque| / limit at or above which a servo counts as at its torque limit (MuJoCo clamps
/// the force to the limit exactly; the margin absorbs rounding).
inline constexpr double kTorqueLimitRatio = 0.999;

/// @brief Median, 99th percentile and maximum of a cycle time (µs).
struct CycleTimes {
  /**@{*/
  double median = 0, p99 = 0, max = 0;  ///< µs
  /**@}*/
};

/// @brief Calls `v(key, field, description)` for every field of `s`.
template <class V>
void visit_fields(V& v, CycleTimes& s) {
  v("median", s.median, "us");
  v("p99", s.p99, "us, 99th percentile");
  v("max", s.max, "us");
}

/// @brief One servo's time at its torque limit (full robot; summary.json `torque_limit_by_joint`).
struct ServoLimitShare {
  std::string joint;   ///< the actuator's name in the model
  double share = 0.0;  ///< cycles with this servo at its torque limit / cycles run
};

/// @brief Calls `v(key, field, description)` for every field of `s`.
template <class V>
void visit_fields(V& v, ServoLimitShare& s) {
  v("joint", s.joint, "the actuator's name in the model");
  v("share", s.share, "share of the cycles with this servo at its torque limit");
}

/// @brief What a run reports beyond its log (summary.json).
struct RunSummary {
  /**@{*/
  std::string scenario, sim;  ///< scenario name and plant name ("lipm", "mujoco")
  /**@}*/
  double duration_s = 0.0;  ///< simulated time actually run
  bool fallen = false;      ///< the robot fell (the run stopped then)
  /// @brief s, NaN (null in summary.json) when no fall
  double fall_time = std::numeric_limits<double>::quiet_NaN();
  int steps = 0;                     ///< footsteps placed (touch-downs)
  std::vector<Vec2> sole_polygon;    ///< m, the robot's sole polygon (sole frame), for plots
  CycleTimes cycle_us;               ///< µs, the controller's cycle time
  double real_time_factor = 0.0;     ///< simulated time / wall time of the whole loop
  double step_duration = 0.0;        ///< s, T_sp of the run
  double sampling_time = 0.0;        ///< s, T of the run
  int fallback_cycles = 0;           ///< cycles with a fallback status
  int invalid_cycles = 0;            ///< cycles with invalid input
  int saturated_cycles = 0;          ///< cycles with a saturated command
  double zmp_ref_max_outside = 0.0;  ///< m, worst distance of the ZMP reference outside support
  std::vector<Push> pushes;          ///< the run's pushes, for plots
  /// @brief Share of the cycles with some servo at its torque limit (full robot; NaN, null in
  /// summary.json, on the ideal robot). At the limit: |torque| ≥ kTorqueLimitRatio × the limit in
  /// at least one physics step of the cycle.
  double torque_limit_share = std::numeric_limits<double>::quiet_NaN();
  /// @brief The same per force-limited servo, in the model's actuator order (empty: ideal robot).
  std::vector<ServoLimitShare> torque_limit_by_joint;
  /// @brief Plant-specific numbers (e.g. the full robot's IK residuals), written as top-level keys
  /// after the fields (their meaning: the plant's documentation, docs/mujoco.md).
  std::vector<std::pair<std::string, double>> extra;
};

/// @brief Calls `v(key, field, description)` for every field of `s` (the keys of summary.json).
template <class V>
void visit_fields(V& v, RunSummary& s) {
  v("scenario", s.scenario, "scenario name");
  v("sim", s.sim, "plant (simulator): lipm or mujoco");
  v("duration_s", s.duration_s, "s, simulated time actually run");
  v("fallen", s.fallen, "whether the robot fell (the run stopped then)");
  v("fall_time", s.fall_time, "s, when the robot fell; null when it did not");
  v("steps", s.steps, "footsteps placed (touch-downs)");
  v("sole_polygon", s.sole_polygon, "m, sole vertices in the sole frame, counter-clockwise");
  v("cycle_us", s.cycle_us, "us, {median, p99, max} of the controller cycle");
  v("real_time_factor", s.real_time_factor, "simulated time / wall time of the whole loop");
  v("step_duration", s.step_duration, "s, single-support duration T_sp");
  v("sampling_time", s.sampling_time, "s, control period T");
  v("fallback_cycles", s.fallback_cycles, "cycles with a fallback status (previous plan, capture)");
  v("invalid_input_cycles", s.invalid_cycles, "cycles whose input was invalid");
  v("saturated_cycles", s.saturated_cycles, "cycles whose command was clipped");
  v("zmp_ref_max_outside_m", s.zmp_ref_max_outside,
    "m, worst distance of the ZMP reference outside the support polygon the controller assumed");
  v("pushes", s.pushes, "the run's pushes {t, impulse, duration}");
  v("torque_limit_share", s.torque_limit_share,
    "full robot: share of the cycles with some servo at its torque limit (torque magnitude >= "
    "kTorqueLimitRatio of it, sim/run_summary.hpp, in at least one physics step); null on the "
    "ideal robot");
  v("torque_limit_by_joint", s.torque_limit_by_joint,
    "full robot: {joint, share} of every force-limited servo, the share of the cycles with that "
    "servo at its limit; [] on the ideal robot");
}

}  // namespace cpwalk
