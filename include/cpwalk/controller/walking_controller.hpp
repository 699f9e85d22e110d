#pragma once
/// @file
/// @brief The walking controller: one call per control cycle (Fig. 2 of the paper without the
/// compensator).
///
/// Given the estimated state and a velocity command it solves the orientation QP, substitutes
/// its footstep yaws into the translation QP, and returns the CoM/CP/ZMP references, the support
/// foot, the re-planned landing pose and the swing-foot trajectory.
///
/// Gait: the robot starts standing on both feet (a CP balance law keeps the ZMP in the hull of
/// the soles). When stepping is requested, one double-support step (T_sp, CoP free in the hull
/// of both soles) shifts the weight, then single-support steps of T_sp alternate. Support
/// switches at step boundaries (fixed step timing, as in the paper). With
/// `double_support_share` > 0 each step ends with a double support in which the ZMP moves
/// continuously to the landed foot (docs/formulation.md, eqs. D1–D7).
///
/// Structure (Pinocchio's Model/Data split): ControllerModel (controller_model.hpp) is what is
/// built once; the MPCs keep their per-phase factorizations; the state that changes every cycle is
/// in small parts: GaitClock (gait_clock.hpp), PushRecovery (push_recovery.hpp), DelayLine
/// (delay_line.hpp), FallbackPlan (fallback_plan.hpp), CommandLimiter (command_limiter.hpp) and the
/// plan's continuity from one cycle to the next (PlanContinuity below). The input and output
/// types are in controller_io.hpp.
///
/// Errors: the constructor throws ConfigError on bad settings; step() never throws and never
/// returns NaN: bad input or a failed QP gives a status and the last safe plan.

#include <array>

#include "cpwalk/controller/command_limiter.hpp"
#include "cpwalk/controller/controller_io.hpp"
#include "cpwalk/controller/controller_model.hpp"
#include "cpwalk/controller/delay_line.hpp"
#include "cpwalk/controller/fallback_plan.hpp"
#include "cpwalk/controller/gait_clock.hpp"
#include "cpwalk/controller/push_recovery.hpp"
#include "cpwalk/core/cycle_profile.hpp"
#include "cpwalk/gait/swing_foot.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk {

/// @brief Eq. (T5) of docs/formulation.md: the continuous touch-down's offset from the best grid
/// candidate r*, in cycles, from the costs J(r* − 1), J(r*), J(r* + 1) (kInf where not a
/// candidate): the vertex of the parabola through them, in [−½, ½]; towards a missing side only
/// 0 (the window's edge). 0 when the three are not finite or J(r*) is not the smallest.
double touchdown_offset(double J_minus, double J_best, double J_plus);

/// @brief The walking controller (see the file comment): construct once, call step() every T.
class WalkingController {
 public:
  /// @brief Validates settings and robot (throws ConfigError naming the field), allocates
  /// everything.
  WalkingController(const WalkingControllerSettings& settings, const RobotDescription& robot);

  /// @brief One control cycle. Allocates nothing, never throws.
  const ControllerOutput& step(const ControllerInput& in);

  /// @brief Stops stepping now (e.g. the robot was lifted: docs/stabilizer.md, "Contact loss"):
  /// the next cycles are standing ones (the CP balance law on both feet, from the state they are
  /// given) until an input requests `walk` again, which starts a new gait with its double-support
  /// step. The step and cycle counters and the velocity command's rate limiter go on. Nothing
  /// when standing. Allocates nothing, never throws.
  void stop_stepping();
  /// @brief The gait clock is stepping (the last cycle, or a stop_stepping() since).
  bool stepping() const { return clock_.stepping(); }

  /// @brief The plant runs a cycle for the period the output asks (ControllerOutput::cycle_period)
  /// and may end one early for a re-plan (replan_due()): the ideal robot (ClosedLoop sets it from
  /// Plant::supports_variable_period()). Off by default: every cycle lasts sampling_time, and
  /// continuous_touchdown and push_check_interval do nothing. Not for use inside a cycle.
  void set_variable_period(bool on) { variable_period_ = on; }
  /// @brief The plant honours variable periods (set_variable_period()).
  bool variable_period() const { return variable_period_; }
  /// @brief Sub-cycle re-planning (WalkingControllerSettings::push_check_interval; docs/
  /// formulation.md, "Sub-cycle re-planning"): true when `in`, measured inside the current cycle,
  /// departs from the last plan's CP prediction for its time by more than push_recovery_trigger,
  /// so that the cycle should end now and step() run at in.time. False when the feature is off,
  /// without variable periods, while standing or with a delay compensation. A cycle that ends
  /// early puts no foot down: the next step() is the rest of it (the gait clock does not count
  /// it twice; the cycle ends where it was to end), so every touch-down stays on the grid.
  /// Allocates nothing, never throws.
  bool replan_due(const ControllerInput& in) const;

