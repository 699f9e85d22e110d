#pragma once
/// @file
/// @brief The ground's wrench on each sole, measured by the ankle 6-axis force/torque sensors of
/// the full robot (`l_foot_force`/`l_foot_torque`, `r_foot_*` on the sole sites, as iCub's foot
/// F/T sensors), with the feet's own weight and inertial load removed: each sole's normal force
/// and CoP, the stabilizer's measurements (stabilizer/stabilizer.hpp, docs/stabilizer.md).

#include <mujoco/mujoco.h>

#include <string>

#include "cpwalk/core/types.hpp"

namespace cpwalk::mujoco {

/// @brief Names of the foot bodies and ankle sensors in the model.
struct FootWrenchSettings {
  /**@{*/
  /// @brief Foot bodies (each carries its sensors' site at the sole centre, z up).
  std::string left_foot_body = "l_foot", right_foot_body = "r_foot";
  /**@}*/
  /**@{*/
  /// @brief Ankle force sensors (MuJoCo `force`: what the ankle applies to the foot, site frame).
  std::string left_force_sensor = "l_foot_force", right_force_sensor = "r_foot_force";
  /**@}*/
  /**@{*/
  /// @brief Ankle torque sensors (MuJoCo `torque`, about the site, site frame).
  std::string left_torque_sensor = "l_foot_torque", right_torque_sensor = "r_foot_torque";
  /**@}*/
  bool compensate_foot_inertia = true;  ///< remove the foot's weight and m·a (Newton's law)
  double min_normal_force = 1.0;        ///< N, below it the CoP is NaN (no contact)
};

/// @brief The ground's wrench on one sole.
struct FootWrench {
  Vec3 force = Vec3::Zero();          ///< N, world frame
  Vec3 torque = Vec3::Zero();         ///< N·m, about the sole site, world frame
  Vec3 local_force = Vec3::Zero();    ///< N, sole (site) frame
  Vec3 local_torque = Vec3::Zero();   ///< N·m, about the site, sole frame
  double normal_force = 0.0;          ///< N, along the sole's normal (local z)
  Vec2 local_cop = Vec2(kNaN, kNaN);  ///< m, sole frame: (−τ_y, τ_x)/f_z; NaN when unloaded
  Vec2 cop = Vec2(kNaN, kNaN);        ///< m, world (the sole plane's point, x and y)
};

/// @brief Both soles.
struct FootWrenches {
  FootWrench left;   ///< the left sole
  FootWrench right;  ///< the right sole
};

/// @brief The soles' wrenches averaged over a period: the samples add()ed since reset(), e.g.
/// every physics step of an IK period (`mujoco.foot_wrench_period_mean`, docs/stabilizer.md,
/// "stop_and_go's 0.15 m/s segments at the candidate").
///
/// One sample per period aliases what the sole does within it: with the servo setpoints held for
/// the IK period (`mujoco.servo_interpolation` off) a walking stance sole's CoP ramps by about
/// 15 mm within each 5 ms period and the sample at the IK tick is the ramp's end. The mean wrench
/// of the N samples is (1/N) Σ (F_k, τ_k); its CoP, (−τ̄_y, τ̄_x)/f̄_z in the sole frame, is the
/// normal-force-weighted mean of the samples' CoPs, Σ f_k c_k / Σ f_k (f_k c_k = (−τ_y, τ_x)_k):
/// the contact forces' CoP over the period (tests/mujoco/test_foot_wrench.cpp). `cop` (world) is
/// the same weighted mean of the samples' world CoPs. No heap allocation.
class FootWrenchMean {
 public:
  /// @brief `min_normal_force`: N, below it the mean's CoP is NaN (FootWrenchSettings').
  explicit FootWrenchMean(double min_normal_force = FootWrenchSettings{}.min_normal_force);
  void reset();                       ///< forget the samples
  void add(const FootWrenches& w);    ///< one sample (e.g. one physics step)
  int samples() const { return n_; }  ///< samples since reset()
  /// @brief The mean of the samples (all zero, CoPs NaN, without samples).
  FootWrenches mean() const;

 private:
  struct Sums {
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    Vec3 local_force = Vec3::Zero(), local_torque = Vec3::Zero();
    Vec2 fz_cop = Vec2::Zero();  // Σ f_z · cop (world) over the samples with a CoP
    double fz_with_cop = 0.0;
  };
  static void add_to(Sums& s, const FootWrench& w);
  FootWrench mean_of(const Sums& s) const;
  double min_normal_force_;
  Sums sums_[2];
  int n_ = 0;
};

/// @brief Ankle F/T sensors → the ground's wrench on the soles.
///
/// The sensors read the force f and torque τ (site frame, rotation R) that the ankle applies to
/// the foot. Newton's law for a foot of mass m whose CoM c accelerates by a (proper acceleration
/// a − g, `mj_objectAcceleration`): F_ground = m (a − g) − R f; moments about the site s,
/// neglecting the foot's rotational inertia: τ_ground = −R τ + (c − s) × m (a − g). Without the
/// compensation, F_ground = −R f and τ_ground = −R τ. Checked against the contact forces
/// (`mj_contactForce`) in tests/mujoco/test_foot_wrench.cpp.
class FootWrenchEstimator {
 public:
  /// @brief Throws ConfigError naming a missing body or sensor, or a sensor on another body.
  explicit FootWrenchEstimator(const mjModel* model, const FootWrenchSettings& settings = {});
  /// @brief The wrenches of the state whose sensors `d` holds (after mj_forward or mj_step). No
  /// heap allocation.
  FootWrenches measure(const mjData* d) const;

 private:
  struct Foot {
    int body = -1, site = -1, force_adr = -1, torque_adr = -1;
  };
  FootWrench measure_foot(const mjData* d, const Foot& f) const;
  const mjModel* m_;
  FootWrenchSettings s_;
  Foot feet_[2];
};

}  // namespace cpwalk::mujoco
