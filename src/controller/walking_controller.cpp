#include "cpwalk/controller/walking_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {
using Clock = std::chrono::steady_clock;
double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}
bool finite2(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }
bool finite_pose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}
double mean_yaw(double a, double b) { return a + 0.5 * wrap_angle(b - a); }
// What a kept timing-search candidate holds besides its results: the cycle's solve statistics
// (fields of ControllerOutput) and the inputs candidates differ by (of SteppingCycle). One list
// for both directions (keep_candidate, restore_candidate).
template <class From, class To>
void copy_solve_stats(const From& f, To& t) {
  t.orientation_status = f.orientation_status;
  t.translation_status = f.translation_status;
  t.orientation_iterations = f.orientation_iterations;
  t.translation_iterations = f.translation_iterations;
  t.active_constraints = f.active_constraints;
}
template <class From, class To>
void copy_candidate_inputs(const From& f, To& t) {
  t.layout = f.layout;
  t.oin = f.oin;
  t.tin = f.tin;
}
}  // namespace

double touchdown_offset(double J_minus, double J_best, double J_plus) {
  // The parabola through (−1, J−), (0, J*), (1, J+): its vertex (J− − J+) / (2 (J− − 2J* + J+)).
  if (!std::isfinite(J_minus) || !std::isfinite(J_best) || !std::isfinite(J_plus)) return 0.0;
  if (J_best > J_minus || J_best > J_plus) return 0.0;
  const double curv = J_minus - 2.0 * J_best + J_plus;
  if (!(curv > 0.0)) return 0.0;
  return std::clamp((J_minus - J_plus) / (2.0 * curv), -0.5, 0.5);
}

