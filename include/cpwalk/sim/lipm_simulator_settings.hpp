#pragma once
/// @file
/// @brief Settings of the ideal robot: a linear inverted pendulum integrated exactly (eq. 1) with
/// the controller's ZMP clamped to the real support polygon.

#include <cstdint>

namespace cpwalk {

/// @brief Smallest integration step of the ideal robot, s (bounds the work of a run: at most
/// 10^5 substeps per simulated second; docs/robustness.md F6).
inline constexpr double kMinLipmTimeStep = 1e-5;
/// @brief Smallest mass_scale and com_height_scale (model mismatch, not another robot).
inline constexpr double kMinModelScale = 0.01;
/// @brief Largest mass_scale and com_height_scale.
inline constexpr double kMaxModelScale = 100.0;

/// @brief Settings of LipmSimulator (a scenario's `lipm:` section).
struct LipmSimSettings {
  double time_step = 0.001;         ///< s, integration step (pushes and forces are resolved at it)
  double mass_scale = 1.0;          ///< actual mass / the controller's mass (model mismatch)
  double com_height_scale = 1.0;    ///< actual CoM height / the controller's z_c (model mismatch)
  double noise_com_position = 0.0;  ///< m, std-dev of Gaussian noise on the measured CoM
  double noise_com_velocity = 0.0;  ///< m/s, std-dev on the measured CoM velocity
  double noise_zmp = 0.0;           ///< m, std-dev on the measured ZMP
  int delay_cycles = 0;             ///< control cycles of measurement delay
  /** @brief s: from this time on the measurement is stuck at its last value for
   *  `freeze_cycles` control cycles (a frozen state estimate; negative: never). */
  double freeze_time = -1.0;
  int freeze_cycles = 3;  ///< control cycles the frozen measurement lasts
  /** @brief s: the feet lose contact for one control period from this time on: no horizontal
   *  force, the CoM moves on at constant velocity (negative: never). */
  double contact_loss_time = -1.0;
  std::uint64_t seed = 1;  ///< noise seed (runs are deterministic)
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

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, LipmSimSettings& s) {
  v("time_step", s.time_step, "s, integration step, >= 1e-5");
  v("mass_scale", s.mass_scale, "actual/model mass, in [0.01, 100]");
  v("com_height_scale", s.com_height_scale, "actual/model CoM height, in [0.01, 100]");
  v("noise_com_position", s.noise_com_position, "m, measurement noise std-dev");
  v("noise_com_velocity", s.noise_com_velocity, "m/s, measurement noise std-dev");
  v("noise_zmp", s.noise_zmp, "m, measurement noise std-dev");
  v("hand_height", s.hand_height, "m, height at which hands forces act");
  v("delay_cycles", s.delay_cycles, "control cycles of measurement delay");
  v("freeze_time", s.freeze_time, "s, measurement stuck from then on, negative = never");
  v("freeze_cycles", s.freeze_cycles, "control cycles the measurement stays stuck");
  v("contact_loss_time", s.contact_loss_time, "s, no contact for one cycle, negative = never");
  v("seed", s.seed, "noise seed");
  v("fall_com_distance", s.fall_com_distance, "m, CoM distance from support that is a fall");
}

}  // namespace cpwalk
