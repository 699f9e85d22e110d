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

/// @brief The window of one step's Δt_k, s: for the current step (k = 1) the time from now to its
/// touch-down, for a later one its duration (touch-down to touch-down, no double support).
struct StepTimingWindow {
  double min = 0.0;  ///< s, earliest
  double max = 0.0;  ///< s, latest (≥ min)
};

/// @brief The best timing of a weighted sum of the recursion's products (see max_timed_sum()).
struct TimedSum {
  double value = 0.0;      ///< the largest Σ_k w_k Π_{j≤k} e^{−ω Δt_j} over the windows
  std::vector<double> dt;  ///< s, a maximiser: dt[k − 1] = Δt_k
};

/// @brief max over Δt_k ∈ windows[k − 1] (k = 1 … K, K = windows.size() = weights.size()) of
/// S = Σ_k w_k Π_{j≤k} e^{−ω Δt_j}. Unrolled, the recursion is d_N = r + Σ_k ℓ_k Π_{j≤k} e^{−ωΔt_j}
/// (w_k = ℓ_k), so this is the free-timing d_N − r. Exact, from the innermost step outwards:
/// V_{K+1} = 0, V_k = max over Δt_k of e^{−ωΔt_k} (w_k + V_{k+1}), the earliest Δt_k when
/// w_k + V_{k+1} ≥ 0 (the stage's offset is positive: step as early as possible), else the latest
/// (stay on the stance foot as long as possible); each stage is increasing in V_{k+1}, so
/// maximising the inner stages first is optimal. No validation (ω > 0, min ≤ max assumed).
TimedSum max_timed_sum(double omega, const std::vector<double>& weights,
                       const std::vector<StepTimingWindow>& windows);

/// @brief d_N of the recursion with the timing vector dt (dt[k − 1] = Δt_k, dt.size() ≥ in.steps;
/// `in.time_left` and `in.step_duration` are not used). No validation.
double n_step_capture_offset(const CapturabilityInput& in, const std::vector<double>& dt);

/// @brief The step reaches ℓ_1 … ℓ_N of `in` (alternating first_step_reach, next_step_reach).
std::vector<double> step_reaches(const CapturabilityInput& in);

/// @brief d_N with free timing of every step: Δt_k anywhere in windows[k − 1] (windows.size() =
/// in.steps; `in.time_left` and `in.step_duration` are not used): r + max_timed_sum() of the
/// step reaches. Exact, closed form; N ≤ 0 gives r.
struct FreeTimingOffset {
  double offset = 0.0;     ///< m, the largest d_N over the windows
  std::vector<double> dt;  ///< s, the Δt_k that give it (dt[0] = Δt_1, the time left)
};
/// @brief FreeTimingOffset of `in` over `windows` (no validation; see above).
FreeTimingOffset free_timing_capture_offset(const CapturabilityInput& in,
                                            const std::vector<StepTimingWindow>& windows);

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
