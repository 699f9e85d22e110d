#pragma once
/// @file
/// @brief Swing-foot trajectories (paper §III: "quintic polynomial interpolation using the current
/// and the predicted footstep pose at each iteration").
///
/// Horizontal position and yaw: a quintic from the foot's current state (position, velocity,
/// acceleration) to the newest landing pose with zero velocity and acceleration, re-planned
/// every control cycle over the time left in the step. At lift-off the state is at rest, so the
/// trajectory starts with zero velocity and acceleration. Height: a fixed profile of the step
/// phase, a quintic rise to the apex at mid-step and a quintic descent, each with zero velocity
/// and acceleration at both ends.
///
/// Safe swing path (docs/formulation.md, "Safe swing paths"): given the stance sole, each re-plan
/// samples the new path and, where the swing sole would come closer to the stance sole than the
/// margin in the ground plane, adds a lateral detour away from it (eq. S2): a bump
/// d·b(s)·n, b(s) = 64 s³(1−s)³ over the time left (zero position, velocity and acceleration at
/// both ends, so the path stays C² across re-plans).

#include <array>

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Quintic polynomial p(t) = Σ c_i t^i on [0, duration].
struct Quintic {
  double c[6] = {0, 0, 0, 0, 0, 0};  ///< coefficients c_0 … c_5
  double duration = 0.0;             ///< s
  /** @brief Position, velocity, acceleration at t (clamped to [0, duration]). */
  Vec3 evaluate(double t) const;
  /** @brief Position at t (clamped), the first entry of evaluate(t), bit for bit. */
  double value(double t) const;
  /// @brief Quintic from (p0, v0, a0) to (p1, v1, a1) in `duration` > 0 s. A non-positive duration
  /// gives the constant p1.
  static Quintic between(double p0, double v0, double a0, double p1, double v1, double a1,
                         double duration);
};

/// @brief Swing-foot state: pose, velocity and acceleration (world frame).
struct SwingFootState {
  Vec3 position{0, 0, 0};      ///< m (z above the ground)
  Vec3 velocity{0, 0, 0};      ///< m/s
  Vec3 acceleration{0, 0, 0};  ///< m/s²
  /**@{*/
  double yaw = 0.0, yaw_rate = 0.0, yaw_acc = 0.0;  ///< rad, rad/s, rad/s²
  /**@}*/
};

/// @brief What the swing path keeps clear of: the stance sole (its polygon in the sole frame,
/// convex CCW, at `stance` in the world) by `margin` m in the ground plane.
struct SwingKeepOut {
  static constexpr int kMaxVertices = 16;  ///< capacity
  std::array<Vec2, kMaxVertices> sole{};   ///< m, sole polygon (sole frame), vertices 0..count−1
  int count = 0;                           ///< vertices in use (both soles have this polygon)
  Pose2 stance;                            ///< the stance sole's pose (world)
  double margin = 0.0;                     ///< m, clearance kept
};

/// @brief Signed distance between two convex polygons (CCW): the Euclidean distance when they
/// are disjoint, minus the smallest separating-axis overlap (edge normals) when they overlap.
double convex_distance(const Vec2* a, int na, const Vec2* b, int nb);
/// @brief Ground-plane signed distance (convex_distance) of the sole placed at `swing` from the
/// stance sole of `k`.
double sole_clearance(const SwingKeepOut& k, const Pose2& swing);

/// @brief The swing foot's trajectory over one step, re-planned towards the newest landing pose.
class SwingFootTrajectory {
 public:
  /// @brief Start of a swing at `t_start` (s): lift-off pose (at rest), step duration T_sp (s),
  /// apex height (m).
  void start(const Pose2& lift_off, double step_duration, double apex, double t_start);
  /// @brief Re-plan at time t (s) towards `landing` (world), keeping the current state; with
  /// `keep_out`, the path detours laterally where it would pass closer to the stance sole than
  /// its margin (eq. S2).
  void replan(double t, const Pose2& landing, const SwingKeepOut* keep_out = nullptr);
  /// @brief Amplitude d (m) of the current lateral detour (0: none).
  double detour() const { return detour_; }
  /// @brief At time t (s, before t_end()), move the touch-down `extra` s later (push recovery):
  /// the height is re-planned from its state at t as a quintic descent to the ground at rest at
  /// the new t_end(); call replan() after it to re-plan the horizontal motion over the new time.
  void extend(double t, double extra);
  /// @brief At time t (s, before t_end()), move the touch-down to `t_end` (> t; earlier or
  /// later: step timing adaptation, docs/formulation.md "Step timing"): the rest of the height
  /// profile is played at the rate that ends it at the new time (the height is continuous, its
  /// rate scales); call replan() after it to re-plan the horizontal motion over the new time.
  void retime(double t, double t_end);
  /// @brief State at time t (s); before the start the lift-off pose, after the end the landing
  /// pose.
  SwingFootState evaluate(double t) const;
  /// @brief evaluate(t)'s x, y and yaw, bit for bit, without the height and the rates (cheaper:
  /// the sampled clearance check of eq. (S2) needs no more).
  Pose2 ground_pose(double t) const;
  /// @brief Start time of the swing, s.
  double t_start() const { return t_start_; }
  /// @brief Touch-down time, s: t_start() + T_sp.
  double t_end() const { return t_start_ + step_duration_; }
  /// @brief The landing pose planned last (world).
  const Pose2& landing() const { return landing_; }
  /// @brief Height profile at phase time τ ∈ [0, T_sp]: returns (z, ż, z̈).
  static Vec3 height_profile(double tau, double step_duration, double apex);

 private:
  Vec3 height(double t) const;  // (z, ż, z̈) at time t, with an extension's descent
  Vec3 bump(double t) const;    // (b, ḃ, b̈) of the detour at time t (zero outside it)
  void plan_detour(double t, const SwingKeepOut& k);
  double min_clearance(const SwingKeepOut& k, int& worst) const;  // over the sampled path
  Quintic x_, y_, yaw_;
  Quintic z_descent_;               // after extend(): the height from t_descent_ on
  double t_descent_ = kInf;         // start of z_descent_ (∞: the fixed profile throughout)
  double profile_duration_ = 0.64;  // T_sp of the fixed height profile (without extensions)
  // retime(): from t_warp_ on the profile's time is tau_warp_ + (t − t_warp_) · warp_rate_
  double t_warp_ = kInf, tau_warp_ = 0.0, warp_rate_ = 1.0;
  double t_plan_ = 0.0;  // time at which x_, y_, yaw_ start
  double t_start_ = 0.0, step_duration_ = 0.64, apex_ = 0.028;
  Pose2 landing_;
  double detour_ = 0.0;    // d of eq. (S2), m
  Vec2 detour_dir_{0, 0};  // n: the stance sole's lateral axis, towards the swing foot
  double t_detour_ = 0.0, detour_duration_ = 0.0;  // the bump's start and length, s
};

}  // namespace cpwalk
