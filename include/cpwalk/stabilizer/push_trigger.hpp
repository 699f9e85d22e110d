#pragma once
/// @file
/// @brief The push-recovery trigger's allowance for the full robot's normal deviation
/// (docs/stabilizer.md, "A push trigger relative to the measured state's normal deviation";
/// docs/formulation.md, "Push recovery"). On the full robot fed the measured state (L = 1) the
/// measured CP departs from the CP that the last cycle's plan predicted for now by up to a few
/// centimetres in every step, mostly in the cycles after a touch-down; a fixed trigger then
/// fires while walking. This law keeps, for each cycle of the step (bin b, the cycle's index
/// from the step's start), the exponentially weighted mean square σ_b² of that error over the
/// cycles that did not trigger (time constant `time_constant`), and returns the allowance
/// k σ_b that the plant adds to `controller.push_recovery_trigger` in that cycle:
///
///   trigger_b = push_recovery_trigger + k max(0, σ_b − d),   σ_b² ← σ_b² + a (e² − σ_b²),
///   a = T_sp / τ,
///
/// d the dead zone (`dead_zone`: the cycles whose normal deviation is a few millimetres keep the
/// fixed trigger, so that small pushes in the middle of the step are still seen); with
/// `touchdown_cycles` n > 0 the allowance is 0 except in the first n cycles of the step (b < n).
/// k = 0 (the default): no allowance, the fixed trigger. No heap allocation in update().

#include <vector>

#include "cpwalk/settings/plant_settings.hpp"

namespace cpwalk {

/// @brief The allowance (see the file comment).
class PushTriggerAllowance {
 public:
  /// @brief `bins` ≥ 1 cycles per step (the nominal step's, T_sp / T; the standing cycles use one
  /// more bin), updated once a step each, every `step_duration` s. Throws ConfigError on bad
  /// settings, bins < 1 or a non-positive step duration.
  PushTriggerAllowance(const PushTriggerSettings& settings, int bins, double step_duration);
  /// @brief The last cycle's error `error` (m) in bin `bin` (clamped; negative: standing) that
  /// did (`triggered`) or did not exceed its trigger; only the latter enters σ_b². A non-finite
  /// error is ignored. No heap, no throw.
  void update(double error, int bin, bool triggered);
  /// @brief m, k max(0, σ_b − d) of bin `bin` (clamped; negative: standing); 0 outside the
  /// first `touchdown_cycles` bins when that is > 0 (standing included).
  double allowance(int bin) const;
  /// @brief m, σ_b.
  double deviation(int bin) const;
  /// @brief The cycles per step (the bins of a step; the standing bin not counted).
  int bins() const { return static_cast<int>(mean_sq_.size()) - 1; }

 private:
  int index(int bin) const;
  PushTriggerSettings s_;
  double a_;                     // the per-update weight T_sp / τ (at most 1)
  std::vector<double> mean_sq_;  // σ_b², m², bins + 1 (the last: standing)
};

}  // namespace cpwalk