std::string_view to_string(CycleStatus s) {
  switch (s) {
    case CycleStatus::kOk:
      return "ok";
    case CycleStatus::kFallbackPreviousPlan:
      return "fallback_previous_plan";
    case CycleStatus::kFallbackCapture:
      return "fallback_capture";
    case CycleStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

WalkingController::WalkingController(const WalkingControllerSettings& settings,
                                     const RobotDescription& robot)
    : model_(settings, robot),
      orientation_(model_.settings),
      translation_(model_.settings, model_.robot),
      clock_(model_.samples_per_step, model_.settings.transfer_samples()),
      plan_(model_.settings.horizon_samples()) {
  for (TranslationMpc::WarmStart& w : search_memory_) w = translation_.make_warm_start();
  for (SearchCandidate& k : search_keep_) {  // allocated once, at their sizes
    k.orientation = orientation_.result();
    k.translation = translation_.result();
  }
}

void WalkingController::set_qp_settings(const qp::QpSettings& q) {
  qp::validate_settings(q);
  orientation_.set_qp_settings(q);
  translation_.set_qp_settings(q);
  model_.settings.qp = q;
}

void WalkingController::stop_stepping() {
  if (!clock_.stepping()) return;
  clock_.stop();
  recovery_ = PushRecovery{};  // no step extension, no trigger from the stepping plan
  plan_.clear();               // no fallback to a stepping plan
  continuity_.have_landing = false;
  continuity_.have_anchor = continuity_.anchor_held = false;
}

// Times beyond this (s, about 30 years) are not a robot's clock: the swing-foot polynomials would
// overflow (found by fuzzing, docs/robustness.md F8).
constexpr double kMaxTime = 1e9;

bool WalkingController::input_valid(const ControllerInput& in) const {
  if (!std::isfinite(in.time) || std::abs(in.time) > kMaxTime || !std::isfinite(in.com.x()) ||
      !std::isfinite(in.com.y()) || !finite2(in.com_velocity) || !std::isfinite(in.yaw) ||
      !std::isfinite(in.yaw_rate) || !finite_pose(in.left_foot) || !finite_pose(in.right_foot) ||
      !std::isfinite(in.command.vx) || !std::isfinite(in.command.vy) ||
      !std::isfinite(in.command.wz))
    return false;
  const int contact = static_cast<int>(in.swing_contact);
  if (contact < 0 || contact > static_cast<int>(SwingContact::kLoaded)) return false;
  // Feet farther apart than any step allows, or the CoM absurdly far: not a state to plan from.
  const StepBounds& sb = model_.settings.step_bounds;
  const double reach = 2.0 * (sb.max_width + sb.max_forward) + 1.0;
  if ((in.left_foot.position() - in.right_foot.position()).norm() > reach) return false;
  const Vec2 mid = 0.5 * (in.left_foot.position() + in.right_foot.position());
  if ((Vec2(in.com.x(), in.com.y()) - mid).norm() > reach) return false;
  // So is a capture point that far (a CoM velocity of metres per second): the QP's data would
  // span hundreds of orders of magnitude and its constraints lose all precision (found by the
  // mutated scenarios: a velocity noise of 1e179 m/s gave a ZMP reference of 1e161 m).
  const Vec2 cp = Vec2(in.com.x(), in.com.y()) + in.com_velocity / model_.omega;
  if (!((cp - mid).norm() <= reach)) return false;
  return true;
}

Polygon2 WalkingController::support_polygon(const ControllerInput& in) const {
  const Polygon2 lp = place_polygon(model_.robot.sole_polygon, in.left_foot);
  const Polygon2 rp = place_polygon(model_.robot.sole_polygon, in.right_foot);
  if (!clock_.stepping() || clock_.ds() || clock_.in_transfer()) return hull_of(lp, rp);
  return clock_.support() == Support::kLeft ? lp : rp;
}

const ControllerOutput& WalkingController::step(const ControllerInput& in) {
  const auto t0 = Clock::now();
  begin_profile(t0);
  solved_last_ = false;
  out_.contact_switch = false;
  out_.cycle_period = model_.settings.sampling_time;
  if (variable_period_ && in.time < cycle_end_ - 1e-9) resume_cut_cycle(in);
  out_.orientation_us = out_.translation_us = 0.0;
  if (!input_valid(in)) {
    fallback(in, CycleStatus::kInvalidInput);
    if (clock_.stepping()) clock_.advance();  // time passes: the gait clock advances
    out_.cp_error = 0.0;
    out_.push_recovery = false;
  } else {
    ControllerInput unwrapped;  // on the stack: no copy unless the yaws need it
    const ControllerInput& x = needs_unwrap(in) ? (unwrapped = unwrap_yaws(in)) : in;
    if (model_.settings.measurement_delay_cycles > 0)
      step_valid(compensate_delay(x));
    else
      step_valid(x);  // no copy of the input when there is nothing to compensate
    yaw_known_ = true;
  }
  // The CP this cycle's plan predicts for the next one (push recovery).
  lap(prof_, CycleStage::kRest);
  const bool predicted = out_.status != CycleStatus::kInvalidInput;
  if (variable_period_)  // a prediction for any instant of the cycle (a cycle cut short)
    recovery_.predict(out_.cp_ref, predicted, in.time, model_.settings.sampling_time, cycle_cp_,
                      out_.zmp_ref, model_.omega);
  else
    recovery_.predict(out_.cp_ref, predicted);
  lap(prof_, CycleStage::kPushRecovery);
  // The ZMP reference of this cycle, for the delay compensation of the next ones.
  delay_.push(out_.zmp_ref);
  out_.mode = clock_.mode();
  cycle_end_ = in.time + out_.cycle_period;
  clock_.count_cycle();
  lap(prof_, CycleStage::kRest);
  out_.total_us = us_since(t0);
  return out_;
}

void WalkingController::begin_profile(std::chrono::steady_clock::time_point t0) {
  // Set every cycle (not once): a copied controller never laps into another's profile.
  prof_ = profiling_ ? &profile_ : nullptr;
  orientation_.set_profile(prof_);
  translation_.set_profile(prof_);
  if (prof_) prof_->begin(t0);
}

double WalkingController::unwrap_reference(const ControllerInput& in) const {
  return yaw_known_ ? out_.yaw_ref : in.yaw;  // the last plan's trunk yaw, or the input's own
}

bool WalkingController::needs_unwrap(const ControllerInput& in) const {
  const double ref = unwrap_reference(in);
  return std::abs(in.yaw - ref) > std::numbers::pi ||
         std::abs(in.left_foot.yaw - in.yaw) > std::numbers::pi ||
         std::abs(in.right_foot.yaw - in.yaw) > std::numbers::pi;
}

ControllerInput WalkingController::unwrap_yaws(const ControllerInput& in) const {
  ControllerInput x = in;
  const double ref = unwrap_reference(in);
  x.yaw = ref + wrap_angle(in.yaw - ref);
  x.left_foot.yaw = x.yaw + wrap_angle(in.left_foot.yaw - x.yaw);
  x.right_foot.yaw = x.yaw + wrap_angle(in.right_foot.yaw - x.yaw);
  return x;
}

ControllerInput WalkingController::compensate_delay(const ControllerInput& in) const {
  // The measurement describes the state d cycles ago; the ZMP references of the d cycles since
  // then drove it (eq. 3, per axis): x ← A x + B p, oldest first.
  ControllerInput x = in;
  const double omega = model_.omega;
  Vec2 c(in.com.x(), in.com.y()), xi = c + in.com_velocity / omega;
  const int d = delay_.predict(model_.lipm, model_.settings.measurement_delay_cycles, c, xi);
  x.com.x() = c.x();
  x.com.y() = c.y();
  x.com_velocity = omega * (xi - c);
  x.yaw = in.yaw + d * model_.settings.sampling_time * in.yaw_rate;
  return x;
}

void WalkingController::step_valid(const ControllerInput& in) {
  const WalkingControllerSettings& s = model_.settings;
  // Push recovery: the measured CP against the one the last cycle's plan predicted for now.
  const Vec2 cp = Vec2(in.com.x(), in.com.y()) + in.com_velocity / model_.omega;
  cycle_cp_ = cp;
  lap(prof_, CycleStage::kRest);
  out_.cp_error = recovery_.measure(cp, in.time, s, in.push_trigger_allowance);
  out_.push_recovery = recovery_.active(clock_.stepping(), in.time);
  lap(prof_, CycleStage::kPushRecovery);
  out_.command = limiter_.limit(in.command, command_limits_with_margin(s, in.command_limit_margin),
                                s.sampling_time, out_.command_saturated);
  if (!clock_.stepping() && in.walk) {
    // Gait initiation: a double-support step; the first swing foot is the one on the side of
    // the commanded lateral motion (or turn).
    const bool go_left = out_.command.vy > 0.0 || (out_.command.vy == 0.0 && out_.command.wz > 0.0);
    clock_.start_stepping(go_left);
    step_start_time_ = in.time;
    continuity_.have_landing = false;
  }
  if (!clock_.stepping())
    standing_cycle(in);
  else
    stepping_cycle(in);
}

void WalkingController::standing_cycle(const ControllerInput& in) {
  const Polygon2 hull = support_polygon(in);
  const double omega = model_.omega;
  const Vec2 c(in.com.x(), in.com.y());
  const Vec2 xi = c + in.com_velocity / omega;
  const Vec2 xi_d = 0.5 * (in.left_foot.position() + in.right_foot.position());
  // CP balance law: p = ξ + k (ξ − ξ_d), kept inside the hull of the soles.
  Vec2 p = xi + model_.settings.standing_cp_gain * (xi - xi_d);
  p = closest_point(hull, p);
  const LipmPlanarState x1 = lipm_step(model_.lipm, c, xi, p);
  out_.com_ref = Vec3(x1.com.x(), x1.com.y(), model_.robot.com_height);
  out_.cp_ref = x1.cp;
  out_.com_velocity_ref = omega * (out_.cp_ref - out_.com_ref.head<2>());
  out_.zmp_ref = p;
  out_.yaw_ref = in.yaw;
  out_.yaw_rate_ref = 0.0;
  out_.support = Support::kDouble;
  out_.status = CycleStatus::kOk;
  out_.phase = 0.0;
  out_.touchdown_at_cycle_end = false;
  out_.stance_foot = Pose2{xi_d.x(), xi_d.y(), mean_yaw(in.left_foot.yaw, in.right_foot.yaw)};
  out_.landing = out_.stance_foot;
  out_.swing = SwingFootState{};
  continuity_.last_zmp = p;
  continuity_.have_last_zmp = true;
  plan_.clear();
}

// What the steps of a stepping cycle share (on the stack: nothing is allocated).
struct WalkingController::SteppingCycle {
  bool landed_early = false;              // the swing foot has landed early (measured contact)
  bool ds = false;                        // a double-support step
  HorizonLayout layout;                   // this cycle's horizon
  double reach_cut = 0.0;                 // s, the cycle is this much shorter than T (eq. T6)
  std::array<Support, kMaxSteps> feet{};  // the foot of each step of the horizon
  Pose2 stance;                           // footstep 0 (in double support: the mid pose)
  SupportRegion region0;                  // its ZMP region, world-oriented, relative to f0
  OrientationMpcInput oin;
  TranslationMpcInput tin;
};

void WalkingController::stepping_cycle(const ControllerInput& in) {
  const WalkingControllerSettings& s = model_.settings;
  SteppingCycle c;
  c.landed_early = clock_.apply_contact(in.swing_contact, s.sampling_time, s.early_touchdown_window,
                                        s.late_touchdown_max_cycles, s.contact_switch_window);
  out_.early_touchdown = c.landed_early;
  out_.contact_switch = clock_.switched_on_contact();
  if (clock_.switch_due()) switch_support(in);  // starts the swing trajectory: kSwing
  lap(prof_, CycleStage::kSwing);
  if (!set_up_stance(in, c)) return fail_stepping_cycle(in, CycleStatus::kInvalidInput);
  // The rest of a cut cycle (resume_cut_cycle) is shorter than T: every candidate's reach box is
  // over the time really left to its touch-down (eq. T8).
  c.reach_cut = s.sampling_time - out_.cycle_period;
  update_reach_anchor(in, c);
  lap(prof_, CycleStage::kRest);
  const OrientationMpcResult* orr = nullptr;
  const TranslationMpcResult* tr = nullptr;
  if (timing_search_applies(c))
    search_timing(in, c, orr, tr);
  else
    plan(in, c, orr, tr);
  if (!orr || !tr) return fail_stepping_cycle(in, CycleStatus::kFallbackPreviousPlan);
  solved_last_ = true;
  write_references(*tr, *orr, c);
  lap(prof_, CycleStage::kRest);
  finish_stepping_cycle(in, *tr, c);
}

void WalkingController::plan(const ControllerInput& in, SteppingCycle& c,
                             const OrientationMpcResult*& orr, const TranslationMpcResult*& tr) {
  // Both QPs over the horizon layout c.layout (paper §II-E: the orientation QP first).
  c.tin.step1_fixed = c.oin.step1_fixed = false;
  c.tin.step1_lo = Vec2(-kInf, -kInf);
  c.tin.step1_hi = Vec2(kInf, kInf);
  constrain_step1(in, c);  // the reach box of the swing foot
  lap(prof_, CycleStage::kSwing);
  tr = nullptr;
  orr = solve_orientation(in, c);
  if (orr) tr = solve_translation(in, *orr, c);
}

bool WalkingController::timing_search_applies(const SteppingCycle& c) const {
  // Step timing adaptation (docs/formulation.md, "Step timing"): in single support, while the
  // landing is still a decision (not landed, not frozen) and no late contact is awaited.
  const WalkingControllerSettings& s = model_.settings;
  if (!s.step_timing_adaptation || c.ds || c.landed_early || clock_.late_wait() > 0 ||
      clock_.in_transfer())
    return false;
  const double time_left = (clock_.cycles_left() - clock_.transfer()) * s.sampling_time;
  const bool frozen =
      continuity_.have_landing && !out_.push_recovery && time_left <= s.landing_freeze_time + 1e-9;
  if (frozen) return false;
  // Where it can matter: in push recovery (a CP error above push_recovery_trigger within
  // push_recovery_time), or with the timing off nominal (so that it comes back). Otherwise the
  // nominal timing is kept, as the full search keeps it without a push (measured,
  // docs/formulation.md); without push detection (trigger 0) the search runs every cycle. With
  // timing_search_active_constraints n > 0 also after a saturated plan (more than n active
  // constraints in the last cycle's translation QP): a deviation below the trigger that keeps
  // the ZMP on the sole's edge (docs/stabilizer.md, "The guided walk's sideways pull").
  const bool nominal = clock_.cycles_left() == model_.samples_per_step - clock_.elapsed();
  const int n_sat = s.timing_search_active_constraints;
  const bool saturated = n_sat > 0 && out_.active_constraints > n_sat;
  return out_.push_recovery || !nominal || s.push_recovery_trigger <= 0.0 || saturated;
}

double WalkingController::timing_cost(const ControllerInput& in, SteppingCycle& c, int cycles,
                                      double limit, const OrientationMpcResult*& orr,
                                      const TranslationMpcResult*& tr) {
  // One candidate: the current step ends after `cycles` cycles (the horizon of phase n_s −
  // cycles); its cost is the translation QP's optimum plus the weight on the step's duration.
  // Above `limit` its QP stops as soon as that is known (TranslationMpcInput::cost_limit): +inf.
  const WalkingControllerSettings& s = model_.settings;
  c.layout = HorizonLayout{model_.samples_per_step, model_.steps, model_.samples_per_step - cycles,
                           s.sampling_time, clock_.transfer()};
  // With variable periods the step's elapsed time need not be whole cycles.
  const double elapsed = variable_period_
                             ? in.time + out_.cycle_period - s.sampling_time - step_start_time_
                             : clock_.elapsed() * s.sampling_time;
  const double dT = elapsed + cycles * s.sampling_time - s.step_duration;
  const double timing = s.step_timing_weight * dT * dT;
  c.tin.cost_limit = resolve_best_ ? kInf : limit - timing;
  plan(in, c, orr, tr);
  if (!orr || !tr) return kInf;
  return tr->cost + timing;
}

void WalkingController::timing_window(const ControllerInput& in, int& lo, int& hi) const {
  // (T2): T_min ≤ elapsed + r T ≤ T_max, d + 1 ≤ r ≤ n_s (the transfer's d cycles follow the
  // touch-down). With variable periods the step's elapsed time need not be whole cycles.
  const int ns = model_.samples_per_step, d = clock_.transfer(), e = clock_.elapsed();
  int lo_c = model_.step_cycles.min - e, hi_c = model_.step_cycles.max - e;
  if (variable_period_) {  // from the cycle's start on the grid (resume_cut_cycle)
    const double T = model_.settings.sampling_time;
    const double el = (in.time + out_.cycle_period - T - step_start_time_) / T;
    lo_c = static_cast<int>(std::ceil(model_.step_cycles.min - el - 1e-6));
    hi_c = static_cast<int>(std::floor(model_.step_cycles.max - el + 1e-6));
  }
  hi = std::clamp(hi_c, d + 1, ns);
  lo = std::clamp(lo_c, d + 1, hi);
}

namespace {
// The candidates a timing search evaluated and their costs (eq. T5 reads the best's neighbours).
struct TimingProbes {
  std::array<int, 24> r{};
  std::array<double, 24> J{};
  int n = 0;
  void add(int rr, double JJ) {
    if (n < static_cast<int>(r.size())) {
      r[n] = rr;
      J[n++] = JJ;
    }
  }
  double at(int rr) const {
    for (int i = 0; i < n; ++i)
      if (r[i] == rr) return J[i];
    return kInf;
  }
};
}  // namespace

// The state of one timing search: the window, the candidates probed, the best so far.
struct WalkingController::TimingSearch {
  // Slots of search_memory_ and search_keep_.
  enum Slot { kPrevious = 0, kMinus = 1, kPlus = 2, kBest = 3, kStride = 4, kCentre = 5 };
  int lo = 0, hi = 0, r0 = 0;
  int last = 0;  // the last candidate solved: its results are the MPCs' current ones
  int best = 0, best_slot = kCentre, dir = 0;
  double best_cost = kInf;
  TimingProbes probes;
  const OrientationMpcResult* orr = nullptr;
  const TranslationMpcResult* tr = nullptr;
};

void WalkingController::search_timing(const ControllerInput& in, SteppingCycle& c,
                                      const OrientationMpcResult*& orr,
                                      const TranslationMpcResult*& tr) {
  // The cycles left in the current step, r ∈ [lo, hi] (timing_window): from the last decision
  // r0, probe r0 − 1 and r0 + 1, then go on in the direction that lowers the cost with doubling
  // strides while it does (docs/formulation.md, "Step timing"). Each candidate solves both QPs;
  // the best one is kept, refined off the grid by eq. (T5) with continuous_touchdown. The
  // translation QP's warm start: r0 and r0 ± 1 from the previous cycle's solution (the same
  // touch-down as r0), each stride from the previous probe's. r0 is solved first: every later
  // candidate only has to beat the best so far, and its QP stops once its optimum is known to be
  // above it (exact: it would have lost). The best candidate's results are kept (search_keep_),
  // not solved again, unless the touch-down moves off the grid.
  TimingSearch t;
  timing_window(in, t.lo, t.hi);
  t.r0 = t.last = std::clamp(clock_.cycles_left(), t.lo, t.hi);
  search_neighbours(in, c, t);
  search_strides(in, c, t);
  finish_search(in, c, t);
  orr = t.orr;
  tr = t.tr;
}

double WalkingController::probe(const ControllerInput& in, SteppingCycle& c, TimingSearch& t, int r,
                                int from, int save, double limit) {
  // Candidate r from the warm start of slot `from`; kept in slot `save` unless it is −1.
  translation_.restore_warm_start(search_memory_[from]);
  t.last = r;
  const double J = timing_cost(in, c, r, limit, t.orr, t.tr);
  if (save >= 0) {
    translation_.save_warm_start(search_memory_[save]);
    keep_candidate(t.orr, t.tr, c, search_keep_[save]);
  }
  t.probes.add(r, J);
  return J;
}

void WalkingController::search_neighbours(const ControllerInput& in, SteppingCycle& c,
                                          TimingSearch& t) {
  // r0 (the previous decision), then r0 − 1 and r0 + 1 against the best so far.
  using S = TimingSearch;
  const int r0 = t.r0;
  translation_.save_warm_start(search_memory_[S::kPrevious]);
  t.best_cost = probe(in, c, t, r0, S::kPrevious, S::kCentre, kInf);
  const double Jm =
      r0 > t.lo ? probe(in, c, t, r0 - 1, S::kPrevious, S::kMinus, t.best_cost) : kInf;
  const double Jp =
      r0 < t.hi ? probe(in, c, t, r0 + 1, S::kPrevious, S::kPlus, std::min(t.best_cost, Jm)) : kInf;
  t.best = r0;
  t.best_slot = S::kCentre;
  t.dir = Jm < t.best_cost && Jm <= Jp ? -1 : (Jp < t.best_cost ? 1 : 0);
  if (t.dir == 0) return;
  t.best = r0 + t.dir;
  t.best_cost = std::min(Jm, Jp);
  t.best_slot = t.dir < 0 ? S::kMinus : S::kPlus;
}

void WalkingController::search_strides(const ControllerInput& in, SteppingCycle& c,
                                       TimingSearch& t) {
  // Doubling strides in the direction that lowered the cost, while it does.
  using S = TimingSearch;
  if (t.dir == 0) return;
  const int dir = t.dir, r0 = t.r0;
  int from = t.best_slot;
  for (int stride = 2; dir < 0 ? r0 - stride / 2 > t.lo : r0 + stride / 2 < t.hi; stride *= 2) {
    const int r = std::clamp(r0 + dir * stride, t.lo, t.hi);
    const double J = probe(in, c, t, r, from, S::kStride, t.best_cost);
    if (!(J < t.best_cost)) break;
    std::swap(search_memory_[S::kBest], search_memory_[S::kStride]);  // no copy
    std::swap(search_keep_[S::kBest], search_keep_[S::kStride]);  // Eigen's swap: no copy either
    t.best_cost = J;
    t.best = r;
    t.best_slot = from = S::kBest;
  }
}

void WalkingController::finish_search(const ControllerInput& in, SteppingCycle& c,
                                      TimingSearch& t) {
  // The touch-down (on the grid, or refined off it by eq. T5), and the kept plan.
  const bool refine = refines_touchdown();
  if (refine)  // both neighbours of the best, for eq. (T5), each to its optimum
    for (const int r : {t.best - 1, t.best + 1})
      if (r >= t.lo && r <= t.hi && !std::isfinite(t.probes.at(r)))
        probe(in, c, t, r, t.best_slot, -1, kInf);
  const double offset = refine ? touchdown_offset(t.probes.at(t.best - 1), t.probes.at(t.best),
                                                  t.probes.at(t.best + 1))
                               : 0.0;
  const int r = set_touchdown(in, t.best, offset);
  const double reach_cut = model_.settings.sampling_time - out_.cycle_period;
  // The kept plan is the best's: its results and its warm start as its own solve left them. Off
  // the grid (a shortened cycle), the layout of r with the swing foot's reach over the time that
  // is really left, solved again (the rest of a cut cycle: every candidate had it already).
  if (reach_cut != c.reach_cut) {
    c.reach_cut = reach_cut;
    probe(in, c, t, r, t.best_slot, -1, kInf);
  } else if (t.last != t.best && resolve_best_) {
    probe(in, c, t, t.best, t.best_slot, -1, kInf);  // the search before issue 15: solved again
  } else if (t.last != t.best) {
    translation_.restore_warm_start(search_memory_[t.best_slot]);
    ++search_kept_;
    restore_candidate(search_keep_[t.best_slot], c, t.orr, t.tr);
  }
}

bool WalkingController::refines_touchdown() const {
  const WalkingControllerSettings& s = model_.settings;
  return variable_period_ && s.continuous_touchdown && s.measurement_delay_cycles == 0;
}

// Offsets (cycles) below this keep the touch-down on the grid; no cycle is shorter than this (s).
constexpr double kMinTouchdownShift = 0.05;
constexpr double kMinCyclePeriod = 1e-3;

int WalkingController::set_touchdown(const ControllerInput& in, int best, double offset) {
  // The current step ends after `best` cycles, or at the continuous instant `offset` cycles off
  // it (eq. T5) within [T_min, T_max] of its start: then this cycle is shortened so that the
  // touch-down is at the end of a later cycle (eq. T6; docs/formulation.md).
  const WalkingControllerSettings& s = model_.settings;
  const double T = s.sampling_time;
  const int d = clock_.transfer();
  int r = best;
  // The grid's touch-down: `best` cycles of T from the cycle's start on the grid (the rest of a
  // cycle cut short ends on it: resume_cut_cycle).
  const double start = out_.cycle_period == T ? in.time : in.time + out_.cycle_period - T;
  double t_end = start + (best - d) * T;  // the swing foot's touch-down
  if (std::abs(offset) >= kMinTouchdownShift) {
    const double t_min = step_start_time_ + std::max(T, std::min(s.step_time_min, s.step_duration));
    const double t_max = step_start_time_ + s.step_duration + s.step_extension_max;
    const double ahead = std::clamp(start + (best + offset) * T, t_min, t_max) - in.time;
    const int rr = static_cast<int>(std::ceil(ahead / T - 1e-9));
    const double period = ahead - (rr - 1) * T;
    if (rr >= d + 1 && rr <= model_.samples_per_step && period >= kMinCyclePeriod &&
        period < T - kMinCyclePeriod) {
      r = rr;
      out_.cycle_period = period;
      t_end = in.time + ahead - d * T;
    }
  }
  clock_.set_cycles_left(r);
  continuity_.swing.retime(in.time, t_end);
  return r;
}

void WalkingController::resume_cut_cycle(const ControllerInput& in) {
  // The last cycle ended early (a sub-cycle re-plan, replan_due): this one is the rest of it, so
  // the gait clock does not count it again (no foot has landed if it was to end with a
  // touch-down) and the cycle grid, hence every touch-down, stays where it was (eq. T7).
  if (clock_.stepping() && clock_.cycles_left() < model_.samples_per_step)
    clock_.set_cycles_left(clock_.cycles_left() + 1);
  out_.cycle_period = cycle_end_ - in.time;
}

bool WalkingController::sub_cycle_replanning() const {
  const WalkingControllerSettings& s = model_.settings;
  return variable_period_ && s.push_check_interval > 0.0 && s.step_timing_adaptation &&
         s.push_recovery_trigger > 0.0 && s.measurement_delay_cycles == 0;
}

void WalkingController::update_reach_anchor(const ControllerInput& in, const SteppingCycle& c) {
  // Eq. (T9): with sub-cycle re-planning the swing foot's reach box is anchored where its
  // reference was at the start of the last cycle on the grid (the rest of a cut cycle keeps it),
  // and held there for the rest of the step once a push is detected in it: the landing is then
  // within swing_max_speed × time of where the foot was before the push, whatever speed the
  // re-planned quintic reaches (the free-timing bound's assumption, docs/sweep.md "Swing reach").
  PlanContinuity& k = continuity_;
  if (!sub_cycle_replanning() || c.ds || c.landed_early) {
    k.have_anchor = k.anchor_held = false;
    return;
  }
  const bool grid_start = c.reach_cut == 0.0;  // not the rest of a cut cycle
  if (!k.anchor_held && (grid_start || !k.have_anchor)) {
    k.anchor = continuity_.swing.evaluate(in.time).position.head<2>();
    k.anchor_time = in.time;
    k.have_anchor = true;
  }
  if (recovery_.fresh(model_.settings)) k.anchor_held = true;
}

bool WalkingController::replan_due(const ControllerInput& in) const {
  const WalkingControllerSettings& s = model_.settings;
  if (!sub_cycle_replanning() || !clock_.stepping() || !input_valid(in)) return false;
  const Vec2 cp = Vec2(in.com.x(), in.com.y()) + in.com_velocity / model_.omega;
  return recovery_.error_at(cp, in.time) > s.push_recovery_trigger;
}

void WalkingController::keep_candidate(const OrientationMpcResult* orr,
                                       const TranslationMpcResult* tr, const SteppingCycle& c,
                                       SearchCandidate& k) const {
  // A copy into storage of the same sizes (made at construction): no allocation.
  k.solved = orr && tr;
  copy_solve_stats(out_, k);
  copy_candidate_inputs(c, k);
  if (!k.solved) return;
  k.orientation = *orr;
  k.translation = *tr;
}

void WalkingController::restore_candidate(const SearchCandidate& k, SteppingCycle& c,
                                          const OrientationMpcResult*& orr,
                                          const TranslationMpcResult*& tr) {
  orr = k.solved ? &k.orientation : nullptr;
  tr = k.solved ? &k.translation : nullptr;
  copy_solve_stats(k, out_);
  copy_candidate_inputs(k, c);
  if (orr) c.tin.trunk_yaw = orr->trunk_yaw.data();  // the kept copy's, not the MPC's
}

void WalkingController::fail_stepping_cycle(const ControllerInput& in, CycleStatus why) {
  fallback(in, why);
  clock_.advance();
}

void WalkingController::switch_support(const ControllerInput& in) {
  // The ZMP variation is measured relative to the footsteps (translation_mpc.hpp): across a
  // switch between two single-support steps, the previous ZMP moves with the footstep (after a
  // transfer of d samples by the reference's last increment, 0.5/d of it: eq. D6).
  const int d = clock_.transfer();
  if (!clock_.ds()) {
    const bool left = clock_.support() == Support::kLeft;
    const Pose2& old_stance = left ? in.left_foot : in.right_foot;
    const Pose2& new_stance = left ? in.right_foot : in.left_foot;
    const double share = d > 0 ? 0.5 / d : 1.0;
    continuity_.last_zmp += share * (new_stance.position() - old_stance.position());
  }
  clock_.switch_support();
  step_start_time_ = in.time;
  const WalkingControllerSettings& s = model_.settings;
  const Pose2& lift = clock_.support() == Support::kLeft ? in.right_foot : in.left_foot;
  // The swing lasts the single-support part of the step, T_sp − T_ds.
  continuity_.swing.start(lift, s.step_duration - d * s.sampling_time, s.swing_apex, in.time);
  continuity_.have_landing = false;
  continuity_.have_anchor = continuity_.anchor_held = false;  // a new step: a new anchor
}

bool WalkingController::set_up_stance(const ControllerInput& in, SteppingCycle& c) const {
  const WalkingControllerSettings& s = model_.settings;
  c.layout = clock_.layout(model_.steps, s.sampling_time);
  c.ds = clock_.ds();
  c.feet = clock_.horizon_feet(model_.steps);
  if (!c.ds) {
    c.stance = clock_.support() == Support::kLeft ? in.left_foot : in.right_foot;
    c.region0 =
        rotated(out_.push_recovery ? translation_.full_sole_region() : translation_.sole_region(),
                c.stance.yaw);
    return true;
  }
  c.stance =
      Pose2{0.5 * (in.left_foot.x + in.right_foot.x), 0.5 * (in.left_foot.y + in.right_foot.y),
            mean_yaw(in.left_foot.yaw, in.right_foot.yaw)};
  return make_region(support_polygon(in), c.stance.position(), s.cop_margin, c.region0);
}

void WalkingController::constrain_step1(const ControllerInput& in, SteppingCycle& c) const {
  // Step 1: known (double support, or landed early), frozen (touch-down close), or the box the
  // swing foot can reach in the time left.
  const WalkingControllerSettings& s = model_.settings;
  const Vec2 f0 = c.stance.position();
  const double time_left = (c.layout.intervals_in_step(0) - c.layout.transfer) * s.sampling_time -
                           c.reach_cut;  // to touch-down
  const Mat2 R0t = rotation2(c.stance.yaw).transpose();
  const Pose2* known = nullptr;
  if (c.ds) known = clock_.first_stance() == Support::kLeft ? &in.left_foot : &in.right_foot;
  const bool frozen = !c.ds && continuity_.have_landing && !out_.push_recovery &&
                      time_left <= s.landing_freeze_time + 1e-9;
  if (c.landed_early || clock_.in_transfer())  // on the ground: its measured pose
    known = clock_.support() == Support::kLeft ? &in.right_foot : &in.left_foot;
  if (known || frozen) {
    const Pose2& p = known ? *known : continuity_.landing;
    c.tin.step1_fixed = true;
    c.tin.step1_value = R0t * (p.position() - f0);
    c.oin.step1_fixed = true;
    c.oin.step1_yaw = p.yaw;
  } else if (!c.ds) {
    // The box of the foot's reach at swing_max_speed: around its reference now, or (eq. T9)
    // around where it was at the anchor's time.
    const bool anchored = continuity_.have_anchor;
    const Vec2 from =
        anchored ? continuity_.anchor : continuity_.swing.evaluate(in.time).position.head<2>();
    const Vec2 rel = R0t * (from - f0);
    const double since = anchored ? in.time - continuity_.anchor_time : 0.0;
    const double reach = s.swing_max_speed * (time_left + since);
    c.tin.step1_lo = rel.array() - reach;
    c.tin.step1_hi = rel.array() + reach;
  }
}

const OrientationMpcResult* WalkingController::solve_orientation(const ControllerInput& in,
                                                                 SteppingCycle& c) {
  // The orientation QP first (paper §II-E), then the translation QP with its yaws.
  const auto to = Clock::now();
  OrientationMpcInput& oin = c.oin;
  oin.layout = c.layout;
  oin.yaw = in.yaw;
  oin.yaw_rate = in.yaw_rate;
  oin.yaw_acc = continuity_.yaw_acc;
  oin.foot_yaw0 = c.stance.yaw;
  oin.yaw_rate_ref = out_.command.wz;
  const OrientationMpcResult& orr = orientation_.solve(oin);
  stage_mark_ = Clock::now();  // also the translation stage's start (one clock read less)
  out_.orientation_us = std::chrono::duration<double, std::micro>(stage_mark_ - to).count();
  out_.orientation_status = orr.status;
  out_.orientation_iterations = orr.iterations;
  return orr.status == qp::QpStatus::kOptimal ? &orr : nullptr;
}

const TranslationMpcResult* WalkingController::solve_translation(const ControllerInput& in,
                                                                 const OrientationMpcResult& orr,
                                                                 SteppingCycle& c) {
  const auto tt = stage_mark_;  // the orientation stage's end
  TranslationMpcInput& tin = c.tin;
  tin.layout = c.layout;
  tin.cycle = clock_.cycle();
  tin.step_id = clock_.step_id();
  tin.com = Vec2(in.com.x(), in.com.y());
  tin.cp = tin.com + in.com_velocity / model_.omega;
  tin.previous_zmp = continuity_.have_last_zmp ? continuity_.last_zmp : tin.cp;
  tin.f0 = c.stance.position();
  for (int q = 0; q < model_.steps; ++q) tin.yaws[q] = orr.foot_yaws[q];
  tin.feet = c.feet;
  tin.region0 = c.region0;
  tin.trunk_yaw = orr.trunk_yaw.data();
  tin.velocity_ref = Vec2(out_.command.vx, out_.command.vy);
  tin.full_sole = out_.push_recovery;
  tin.max_width = out_.push_recovery ? model_.settings.push_recovery_max_width : 0.0;
  const TranslationMpcResult& tr = translation_.solve(tin);
  out_.translation_us = us_since(tt);
  out_.translation_status = tr.status;
  out_.translation_iterations = tr.iterations;
  out_.active_constraints = tr.active;
  return tr.status == qp::QpStatus::kOptimal ? &tr : nullptr;
}

void WalkingController::write_references(const TranslationMpcResult& tr,
                                         const OrientationMpcResult& orr, const SteppingCycle& c) {
  out_.status = CycleStatus::kOk;
  out_.zmp_ref = Vec2(tr.zmp_x(0), tr.zmp_y(0));
  out_.com_ref = Vec3(tr.com_x(0), tr.com_y(0), model_.robot.com_height);
  out_.cp_ref = Vec2(tr.cp_x(0), tr.cp_y(0));
  out_.com_velocity_ref = model_.omega * (out_.cp_ref - out_.com_ref.head<2>());
  out_.yaw_ref = orr.trunk_yaw(1);
  out_.yaw_rate_ref = orr.trunk_yaw_rate(1);
  continuity_.yaw_acc = orr.yaw_acc_next;
  out_.support = clock_.in_transfer() ? Support::kDouble : clock_.support();
  out_.stance_foot = c.stance;
  continuity_.landing = Pose2{tr.footsteps[1].x(), tr.footsteps[1].y(), orr.foot_yaws[1]};
  continuity_.have_landing = !c.ds;
  out_.landing = continuity_.landing;
}

bool WalkingController::decide_extension(const TranslationMpcResult& tr,
                                         const SteppingCycle& c) const {
  // Push recovery, at the last cycle of a step (docs/formulation.md, "Push recovery"): the step
  // may wait one more cycle (the swing foot lands T later). It waits when this cycle detected a
  // push (it may still go on), when the swing foot's reach held the landing back, or when the CP
  // at touch-down would be outside what the steps after the landing can capture laterally (the
  // next step must go back to the other side: the step bounds forbid crossing) — provided that
  // waiting takes the CP no farther outside that range.
  if (c.ds || !out_.push_recovery || !clock_.touchdown_at_cycle_end() ||
      model_.settings.step_timing_adaptation || c.tin.step1_fixed ||
      clock_.extend_wait() >= model_.step_cycles.max - model_.samples_per_step)
    return false;
  StepExtensionQuery q;
  q.zmp = out_.zmp_ref;
  q.cp_end = out_.cp_ref;
  q.landing = continuity_.landing;
  q.landing_left = c.feet[1] == Support::kLeft;
  q.reach_binding = tr.step1_reach_bound();  // the reach box, not the step bounds, held Δf_1
  return recovery_.should_extend(model_, q);
}

void WalkingController::finish_stepping_cycle(const ControllerInput& in,
                                              const TranslationMpcResult& tr,
                                              const SteppingCycle& c) {
  const bool extend = decide_extension(tr, c);
  lap(prof_, CycleStage::kPushRecovery);
  out_.phase = clock_.phase();
  if (extend) {
    clock_.extend_step();  // the last sample of the step again next cycle
    continuity_.swing.extend(in.time, model_.settings.sampling_time);
  }
  out_.extended_cycles =
      model_.settings.step_timing_adaptation
          ? std::max(0, clock_.elapsed() + clock_.cycles_left() - clock_.samples_per_step())
          : clock_.extend_wait();
  const bool transfer = clock_.in_transfer();
  const double T = model_.settings.sampling_time;
  const double shorter = T - out_.cycle_period;  // a touch-down off the grid (set_touchdown)
  out_.step_time_left =
      c.ds || transfer ? 0.0 : (clock_.cycles_left() - clock_.transfer()) * T - shorter;
  if (transfer) {  // both feet on the ground: the landed foot stays where it is
    const Pose2& landed = clock_.support() == Support::kLeft ? in.right_foot : in.left_foot;
    out_.swing = SwingFootState{};
    out_.swing.position = Vec3(landed.x, landed.y, 0.0);
    out_.swing.yaw = landed.yaw;
  } else if (!c.ds) {
    SwingKeepOut keep_out = model_.swing_keep_out;
    keep_out.stance = c.stance;
    continuity_.swing.replan(in.time, continuity_.landing, &keep_out);
    out_.swing = continuity_.swing.evaluate(in.time);
  } else {
    const Pose2& next_swing =
        clock_.first_stance() == Support::kLeft ? in.right_foot : in.left_foot;
    out_.swing = SwingFootState{};
    out_.swing.position = Vec3(next_swing.x, next_swing.y, 0.0);
    out_.swing.yaw = next_swing.yaw;
  }
  out_.swing_trajectory = continuity_.swing;
  lap(prof_, CycleStage::kSwing);
  out_.touchdown_at_cycle_end = clock_.touchdown_at_cycle_end();
  out_.late_cycles = clock_.late_wait();
  out_.step_index = clock_.step_id();
  continuity_.last_zmp = out_.zmp_ref;
  continuity_.have_last_zmp = true;
  plan_.keep(tr);  // the last safe plan, for the fallback
  clock_.advance();
}

void WalkingController::fallback(const ControllerInput& in, CycleStatus why) {
  // The ladder (fallback_plan.hpp): the previous plan shifted, then the capture point, then (no
  // usable state) the last ZMP held.
  const bool usable = std::isfinite(in.com.x()) && std::isfinite(in.com.y()) &&
                      finite2(in.com_velocity) && finite_pose(in.left_foot) &&
                      finite_pose(in.right_foot);
  const Vec2 c = usable ? Vec2(in.com.x(), in.com.y()) : Vec2::Zero();
  const Vec2 xi = usable ? Vec2(c + in.com_velocity / model_.omega) : Vec2::Zero();
  const Polygon2 support = usable ? support_polygon(in) : Polygon2{};
  FallbackReference ref{out_.zmp_ref, out_.com_ref.head<2>(), out_.cp_ref};
  const FallbackRung rung =
      plan_.next(model_.lipm, usable ? &support : nullptr, c, xi, continuity_.last_zmp, ref);
  out_.zmp_ref = ref.zmp;
  if (rung != FallbackRung::kHoldZmp) {
    out_.com_ref = Vec3(ref.com.x(), ref.com.y(), model_.robot.com_height);
    out_.cp_ref = ref.cp;
  }
  out_.status = why;
  if (why != CycleStatus::kInvalidInput)
    out_.status = rung == FallbackRung::kShiftedPlan ? CycleStatus::kFallbackPreviousPlan
                                                     : CycleStatus::kFallbackCapture;
  out_.com_velocity_ref = model_.omega * (out_.cp_ref - out_.com_ref.head<2>());
  if (clock_.stepping()) {
    const int ns = clock_.samples_per_step();
    out_.support = clock_.in_transfer() ? Support::kDouble : clock_.support();
    out_.phase = static_cast<double>(std::min(clock_.sample(), ns - 1)) / ns;
    out_.touchdown_at_cycle_end = clock_.touchdown_at_cycle_end();
    if (!clock_.ds()) {
      const bool time_ok = std::isfinite(in.time) && std::abs(in.time) <= kMaxTime;
      const SwingFootTrajectory& swing = continuity_.swing;
      out_.swing = swing.evaluate(time_ok ? in.time : swing.t_start());
      out_.landing = swing.landing();
    }
    out_.swing_trajectory = continuity_.swing;
  }
  continuity_.last_zmp = out_.zmp_ref;
  continuity_.have_last_zmp = true;
}

}  // namespace cpwalk