  /// @brief Re-configure both QPs' solver settings (e.g. the iteration cap or time budget) between
  /// cycles. Throws ConfigError naming the bad field; not for use inside a cycle.
  void set_qp_settings(const qp::QpSettings& s);

  /// @brief The output of the last cycle.
  const ControllerOutput& output() const { return out_; }
  /// @brief The settings in use.
  const WalkingControllerSettings& settings() const { return model_.settings; }
  /// @brief The robot description in use.
  const RobotDescription& robot() const { return model_.robot; }
  /// @brief The orientation QP (its last problem and result).
  const OrientationMpc& orientation_mpc() const { return orientation_; }
  /// @brief The translation QP (its last problem and result).
  const TranslationMpc& translation_mpc() const { return translation_; }
  /// @brief True when the last cycle solved both QPs (so their last_problem() is this cycle's:
  /// with the step timing search, the last candidate it solved, which is the plan's only with
  /// set_search_resolves_best()).
  bool solved_qps_last_cycle() const { return solved_last_; }
  /// @brief The step timing search as before issue 15: no cost limit on its candidates' QPs, and
  /// the best candidate solved again instead of kept, so that the MPCs' last_problem() are the
  /// plan's (`cpwalk run --dump-qp`). The same timing and plan within rounding
  /// (`TimingSearch.KeepingTheBestCandidateEqualsSolvingItAgain`), slower after a push. Off by
  /// default. Not for use inside a cycle.
  void set_search_resolves_best(bool on) { resolve_best_ = on; }
  /// @brief Cycles in which the step timing search kept a candidate solved before its last one
  /// (its results copied, not solved again), since construction.
  long search_kept_cycles() const { return search_kept_; }
  /// @brief Time each stage of the following cycles (`cpwalk bench`'s breakdown); off by
  /// default. Not for use inside a cycle.
  void set_profiling(bool on) { profiling_ = on; }
  /// @brief The stage times of the last cycle, nullptr when profiling is off.
  const CycleProfile* profile() const { return profiling_ ? &profile_ : nullptr; }

 private:
  /// @brief What the next cycle's plan continues from.
  struct PlanContinuity {
    Pose2 landing;              // the last planned landing pose (for the landing freeze)
    bool have_landing = false;  // `landing` is of the current step
    SwingFootTrajectory swing;  // the swing foot's trajectory of the current step
    Vec2 last_zmp{0, 0};        // the last ZMP reference (the ZMP variation, eq. 23)
    bool have_last_zmp = false;
    double yaw_acc = 0.0;  // rad/s², the orientation QP's trunk yaw acceleration
    // The swing foot's reach anchor (sub-cycle re-planning, eq. T9): the swing reference's world
    // position at `anchor_time`, the start of the last cycle on the grid; held for the rest of
    // the step once a push is detected in it.
    Vec2 anchor{0, 0};
    double anchor_time = 0.0;
    bool have_anchor = false, anchor_held = false;
  };
  struct SteppingCycle;  // what the steps of a stepping cycle share (walking_controller.cpp)

