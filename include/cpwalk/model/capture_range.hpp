#pragma once
/// @file
/// @brief The N-step capturability recursion of the LIPM (Koolen et al. 2012; notes §5,
/// docs/sweep.md): how far from the stance sole centre the capture point may be and still be
/// captured by N steps with the CoP at the sole's edge, at fixed step timing.
///
/// @code{.unparsed}
///   d_0 = r,   d_k = r + (d_{k−1} − r + ℓ_k) e^{−ω Δt_k}
/// @endcode
///
/// computed from the last step inwards; the outermost step (the one that ends the current stance)
/// has Δt = the time left in the current step, the others the step duration T_sp. The step
/// reaches ℓ_k alternate between the two stance sides (the step bounds fix the side the swing
/// foot lands on), so ℓ_k can be negative for a push towards the stance side. Used by the
/// controller's push recovery (lateral_capture_range) and by analysis/capturability (the push
/// sweep's bound).

#include <array>
#include <vector>

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Inputs of the scalar recursion, all along one push direction u.
struct CapturabilityInput {
  double omega = 0.0;             ///< 1/s, √(g/z_c)
  double cop_reach = 0.0;         ///< m, r: furthest CoP point of the sole along u
  double first_step_reach = 0.0;  ///< m, ℓ of the step ending the current stance (may be < 0)
  double next_step_reach = 0.0;   ///< m, ℓ of the step after it (the other stance side)
  double time_left = 0.0;         ///< s, Δt of the first step: time left in the current step
  double step_duration = 0.0;     ///< s, Δt of every later step
  int steps = 3;                  ///< N, number of steps taken into account (≥ 0)
};

/// @brief d_N of the recursion above: the largest capture-point offset from the stance sole
/// centre along u that is N-step capturable, m. No validation (analysis/capturability's
/// capturable_offset() checks the input); N ≤ 0 gives r.
double n_step_capture_offset(const CapturabilityInput& in);

/// @brief d_N with free timing of the first step: its Δt anywhere in [t_min, t_max] (s,
/// 0 ≤ t_min ≤ t_max; `in.time_left` is not used), every later step T_sp as in the recursion.
/// Only the outermost stage depends on Δt_1: d_N(Δt_1) = r + (d_{N−1} − r + ℓ_1) e^{−ω Δt_1},
/// monotone in Δt_1 because the step reach ℓ_1 (the step bounds) does not depend on when the foot
/// lands, so the maximum is at an end of the window: t_min when d_{N−1} − r + ℓ_1 ≥ 0 (step as
/// early as possible), else t_max (stay on the stance foot as long as possible). Exact, closed
/// form; N ≤ 0 gives r at t_min.
struct FreeTimingOffset {
  double offset = 0.0;     ///< m, the largest d_N over the window
  double time_left = 0.0;  ///< s, the Δt_1 that gives it
};
/// @brief FreeTimingOffset of `in` over [t_min, t_max] (no validation; see above).
FreeTimingOffset free_timing_capture_offset(const CapturabilityInput& in, double t_min,
                                            double t_max);

/// @brief The lateral capture range of a foot that has just landed: how far outwards (+y of a
/// left foot, −y of a right one) and inwards of its sole centre, along its y axis, the CP may be
/// and still be captured by the next `steps` steps of T_sp each (the first step goes inwards by at
/// least min_width, the next outwards by at most max_width, … for the outward range; the other
/// way round for the inward one). Index 0: a left foot, 1: a right foot. m.
struct LateralCaptureRange {
  std::array<double, 2> outward{};  ///< m, per foot (0 left, 1 right)
  std::array<double, 2> inward{};   ///< m, per foot (0 left, 1 right)
};

/// @brief The lateral capture range (see LateralCaptureRange) for ω (1/s), the step duration T_sp
/// (s), the lateral step bounds min_width ≤ |Δy| ≤ max_width (m, eq. 27), the sole polygon (sole
/// frame, m; its CoP reach r along ±y is at least 0, the sole centre) and N = `steps`.
LateralCaptureRange lateral_capture_range(double omega, double step_duration, double min_width,
                                          double max_width, const std::vector<Vec2>& sole_polygon,
                                          int steps);

}  // namespace cpwalk
