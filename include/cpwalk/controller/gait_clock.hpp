#pragma once
/// @file
/// @brief The walking controller's gait clock (state, changes every cycle): standing or stepping,
/// the support of the current step, the sample within it, the waits of a late touch-down and of
/// push recovery's step extension, and the step and cycle counters. Fixed step timing as in the
/// paper: the support switches after samples_per_step cycles (plus the waits).

#include <array>

#include "cpwalk/controller/controller_io.hpp"
#include "cpwalk/core/types.hpp"
#include "cpwalk/reference/horizon.hpp"

namespace cpwalk {

/// @brief The gait clock (see the file comment).
class GaitClock {
 public:
  /// @brief A standing robot; a step has `samples_per_step` cycles (n_s ≥ 1), its last `transfer`
  /// (d, 0 ≤ d < n_s) in double support after the swing foot's touch-down (docs/formulation.md,
  /// "Double support with a continuous ZMP transfer").
  explicit GaitClock(int samples_per_step, int transfer = 0)
      : ns_(samples_per_step), td_(samples_per_step - transfer) {}

  /// @brief Gait initiation: stepping, a double-support step first, then single support on the
  /// foot opposite to the first swing foot (the left one lifts first when `left_swings_first`).
  void start_stepping(bool left_swings_first);

  /// @brief Back to standing on both feet (contact lost): the step and cycle counters go on.
  void stop();

  /// @brief The swing foot's measured contact at the start of a cycle (single support only): true
  /// when it carries load within `early_window` s of the planned touch-down (landed early); a foot
  /// not in contact at the end of the step holds the switch (the last sample again), at most
  /// `late_max_cycles` times per step. Touch-down from measured contact: a foot that carries load
  /// within `switch_window` s (> 0) of the planned touch-down ends the step now (switch_due(),
  /// switched_on_contact(); the return value is then false). T: the control cycle, s.
  bool apply_contact(SwingContact contact, double T, double early_window, int late_max_cycles,
                     double switch_window = 0.0);

  /// @brief The current step has ended: the support switches this cycle.
  bool switch_due() const { return j_ >= ns_; }
  /// @brief The support after the next switch (the first stance after the double support).
  Support next_support() const { return ds() ? first_stance_ : other_foot(step0_); }
  /// @brief Switches the support: a new step at sample 0, the waits reset.
  void switch_support();

  /// @brief Push recovery's step extension: the last sample of the step again next cycle.
  void extend_step();
  /// @brief Step timing adaptation (docs/formulation.md, "Step timing"): the current step ends
  /// after `cycles` more cycles, this one included (1 ≤ cycles ≤ n_s): the horizon's layout is
  /// then that of phase n_s − cycles.
  void set_cycles_left(int cycles) { j_ = ns_ - cycles; }
  /// @brief Cycles to the end of the current step, this one included (n_s − j).
  int cycles_left() const { return ns_ - j_; }
  /// @brief The end of a cycle: the next sample of the step.
  void advance() {
    ++j_;
    ++elapsed_;
  }
  /// @brief The end of a control cycle (standing or stepping).
  void count_cycle() { ++cycle_; }

  /// @brief The horizon of this cycle: m steps of n_s samples from the current sample.
  HorizonLayout layout(int steps, double T) const {
    return HorizonLayout{ns_, steps, j_, T, ns_ - td_};
  }
  /// @brief The foot of each step of the horizon (step 0 the current one).
  std::array<Support, kMaxSteps> horizon_feet(int steps) const;

  GaitMode mode() const { return mode_; }                         ///< standing or stepping
  bool stepping() const { return mode_ == GaitMode::kStepping; }  ///< stepping
  Support support() const { return step0_; }                      ///< support of the current step
  bool ds() const { return step0_ == Support::kDouble; }          ///< double support now
  Support first_stance() const { return first_stance_; }  ///< stance after the double support
  int sample() const { return j_; }                       ///< j: cycles since the step started
  int samples_per_step() const { return ns_; }            ///< n_s
  double phase() const { return static_cast<double>(j_) / ns_; }  ///< j / n_s
  /// @brief This cycle is the last of a single-support part: the swing foot lands at its end.
  bool touchdown_at_cycle_end() const { return !ds() && j_ == td_ - 1; }
  /// @brief This cycle is in the ZMP transfer of a walking step (both feet on the ground).
  bool in_transfer() const { return stepping() && !ds() && j_ >= td_; }
  /// @brief d: cycles of a step in double support (0: the paper's instantaneous switch).
  int transfer() const { return ns_ - td_; }
  int late_wait() const { return late_wait_; }  ///< cycles waited for a late touch-down
  /// @brief The current step ended at a measured touch-down before its planned end (set by
  /// apply_contact, cleared by the next cycle's apply_contact).
  bool switched_on_contact() const { return contact_switch_; }
  int extend_wait() const { return extend_wait_; }  ///< cycles the step was extended
  /// @brief Cycles of the current step before this one (since lift-off, or the start of the
  /// double support), whatever the waits and the timing adaptation did.
  int elapsed() const { return elapsed_; }
  long step_id() const { return step_id_; }  ///< steps started since construction
  long cycle() const { return cycle_; }      ///< cycles since construction

 private:
  int ns_;
  int td_;  // the sample of a step at which the swing foot lands, n_s − d
  GaitMode mode_ = GaitMode::kStanding;
  Support step0_ = Support::kDouble;  // support of the current step
  Support first_stance_ = Support::kLeft;
  int j_ = 0;
  int late_wait_ = 0;            // cycles the end of the current step has waited (late touch-down)
  bool contact_switch_ = false;  // this cycle's switch is at a measured (early) touch-down
  int extend_wait_ = 0;          // cycles the end of the current step has waited (push recovery)
  int elapsed_ = 0;              // cycles of the current step before this one
  long step_id_ = 0, cycle_ = 0;
};

}  // namespace cpwalk