  bool input_valid(const ControllerInput& in) const;
  void begin_profile(std::chrono::steady_clock::time_point t0);
  /** @brief Whether the input's yaws are in another 2π branch than the plan (a plant that wraps
   *  its angles to (−π, π]): the trunk yaw more than π from the last plan's, or a foot's more
   *  than π from the trunk's. */
  bool needs_unwrap(const ControllerInput& in) const;
  /** @brief The yaw that the input's yaws are brought within π of (needs_unwrap, unwrap_yaws):
   *  the last plan's trunk yaw, or the input's own before the first plan. */
  double unwrap_reference(const ControllerInput& in) const;
  /** @brief The input with its yaws brought within π of the plan's trunk yaw (the feet within π
   *  of the trunk): the orientation QP's relative bounds never see a 2π jump. */
  ControllerInput unwrap_yaws(const ControllerInput& in) const;
  /** @brief The input with its CoM state predicted `measurement_delay_cycles` forward. */
  ControllerInput compensate_delay(const ControllerInput& in) const;
  /** @brief One cycle on a validated input: command saturation, gait initiation, the MPCs. */
  void step_valid(const ControllerInput& in);
  void standing_cycle(const ControllerInput& in);
  void stepping_cycle(const ControllerInput& in);
  // The steps of a stepping cycle, in this order.
  void switch_support(const ControllerInput& in);
  bool set_up_stance(const ControllerInput& in, SteppingCycle& c) const;
  void constrain_step1(const ControllerInput& in, SteppingCycle& c) const;
  void plan(const ControllerInput& in, SteppingCycle& c, const OrientationMpcResult*& orr,
            const TranslationMpcResult*& tr);
  // Step timing adaptation (docs/formulation.md, "Step timing").
  bool timing_search_applies(const SteppingCycle& c) const;
  double timing_cost(const ControllerInput& in, SteppingCycle& c, int cycles, double limit,
                     const OrientationMpcResult*& orr, const TranslationMpcResult*& tr);
  void search_timing(const ControllerInput& in, SteppingCycle& c, const OrientationMpcResult*& orr,
                     const TranslationMpcResult*& tr);
  struct TimingSearch;  // the state of one search_timing (walking_controller.cpp)
  double probe(const ControllerInput& in, SteppingCycle& c, TimingSearch& t, int r, int from,
               int save, double limit);
  void search_neighbours(const ControllerInput& in, SteppingCycle& c, TimingSearch& t);
  void search_strides(const ControllerInput& in, SteppingCycle& c, TimingSearch& t);
  void finish_search(const ControllerInput& in, SteppingCycle& c, TimingSearch& t);
  /** A candidate of the timing search kept, so that the best is not solved again: its results
   *  and what its plan changed in the SteppingCycle (the layout and the two MPCs' inputs; the
   *  stance, feet and region are the same for every candidate). */
  struct SearchCandidate {
    bool solved = false;  // both QPs optimal: the results below are this candidate's
    OrientationMpcResult orientation;
    TranslationMpcResult translation;
    qp::QpStatus orientation_status = qp::QpStatus::kInvalidInput;
    qp::QpStatus translation_status = qp::QpStatus::kInvalidInput;
    int orientation_iterations = 0, translation_iterations = 0, active_constraints = 0;
    HorizonLayout layout;
    OrientationMpcInput oin;
    TranslationMpcInput tin;
  };
  void keep_candidate(const OrientationMpcResult* orr, const TranslationMpcResult* tr,
                      const SteppingCycle& c, SearchCandidate& k) const;
  void restore_candidate(const SearchCandidate& k, SteppingCycle& c,
                         const OrientationMpcResult*& orr, const TranslationMpcResult*& tr);
  void timing_window(const ControllerInput& in, int& lo, int& hi) const;
  bool refines_touchdown() const;
  bool sub_cycle_replanning() const;
  void update_reach_anchor(const ControllerInput& in, const SteppingCycle& c);
  void resume_cut_cycle(const ControllerInput& in);
  int set_touchdown(const ControllerInput& in, int best, double offset);
  const OrientationMpcResult* solve_orientation(const ControllerInput& in, SteppingCycle& c);
  const TranslationMpcResult* solve_translation(const ControllerInput& in,
                                                const OrientationMpcResult& orr, SteppingCycle& c);
  void write_references(const TranslationMpcResult& tr, const OrientationMpcResult& orr,
                        const SteppingCycle& c);
  bool decide_extension(const TranslationMpcResult& tr, const SteppingCycle& c) const;
  void finish_stepping_cycle(const ControllerInput& in, const TranslationMpcResult& tr,
                             const SteppingCycle& c);
  /** @brief A stepping cycle that cannot plan: the fallback ladder, and the clock goes on. */
  void fail_stepping_cycle(const ControllerInput& in, CycleStatus why);
  void fallback(const ControllerInput& in, CycleStatus why);
  Polygon2 support_polygon(const ControllerInput& in) const;

  // --- the model: built once ---
  ControllerModel model_;
  OrientationMpc orientation_;  // with its factorizations and workspace
  TranslationMpc translation_;  // with its per-phase factorizations and workspace
  // The step timing search's warm starts (search_timing): the previous cycle's, r0 − 1's,
  // r0 + 1's, the best stride's, the last stride's and r0's; and those candidates' results.
  static constexpr int kSearchSlots = 6;
  std::array<TranslationMpc::WarmStart, kSearchSlots> search_memory_;
  std::array<SearchCandidate, kSearchSlots> search_keep_;
  // --- the state: changes every cycle ---
  GaitClock clock_;
  PushRecovery recovery_;
  DelayLine delay_;
  FallbackPlan plan_;
  CommandLimiter limiter_;
  PlanContinuity continuity_;
  ControllerOutput out_;
  bool solved_last_ = false;
  bool yaw_known_ = false;        // out_.yaw_ref is a plan's (needs_unwrap's reference)
  bool resolve_best_ = false;     // set_search_resolves_best
  long search_kept_ = 0;          // search_kept_cycles
  bool variable_period_ = false;  // set_variable_period()
  double step_start_time_ = 0.0;  // s, the current step's start (its lift-off)
  Vec2 cycle_cp_{0, 0};           // this cycle's measured CP (after the delay compensation)
  double cycle_end_ = 0.0;        // s, when the last cycle ends if it is not cut short
  std::chrono::steady_clock::time_point stage_mark_{};  // the orientation stage's end
  // --- the per-stage breakdown (set_profiling); prof_ is &profile_ during a profiled cycle ---
  bool profiling_ = false;
  CycleProfile profile_;
  CycleProfile* prof_ = nullptr;
};

}  // namespace cpwalk
