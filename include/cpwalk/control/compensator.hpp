#pragma once
/// @file
/// @brief Interaction stage (paper Fig. 2, Sec. III-B): turning what the robot feels into
/// velocity commands.
///
/// Two components, each settings + state + one call per control cycle:
///
/// - Compensator — ZMP error and vertical-moment error → feedback velocity (vx, vy, yaw rate).
///   An external horizontal force F on the CoM of a robot that tracks its plan moves the ZMP by
///   F/(mω²) (model/lipm.hpp), so the force felt is F̂ = m ω² (p_measured − p_ref) (robot
///   frame). Per axis a first-order lag v̇ = −a v + b F̂ (DC gain b/a), then a dead-zone, then
///   the velocity limits. Yaw: ω̇ = −a_θ ω + b_θ (M_measured − M_ref). Defaults: the authors'
///   code (notes §2): a = 20 1/s, b = 1 → 0.05 (m/s)/N; a_θ = 10 1/s, b_θ = 1 → 0.1
///   (rad/s)/(N·m).
/// - Admittance — wrist forces/torques (both hands summed, robot frame) → velocity command:
///   M v̇ + D v + K x = F per axis and for yaw (x = ∫v), dead-zone, saturation.
///
/// Dead-zone: an output below the threshold is zero and the threshold is subtracted above it, so
/// the command is continuous. All updates are exact for the linear parts (no heap, no throw).

#include <vector>

#include "cpwalk/controller/settings.hpp"
#include "cpwalk/controller/walking_controller.hpp"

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

/// @brief Dead-zone with the threshold subtracted (continuous): 0 for |x| ≤ w, x − w·sign(x) above.
double dead_zone(double x, double width);

/// @brief The ZMP error an external horizontal force causes, from measurements over one control
/// cycle of `period` (s): the measured CoP (its mean over the cycle, m) minus the effective ZMP
/// that explains the measured capture-point motion from `cp_start` to `cp_end` (m) under the
/// LIPM of `omega` (1/s):
///   ξ_end = e^{ωT} (ξ_start − p_eff) + p_eff  ⇒  p_eff = (ξ_end − e^{ωT} ξ_start) / (1 − e^{ωT}).
/// A force F at height h moves the CoP by F h/(m g) away from p_eff, whatever the robot's tracking
/// error, so m ω² times the result is the force felt (F h/z_c). The rest is the rate of the
/// robot's angular momentum about its CoM divided by m g and the CoM's vertical acceleration,
/// periodic in a periodic gait and averaged out over a stride (`CompensatorSettings::
/// average_time`); at the touch-downs of a full robot's non-periodic gait they are not (use
/// felt_force there). Non-finite input gives a non-finite result (the Compensator then holds its
/// state).
Vec2 felt_zmp_error(const Vec2& cop_mean, const Vec2& cp_start, const Vec2& cp_end, double omega,
                    double period);

/// @brief The external horizontal force on a robot, from measurements over one control cycle of
/// `period` (s), by Newton's second law for the whole robot: its `mass` (kg) times the change of
/// its CoM velocity from `com_velocity_start` to `com_velocity_end` (m/s) over the cycle, minus
/// the mean horizontal contact force on it over the cycle (`contact_force_mean`, N, what foot
/// force sensors measure). Unlike the ZMP error (felt_zmp_error), it holds through the impacts of
/// touch-down, where the CoM's vertical deceleration breaks the LIPM's relation between the CoP
/// and the horizontal acceleration. For a force at any height it reads the force itself, F
/// (the ZMP error reads F h/z_c). The velocity terms telescope over a moving average, so a stride
/// average needs the velocities only at its ends. Non-finite input gives a non-finite result.
Vec2 felt_force(double mass, const Vec2& com_velocity_start, const Vec2& com_velocity_end,
                const Vec2& contact_force_mean, double period);

/// @brief ZMP error and vertical-moment error → feedback velocity (see the file comment).
class Compensator {
 public:
  /// @brief For a robot of `mass` (kg) and LIPM `omega` (1/s), updated every `period` (s); the
  /// output is saturated to `limits`.
  Compensator(const CompensatorSettings& settings, const VelocityLimits& limits, double mass,
              double omega, double period);
  /// @brief One cycle at time t: ZMP error (measured − reference, robot frame, m) and
  /// vertical-moment error (N·m). Returns the feedback velocity (zero before enable_time).
  /// Non-finite inputs hold the previous state.
  VelocityCommand update(double t, const Vec2& zmp_error, double moment_error);
  /// @brief Back to rest: zero filter state and an empty moving-average window.
  void reset();
  /// @brief The filtered velocities before the dead-zone and saturation.
  const Vec3& filtered() const { return state_; }

 private:
  CompensatorSettings s_;
  VelocityLimits limits_;
  double force_per_zmp_;      // m ω²
  double ax_, bx_, ay_, by_;  // exact discretisation of the lags
  Vec3 state_{0, 0, 0};
  std::vector<Vec3> window_;  // moving average (allocated once): ring of the last inputs
  Vec3 window_sum_{0, 0, 0};
  int window_head_ = 0, window_count_ = 0;
};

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

/// @brief Hand forces → velocity command through a virtual mass-damper-spring (see the file
/// comment).
class Admittance {
 public:
  /// @brief Updated every `period` (s); the output is saturated to `limits`.
  Admittance(const AdmittanceSettings& settings, const VelocityLimits& limits, double period);
  /// @brief One cycle: force (fx, fy, N) and vertical torque (N·m) in the robot frame → velocity.
  VelocityCommand update(const Vec2& force, double torque);
  /// @brief Back to rest (zero velocity and displacement).
  void reset();

 private:
  AdmittanceSettings s_;
  VelocityLimits limits_;
  double T_;
  Vec3 v_{0, 0, 0}, x_{0, 0, 0};
};

}  // namespace cpwalk
