#pragma once
/// @file
/// @brief The IMU's accelerometer reading the acceleration the integrator applied over each
/// physics step (`mujoco.accelerometer_from_step`, docs/stabilizer.md, "The stance sole's motion
/// under its anchor").
///
/// MuJoCo's accelerometer sensor is computed in mj_forward from the explicit acceleration
/// M⁻¹ f; the implicit integrator advances the velocity by (M − h ∂f/∂v)⁻¹ f instead, so the
/// sensor's integral is not the simulated velocity (a real accelerometer's is). This one replaces
/// the reading, after each mj_step, by the specific force of the IMU site over the step:
/// f = Rᵀ ((v⁺ − v) / h − g), v the site's world velocity from the root's free joint (the IMU
/// must be on the root body), R the site's orientation before the step (the other sensors'
/// instant).

#include <mujoco/mujoco.h>

#include <string>

#include "cpwalk/core/types.hpp"

namespace cpwalk::mujoco {

/// @brief Replaces the accelerometer's reading by the site's acceleration over the last step.
class StepAccelerometer {
 public:
  /// @brief Throws ConfigError naming a missing site or sensor, or an IMU site off the root
  /// body's free joint. `d` is the initial state (its velocity is the first step's start).
  StepAccelerometer(const mjModel* m, const mjData* d, const std::string& site,
                    const std::string& sensor);
  /// @brief After mj_step: overwrites the sensor's reading in `d`. No allocation.
  void apply(mjData* d);

 private:
  Vec3 site_velocity(const mjData* d, Mat3* R) const;  // world velocity and orientation, new state
  const mjModel* m_;
  int site_, acc_adr_;
  Vec3 offset_;                       // the site in the root body's frame
  Mat3 site_rot_ = Mat3::Identity();  // the site in the root body's frame
  Vec3 v_prev_ = Vec3::Zero();
  Mat3 R_prev_ = Mat3::Identity();
};

}  // namespace cpwalk::mujoco
