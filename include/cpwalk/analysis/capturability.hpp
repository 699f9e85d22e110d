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
  /// `swing` is known: the free-timing bounds limit the current step's landing to what the swing
  /// foot can reach by its touch-down (free_timing_push_bound()); otherwise the landing may be
  /// anywhere in the step box at any time (a looser bound).
  bool swing_known = false;
  /// m, the swing foot's horizontal position (world), `swing_age` s before the push
  Vec2 swing{0, 0};
  double swing_age = 0.0;  ///< s, ≥ 0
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
  /// N·s, the bound with the step timing the controller can use (controller_step_timing(),
  /// free_timing_push_bound(); 0 until it is computed).
  double usable_impulse = 0.0;
  double usable_time_left = 0.0;  ///< s, the time to the touch-down that gives usable_impulse
  /// N·s, the free-timing bound (every step's duration in [T_min, T_max]; the headline's).
  double free_impulse = 0.0;
  double free_time_left = 0.0;  ///< s, the time to the touch-down that gives free_impulse
  /// the free-timing bound's support is the planned stance foot (false: the previous stance foot,
  /// still loaded at the push; docs/sweep.md, "The state and the support at the push")
  bool free_planned_stance = true;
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

/// Step-timing limits of a bound (docs/sweep.md, "Free step timing"): every step lasts from
/// `min_duration` to `max_duration` (touch-down to touch-down), the first `free_steps` steps from
/// the current one; later steps take T_sp. T_min = T_max = T_sp is the fixed-timing bound.
struct StepTimingLimits {
  double min_duration = 0.0;  ///< s, T_min
  double max_duration = 0.0;  ///< s, T_max (≥ T_min)
  int free_steps = 1000;      ///< steps whose timing is free (counted from the current one)
  /// With the swing foot known (PushState::swing_known), the current step may touch down at any
  /// time from the push, where the swing foot reaches by then, rather than no earlier than
  /// min_duration after its lift-off (T_min is the time to reach any landing of the box from a
  /// lift-off; the current swing foot's reach is modelled exactly). The free-timing bound's.
  bool current_step_by_reach = false;
};

/// The windows of Δt_1 … Δt_N for a push with `time_left` s to the nominal end of the current
/// step of T_sp = `step_duration` s (elapsed e = T_sp − time_left). Current step:
/// [max(0, T_min − e), max(that, T_max − e)] — the step lasts from T_min to T_max after its
/// lift-off, as every later step (where the swing foot can be by then is the reach limit of
/// free_timing_push_bound(), not the window's). Later steps: [T_min, T_max]. Steps beyond
/// `free_steps`: T_sp. Nested limits give nested windows.
std::vector<StepTimingWindow> step_timing_windows(const StepTimingLimits& limits, double time_left,
                                                  double step_duration, int steps);

/// The step timing the controller can use after a push (docs/formulation.md, "Step timing"), the
/// one definition (step_time_cycles()). With step_timing_adaptation: every step from T_min to
/// T_max. Without: it never ends a step early (T_min = T_sp) and waits at most until T_max (the
/// step extension; none when push_recovery_trigger is 0), in every step that ends while recovery
/// lasts: the steps k ≥ 1 with time_left + (k − 1) T_sp ≤ push_recovery_time + sampling_time
/// (detected at the next cycle at the latest).
StepTimingLimits controller_step_timing(const WalkingControllerSettings& settings,
                                        double time_left);

/// The free-timing bound of a push (docs/sweep.md, "Free step timing").
struct FreeTimingBound {
  double impulse = 0.0;    ///< N·s, the bound (max over the timing of min over the axes)
  double time_left = 0.0;  ///< s, Δt_1 of a timing that reaches it (touch-down after the push)
  std::vector<double> dt;  ///< s, that timing: dt[k − 1] = Δt_k
  /// N·s, min over the axes at that timing: ≤ impulse, equal up to rounding (the duality gap)
  double reached = 0.0;
};

/// The capturability bound of push_bound() with free timing of every step: Δt_k in
/// step_timing_windows(limits, state.time_left, T_sp, steps). Per stance-frame axis a,
/// J_a/|u_a| = K_a (r_a − o_a + Σ_k ℓ_{a,k} P_k) with P_k = Π_{j≤k} e^{−ωΔt_j}; the axes share the
/// timing, so the bound is max over the timing of min over the axes. In P the windows are linear
/// constraints (lo_k P_{k−1} ≤ P_k ≤ hi_k P_{k−1}, a convex polytope) and each J_a is linear,
/// so the max-min is a linear programme; by its duality it is min over λ ∈ [0, 1] of
/// max over the timing of λ J_x + (1 − λ) J_y, each inner max exact by max_timed_sum() and the
/// outer function convex in λ (golden-section search, ~1e-12 relative). The timing of the
/// optimum is the crossing of the two axes on the segment between the inner maximisers on either
/// side of λ*. Equals push_bound().impulse when T_min = T_max = T_sp and the swing foot is
/// unknown.
///
/// **Swing reach** (state.swing_known): the current step's landing is also limited by the swing
/// foot's reach, the controller's own reach box (docs/formulation.md): a touch-down Δt_1 after
/// the push lands within ± settings.swing_max_speed (Δt_1 + swing_age) of the swing foot per
/// stance-frame axis, so ℓ_{a,1}(Δt_1) = min(ℓ_{a,1}, s_a + v (Δt_1 + swing_age)) (s_a: the swing
/// foot along the axis from the stance sole centre). ℓ_{a,1} P_1 is then concave in P_1
/// (min(ℓ P, (c − (v/ω) ln P) P)), so each J_a is concave, the max-min a convex programme and the
/// duality still exact; the inner maximum's first stage is solved in closed form on each linear
/// piece of ℓ_1(Δt_1) (best_first_step() in the source). Throws ConfigError naming the field for
/// T_max < T_min, a negative T_min or swing_age, or a non-finite swing position.
FreeTimingBound free_timing_push_bound(const WalkingControllerSettings& settings,
                                       const RobotDescription& robot, double mass,
                                       const PushState& state, const Vec2& u, double push_duration,
                                       int steps, const StepTimingLimits& limits);

}  // namespace cpwalk
