#pragma once
/// @file
/// @brief The N-step capturability bound of the LIPM per push direction (notes §5, docs/sweep.md).
//
// The N-step capturability bound of the LIPM (Koolen et al. 2012; notes §5), per push direction,
// for the state of the robot at the push time. docs/sweep.md states every decision. The
// recursion itself, d_k = r + (d_{k−1} − r + ℓ_k) e^{−ω Δt_k}, and its input CapturabilityInput
// are in model/capture_range.hpp (the controller's push recovery uses it too).

#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/capture_range.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk {

/// d_N: the largest capture-point offset from the stance sole centre along u that is
/// N-step capturable (n_step_capture_offset() on a validated input). Throws ConfigError naming the
/// field for negative times or N < 0.
double capturable_offset(const CapturabilityInput& in);

/// Support function of the sole polygon (sole frame, m) rotated by `yaw`, along the unit
/// direction `u` (world frame): max over the vertices v of u·R(yaw)v, m.
double cop_reach(const std::vector<Vec2>& sole_polygon, double yaw, const Vec2& u);

/// Largest displacement along `u` of the next footstep relative to the stance foot allowed by
/// the step bounds (eqs. 26–27, in the stance frame rotated by `yaw`): the swing foot lands on
/// the right of a left stance foot and on the left of a right one. m, negative when every
/// allowed step moves away from u.
double step_reach(const StepBounds& bounds, bool stance_left, double yaw, const Vec2& u);

/// The state of the robot at the push time, as the bound needs it.
struct PushState {
  Vec2 cp{0, 0};            ///< m, capture point ξ = c + ċ/ω just before the push (world)
  Pose2 stance;             ///< sole centre and yaw of the stance foot
  bool stance_left = true;  ///< the stance foot is the left one
  double time_left = 0.0;   ///< s, until the end of the current step
};

/// The bound of one push direction, with its parts (for the CSV and the docs).
struct PushBound {
  double cop_reach = 0.0;          ///< m, r (of the limiting direction, see `limiting_axis`)
  double first_step_reach = 0.0;   ///< m, ℓ_1 (idem)
  double next_step_reach = 0.0;    ///< m, ℓ_2 (idem)
  double time_left = 0.0;          ///< s
  double cp_offset = 0.0;          ///< m, e·(ξ − stance sole centre) before the push (idem)
  double capturable_offset = 0.0;  ///< m, d_N (idem)
  /// N·s, the bound: the smallest over the stance-frame axes a with u_a ≠ 0 of J_a / |u_a|, J_a
  /// the 1-D bound along sign(u_a)·e_a. The LIPM's x and y dynamics decouple and a rectangular
  /// sole and the box step bounds constrain each axis separately, so this is the exact N-step
  /// bound for them (a necessary condition for any other sole). May be ≤ 0 when the unpushed
  /// state is already outside the bound.
  double impulse = 0.0;
  char limiting_axis = 'x';  ///< stance-frame axis whose bound limits: 'x' or 'y'
  /// N·s, the 1-D bound along u itself (support functions of the sole and the step box along
  /// u): an upper bound, not reachable for oblique pushes; reported for comparison.
  double projected_impulse = 0.0;
  /// N·s, the free-timing bound (free_timing_push_bound(); 0 until it is computed): the current
  /// step may end anywhere in a window around its nominal end.
  double free_impulse = 0.0;
  double free_time_left = 0.0;  ///< s, the time left in the current step that gives free_impulse
};

/// The 1-D bound along the unit direction `e` (world frame): d_N from the support functions of
/// the sole and the step bounds along e, and m ω (d_N − e·(ξ − stance)) scaled by
/// ωτ/(1 − e^{−ωτ}) for a push spread evenly over τ = `push_duration` s (exact with the CoP held
/// at its reach during the push). Fills every field but `limiting_axis`/`projected_impulse`.
PushBound directional_bound(const WalkingControllerSettings& settings,
                            const RobotDescription& robot, double mass, const PushState& state,
                            const Vec2& e, double push_duration, int steps);

/// The capturability bound of a push along the unit direction `u` (world frame) in `state`, for
/// a push spread evenly over `push_duration` s (0: instantaneous) on a robot of `mass` kg, over
/// `steps` steps (PushBound::impulse says how the axes combine).
PushBound push_bound(const WalkingControllerSettings& settings, const RobotDescription& robot,
                     double mass, const PushState& state, const Vec2& u, double push_duration,
                     int steps);

/// The free-timing bound of a push (docs/sweep.md, "Free step timing").
struct FreeTimingBound {
  double impulse = 0.0;    ///< N·s, the bound
  double time_left = 0.0;  ///< s, the time left in the current step (Δt_1) that gives it
};

/// The capturability bound of push_bound() with free timing of the current step: it may end
/// anywhere from `earliest` to `latest` s after its nominal end (state.time_left from now;
/// earliest ≤ latest, negative = early; Δt_1 is clamped at 0), every later step after T_sp. The
/// two stance-frame axes share the touch-down time, so the bound is max over Δt_1 of the min over
/// the axes of J_a(Δt_1)/|u_a|. Each J_a is c_a + b_a e^{−ωΔt_1} (model/capture_range.hpp,
/// free_timing_capture_offset()), monotone, so the maximum is at an end of the window or where
/// the two axes' bounds cross (found by bisection). Equals push_bound().impulse when
/// earliest = latest = 0. Throws ConfigError naming the field for latest < earliest.
FreeTimingBound free_timing_push_bound(const WalkingControllerSettings& settings,
                                       const RobotDescription& robot, double mass,
                                       const PushState& state, const Vec2& u, double push_duration,
                                       int steps, double earliest, double latest);

}  // namespace cpwalk
