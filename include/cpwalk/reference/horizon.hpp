#pragma once
/// @file
/// @brief Layout of the prediction horizon over the footsteps (a decision the paper leaves open,
/// docs/formulation.md §"Horizon layout").
///
/// The horizon is anchored to step boundaries: it covers the rest of the current step and m−1
/// whole steps, N = m·n − j samples, where n = T_sp/T and j = samples of the current step
/// already elapsed. Every sample keeps its absolute time and its footstep when j advances, so
/// the references never jump within a step; at a step boundary one whole step is appended.
///
/// Interval i (ZMP p_{k+i}, i = 0..N−1) and sample k+i+1 belong to step s(i) = ⌊(i + j)/n⌋, and
/// the time of sample k+i+1 since the start of its step is τ = (i + 1 + j − s·n)·T ∈ (0, T_sp].
/// This is the cyclic association of eq. (15) (matrices H^c, H^f) and of eq. (29).
///
/// Double support (docs/formulation.md, "Double support with a continuous ZMP transfer"): the
/// last d = `transfer` samples of every step but the last of the horizon are its ZMP transfer
/// from footstep s to footstep s+1 (the swing foot has landed at sample n − d of the step).

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Where the horizon stands in the step sequence: n, m, j and T (see the file comment).
struct HorizonLayout {
  int samples_per_step = 16;  ///< n
  int steps = 4;              ///< m (current + m−1 future)
  int elapsed = 0;            ///< j ∈ [0, n)
  double T = 0.04;            ///< s
  int transfer = 0;           ///< d ∈ [0, n/2]: samples of a step in double support (0: none)

  /// @brief N = m·n − j, samples in the horizon.
  int samples() const { return steps * samples_per_step - elapsed; }
  /// @brief Step s(i) = ⌊(i + j)/n⌋ of interval i.
  int step_of_interval(int i) const { return (i + elapsed) / samples_per_step; }
  /// @brief Time since the start of its step of sample i+1 (the end of interval i), s.
  double tau_of_interval_end(int i) const {
    const int s = step_of_interval(i);
    return (i + 1 + elapsed - s * samples_per_step) * T;
  }
  /// @brief Intervals of step s inside the horizon.
  int intervals_in_step(int s) const {
    return s == 0 ? samples_per_step - elapsed : samples_per_step;
  }
  /// @brief First interval of step s.
  int first_interval(int s) const {
    return s == 0 ? 0 : samples_per_step - elapsed + (s - 1) * samples_per_step;
  }
  /// @brief Sample of a step at which its swing foot lands and its transfer starts, n − d.
  int touchdown_sample() const { return samples_per_step - transfer; }
  /// @brief Interval i is in the ZMP transfer of its step s (s < m − 1; the last step has none).
  bool in_transfer(int i) const {
    const int s = step_of_interval(i);
    return transfer > 0 && s + 1 < steps &&
           i + elapsed - s * samples_per_step >= touchdown_sample();
  }
  /// @brief λ ∈ (0, 1): the mean over interval i of the transfer's progress from f_s to f_{s+1}
  /// (i in the transfer).
  double transfer_progress(int i) const {
    const int k = i + elapsed - step_of_interval(i) * samples_per_step - touchdown_sample();
    return (k + 0.5) / transfer;
  }
};

}  // namespace cpwalk
