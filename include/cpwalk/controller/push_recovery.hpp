#pragma once
/// @file
/// @brief Push recovery's state (changes every cycle; docs/formulation.md, "Push recovery"): the
/// CP the last cycle predicted for this one, the measured CP's error against it, the trigger and
/// the end of the recovery, and the step-extension decision.

#include "cpwalk/controller/controller_model.hpp"
#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief What the step-extension decision reads of this cycle's plan (world frame).
struct StepExtensionQuery {
  Vec2 zmp{0, 0};              ///< m, this cycle's ZMP reference
  Vec2 cp_end{0, 0};           ///< m, the CP at the end of this cycle (the planned touch-down)
  Pose2 landing;               ///< the landing pose of the swing foot
  bool landing_left = true;    ///< the landing foot is the left one
  bool reach_binding = false;  ///< the swing foot's reach box held the landing back
};

/// @brief Push recovery (see the file comment).
class PushRecovery {
 public:
  /// @brief Compares the measured CP with the last prediction; a distance above
  /// `settings.push_recovery_trigger` (> 0) plus `allowance` (m, ≥ 0: the plant's normal
  /// deviation, ControllerInput::push_trigger_allowance) keeps recovery on until `time +
  /// settings.push_recovery_time`. Returns the distance, m (0 without a prediction).
  double measure(const Vec2& cp, double time, const WalkingControllerSettings& settings,
                 double allowance = 0.0);
  /// @brief Recovery is on at `time` (only while stepping).
  bool active(bool stepping, double time) const { return stepping && time <= until_; }
  /// @brief This cycle's measurement exceeded the trigger (the push may still be going on).
  bool fresh(const WalkingControllerSettings& settings) const {
    return error_norm_ > settings.push_recovery_trigger + allowance_;
  }
  /// @brief The CP this cycle's plan predicts for the next cycle (`valid` false: none).
  void predict(const Vec2& cp_next, bool valid) {
    prediction_ = cp_next;
    have_prediction_ = valid;
    have_ahead_ = false;
  }
  /// @brief The same, with what the prediction at any instant of this cycle needs (a cycle that
  /// ends early or late: variable periods, sub-cycle checks): the cycle's start `t0`, period `T`,
  /// CP `cp0` and ZMP `zmp`; cp_next is the CP at t0 + T.
  void predict(const Vec2& cp_next, bool valid, double t0, double T, const Vec2& cp0,
               const Vec2& zmp, double omega) {
    predict(cp_next, valid);
    ahead_ = Ahead{t0, T, cp0, zmp, omega};
    have_ahead_ = valid;
  }
  /// @brief The CP the last plan predicts at `time`: cp_next at t0 + T, else under the cycle's
  /// constant ZMP, ξ(t) = p + (ξ_0 − p) e^{ω(t − t0)} (eq. 1).
  Vec2 predicted_at(double time) const;
  /// @brief |cp − predicted_at(time)|, m (0 without a prediction); changes nothing.
  double error_at(const Vec2& cp, double time) const;
  /// @brief At the last cycle of a step in recovery: wait one more cycle? When this cycle detected
  /// the push, when the reach box held the landing back, or when the CP at touch-down is outside
  /// the landing foot's lateral capture range, provided that waiting (the CP one cycle later under
  /// this ZMP, eq. 1, plus this cycle's error again when fresh) takes it no farther outside.
  bool should_extend(const ControllerModel& model, const StepExtensionQuery& q) const;

  const Vec2& error() const { return error_; }       ///< m, measured − predicted CP
  double error_norm() const { return error_norm_; }  ///< m, |error()|
  double recovery_until() const { return until_; }   ///< s, end of the recovery

 private:
  struct Ahead {
    double t0, T;
    Vec2 cp0, zmp;
    double omega;
  };
  Vec2 prediction_{0, 0};  // the CP that the last cycle predicted for this one
  bool have_prediction_ = false;
  Ahead ahead_{0.0, 0.0, Vec2::Zero(), Vec2::Zero(), 0.0};  // for a prediction at any time
  bool have_ahead_ = false;
  double until_ = -kInf;  // s
  Vec2 error_{0, 0};      // measured CP minus the last cycle's prediction for it (m)
  double error_norm_ = 0.0;
  double allowance_ = 0.0;  // m, this cycle's allowance above the trigger
};

/// @brief How far the CP `xi` is outside the lateral capture range of a foot that has just
/// landed at `landing` (the left one when `left`), along its y axis; 0 inside. m.
double outside_capture_range(const LateralCaptureRange& range, const Pose2& landing, bool left,
                             const Vec2& xi);

}  // namespace cpwalk
