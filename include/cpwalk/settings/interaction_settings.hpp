#pragma once
/// @file
/// @brief Settings of the interaction stage (paper Fig. 2, Sec. III-B; control/compensator.hpp):
/// the ZMP/moment-error compensator and the hand-force admittance. Plain structs with defaults,
/// SI units in the comments.

namespace cpwalk {

/// @brief Settings of the Compensator (a scenario's `compensator:` section).
struct CompensatorSettings {
  bool enabled = false;         ///< in a scenario: add the feedback velocity to the command
  double rate = 20.0;           ///< 1/s, a of v̇ = −a v + b F̂ (x and y)
  double gain = 1.0;            ///< (m/s²)/N, b; DC gain b/a (m/s)/N
  double yaw_rate = 10.0;       ///< 1/s, a_θ
  double yaw_gain = 1.0;        ///< (rad/s²)/(N·m), b_θ
  double dead_zone = 0.02;      ///< m/s, on vx and vy
  double yaw_dead_zone = 0.02;  ///< rad/s
  double enable_time = 4.0;     ///< s, the loop is closed from this time on (the paper: after 4 s)
  /** @brief s, moving average of the felt force and moment before the lags (0: none). A walking
   * robot's ZMP error oscillates with its steps (up to 10 cm at each switch on the full robot);
   * over a stride (2 T_sp) the oscillation cancels and a sustained force remains. */
  double average_time = 0.0;
  /** @brief Field-wise equality. */
  bool operator==(const CompensatorSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, CompensatorSettings& s) {
  v("enabled", s.enabled, "add the compensator's feedback velocity to the command");
  v("rate", s.rate, "1/s, first-order lag rate on vx, vy");
  v("gain", s.gain, "(m/s^2)/N, input gain; DC gain = gain/rate");
  v("yaw_rate", s.yaw_rate, "1/s, first-order lag rate on the yaw rate");
  v("yaw_gain", s.yaw_gain, "(rad/s^2)/(N*m), yaw input gain");
  v("dead_zone", s.dead_zone, "m/s, dead-zone on vx, vy");
  v("yaw_dead_zone", s.yaw_dead_zone, "rad/s, dead-zone on the yaw rate");
  v("enable_time", s.enable_time, "s, the feedback loop is closed from this time on");
  v("average_time", s.average_time,
    "s, moving average of the felt force before the lags, 0 = none");
}

/// @brief Settings of the Admittance (a scenario's `admittance:` section).
struct AdmittanceSettings {
  bool enabled = false;         ///< in a scenario: add the admittance velocity to the command
  double mass = 0.5;            ///< kg (virtual), M
  double damping = 3.0;         ///< N·s/m, D
  double stiffness = 0.0;       ///< N/m, K (0: the robot goes where it is pulled and stays)
  double inertia = 0.5;         ///< kg·m², yaw
  double yaw_damping = 3.0;     ///< N·m·s/rad
  double yaw_stiffness = 0.0;   ///< N·m/rad
  double dead_zone = 0.02;      ///< m/s
  double yaw_dead_zone = 0.02;  ///< rad/s
  /** @brief Field-wise equality. */
  bool operator==(const AdmittanceSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, AdmittanceSettings& s) {
  v("enabled", s.enabled, "add the hand-force admittance velocity to the command");
  v("mass", s.mass, "kg, virtual mass M");
  v("damping", s.damping, "N*s/m, D");
  v("stiffness", s.stiffness, "N/m, K (0 = none)");
  v("inertia", s.inertia, "kg*m^2, yaw inertia");
  v("yaw_damping", s.yaw_damping, "N*m*s/rad");
  v("yaw_stiffness", s.yaw_stiffness, "N*m/rad");
  v("dead_zone", s.dead_zone, "m/s");
  v("yaw_dead_zone", s.yaw_dead_zone, "rad/s");
}

}  // namespace cpwalk
