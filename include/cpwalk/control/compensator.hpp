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

#include "cpwalk/core/types.hpp"
#include "cpwalk/settings/controller_settings.hpp"
#include "cpwalk/settings/interaction_settings.hpp"

namespace cpwalk {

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
