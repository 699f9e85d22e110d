#include "cpwalk/controller/walking_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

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
}  // namespace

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

namespace {
const WalkingControllerSettings& validated(const WalkingControllerSettings& s,
                                           const RobotDescription& r) {
  validate_controller_setup(s, r);  // the checks of Scenario::validate() too
  return s;
}
}  // namespace

WalkingController::WalkingController(const WalkingControllerSettings& settings,
                                     const RobotDescription& robot)
    : s_(validated(settings, robot)),
      robot_(robot),
      ns_(settings.samples_per_step()),
      m_(settings.steps_in_horizon),
      omega_(robot.omega()),
      lipm_(discretize_lipm(robot.omega(), settings.sampling_time)),
      orientation_(settings),
      translation_(settings, robot),
      sole_region_(translation_.sole_region()),
      full_sole_region_(translation_.full_sole_region()) {
  // Push recovery: how far outwards (along +y of a left foot, −y of a right one) and inwards of a
  // foot that has just landed the CP may be and still be captured by the next three steps with
  // the CoP at the sole's edge (fixed timing, innermost step first:
  // d = r + (d − r + ℓ) e^{−ω T_sp}, the steps alternating between the two sides within the step
  // bounds; docs/sweep.md).
  cp_growth_ = std::exp(omega_ * s_.sampling_time);
  const double q = std::exp(-omega_ * s_.step_duration);
  const double wmin = s_.step_bounds.min_width, wmax = s_.step_bounds.max_width;
  for (int side = 0; side < 2; ++side) {
    double r_out = 0.0, r_in = 0.0;
    for (const Vec2& v : robot_.sole_polygon) {
      r_out = std::max(r_out, side == 0 ? v.y() : -v.y());
      r_in = std::max(r_in, side == 0 ? -v.y() : v.y());
    }
    // Outwards the next step goes inwards by at least min_width, the one after outwards by at
    // most max_width; inwards the other way round.
    double d_out = r_out, d_in = r_in;
    for (double l : {-wmin, wmax, -wmin}) d_out = r_out + (d_out - r_out + l) * q;
    for (double l : {wmax, -wmin, wmax}) d_in = r_in + (d_in - r_in + l) * q;
    capture_out_[side] = d_out;
    capture_in_[side] = d_in;
  }
  const int N = s_.horizon_samples();
  for (VecX* v : {&plan_zmp_x_, &plan_zmp_y_, &plan_com_x_, &plan_com_y_, &plan_cp_x_, &plan_cp_y_})
    v->setZero(N);
}

void WalkingController::set_qp_settings(const qp::QpSettings& q) {
  qp::validate_settings(q);
  orientation_.set_qp_settings(q);
  translation_.set_qp_settings(q);
  s_.qp = q;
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
  const double reach = 2.0 * (s_.step_bounds.max_width + s_.step_bounds.max_forward) + 1.0;
  if ((in.left_foot.position() - in.right_foot.position()).norm() > reach) return false;
  const Vec2 mid = 0.5 * (in.left_foot.position() + in.right_foot.position());
  if ((Vec2(in.com.x(), in.com.y()) - mid).norm() > reach) return false;
  // So is a capture point that far (a CoM velocity of metres per second): the QP's data would
  // span hundreds of orders of magnitude and its constraints lose all precision (found by the
  // mutated scenarios: a velocity noise of 1e179 m/s gave a ZMP reference of 1e161 m).
  const Vec2 cp = Vec2(in.com.x(), in.com.y()) + in.com_velocity / omega_;
  if (!((cp - mid).norm() <= reach)) return false;
  return true;
}

VelocityCommand WalkingController::saturate(const VelocityCommand& c, bool& sat) {
  const VelocityLimits& l = s_.velocity_limits;
  const double T = s_.sampling_time;
  auto limit = [T](double want, double prev, double max, double rate) {
    const double v = std::clamp(want, -max, max);
    return rate > 0.0 ? std::clamp(v, prev - rate * T, prev + rate * T) : v;
  };
  const VelocityCommand& p = applied_command_;
  VelocityCommand o{limit(c.vx, p.vx, l.vx, l.ax), limit(c.vy, p.vy, l.vy, l.ay),
                    limit(c.wz, p.wz, l.wz, l.awz)};
  sat = !(o == c);
  applied_command_ = o;
  return o;
}

Polygon2 WalkingController::support_polygon(const ControllerInput& in) const {
  const Polygon2 lp = place_polygon(robot_.sole_polygon, in.left_foot);
  const Polygon2 rp = place_polygon(robot_.sole_polygon, in.right_foot);
  if (mode_ == GaitMode::kStanding || step0_ == Support::kDouble) return hull_of(lp, rp);
  return step0_ == Support::kLeft ? lp : rp;
}

const ControllerOutput& WalkingController::step(const ControllerInput& in) {
  const auto t0 = Clock::now();
  solved_last_ = false;
  out_.orientation_us = out_.translation_us = 0.0;
  if (!input_valid(in)) {
    fallback(in, CycleStatus::kInvalidInput);
    if (mode_ == GaitMode::kStepping) ++j_;  // time passes: the gait clock advances
    out_.cp_error = 0.0;
    out_.push_recovery = false;
  } else {
    if (s_.measurement_delay_cycles > 0)
      step_valid(compensate_delay(in));
    else
      step_valid(in);  // no copy of the input when there is nothing to compensate
  }
  // The CP this cycle's plan predicts for the next one (push recovery).
  cp_prediction_ = out_.cp_ref;
  have_cp_prediction_ = out_.status != CycleStatus::kInvalidInput;
  // The ZMP reference of this cycle, for the delay compensation of the next ones.
  zmp_head_ = (zmp_head_ + 1) % kMaxDelayCompensation;
  zmp_history_[zmp_head_] = out_.zmp_ref;
  zmp_count_ = std::min(zmp_count_ + 1, kMaxDelayCompensation);
  out_.mode = mode_;
  ++cycle_;
  out_.total_us = us_since(t0);
  return out_;
}

ControllerInput WalkingController::compensate_delay(const ControllerInput& in) const {
  // The measurement describes the state d cycles ago; the ZMP references of the d cycles since
  // then drove it (eq. 3, per axis): x ← A x + B p, oldest first.
  ControllerInput x = in;
  const int d = std::min(s_.measurement_delay_cycles, zmp_count_);
  Vec2 c(in.com.x(), in.com.y()), xi = c + in.com_velocity / omega_;
  for (int i = d - 1; i >= 0; --i) {
    const Vec2& p = zmp_history_[(zmp_head_ - i + kMaxDelayCompensation) % kMaxDelayCompensation];
    for (int h = 0; h < 2; ++h) {
      const Vec2 s = lipm_.A * Vec2(c(h), xi(h)) + lipm_.B * p(h);
      c(h) = s(0);
      xi(h) = s(1);
    }
  }
  x.com.x() = c.x();
  x.com.y() = c.y();
  x.com_velocity = omega_ * (xi - c);
  x.yaw = in.yaw + d * s_.sampling_time * in.yaw_rate;
  return x;
}

void WalkingController::step_valid(const ControllerInput& in) {
  {
    // Push recovery: the measured CP against the one the last cycle's plan predicted for now.
    const Vec2 cp = Vec2(in.com.x(), in.com.y()) + in.com_velocity / omega_;
    cp_error_ = have_cp_prediction_ ? Vec2(cp - cp_prediction_) : Vec2::Zero();
    // A state so far out that the difference overflows is no prediction to compare with.
    if (!finite2(cp_error_) || !std::isfinite(cp_error_.norm())) cp_error_.setZero();
    out_.cp_error = cp_error_.norm();
    if (s_.push_recovery_trigger > 0.0 && out_.cp_error > s_.push_recovery_trigger)
      recovery_until_ = in.time + s_.push_recovery_time;
    out_.push_recovery = mode_ == GaitMode::kStepping && in.time <= recovery_until_;
    out_.command = saturate(in.command, out_.command_saturated);
    if (mode_ == GaitMode::kStanding && in.walk) {
      // Gait initiation: a double-support step; the first swing foot is the one on the side of
      // the commanded lateral motion (or turn).
      mode_ = GaitMode::kStepping;
      step0_ = Support::kDouble;
      j_ = 0;
      ++step_id_;
      const bool go_left =
          out_.command.vy > 0.0 || (out_.command.vy == 0.0 && out_.command.wz > 0.0);
      first_stance_ = go_left ? Support::kRight : Support::kLeft;
      have_landing_ = false;
    }
    if (mode_ == GaitMode::kStanding)
      standing_cycle(in);
    else
      stepping_cycle(in);
  }
}

void WalkingController::standing_cycle(const ControllerInput& in) {
  const Polygon2 hull = support_polygon(in);
  const Vec2 c(in.com.x(), in.com.y());
  const Vec2 xi = c + in.com_velocity / omega_;
  const Vec2 xi_d = 0.5 * (in.left_foot.position() + in.right_foot.position());
  // CP balance law: p = ξ + k (ξ − ξ_d), kept inside the hull of the soles.
  Vec2 p = xi + s_.standing_cp_gain * (xi - xi_d);
  p = closest_point(hull, p);
  for (int h = 0; h < 2; ++h) {
    const Vec2 x1 = lipm_.A * Vec2(c(h), xi(h)) + lipm_.B * p(h);
    out_.com_ref(h) = x1(0);
    out_.cp_ref(h) = x1(1);
  }
  out_.com_ref.z() = robot_.com_height;
  out_.com_velocity_ref = omega_ * (out_.cp_ref - out_.com_ref.head<2>());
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
  last_zmp_ = p;
  have_last_zmp_ = true;
  plan_len_ = 0;
}

void WalkingController::stepping_cycle(const ControllerInput& in) {
  const double T = s_.sampling_time;
  // --- touch-down measured (docs/mujoco.md): a swing foot that carries load late in the step
  // has landed early: the next footstep is where it is (the support still switches on time: the
  // CP has not reached it yet). At the end of the step, a foot not in contact yet (late) may hold
  // the switch for a few cycles ---
  bool landed_early = false;
  if (step0_ != Support::kDouble && in.swing_contact != SwingContact::kUnknown) {
    const double left = (ns_ - j_) * T;  // to the planned touch-down
    if (in.swing_contact == SwingContact::kLoaded && j_ < ns_ && s_.early_touchdown_window > 0 &&
        left <= s_.early_touchdown_window + 1e-9) {
      landed_early = true;
    } else if (in.swing_contact == SwingContact::kNoContact && j_ >= ns_ &&
               late_wait_ < s_.late_touchdown_max_cycles) {
      ++late_wait_;
      j_ = ns_ - 1;  // the last sample of the step again
    }
  }
  out_.early_touchdown = landed_early;
  // --- gait clock: switch support at the end of a step ---
  if (j_ >= ns_) {
    late_wait_ = 0;
    extend_wait_ = 0;
    // The ZMP variation is measured relative to the footsteps (translation_mpc.hpp): across a
    // switch between two single-support steps, the previous ZMP moves with the footstep.
    if (step0_ != Support::kDouble) {
      const Pose2& old_stance = step0_ == Support::kLeft ? in.left_foot : in.right_foot;
      const Pose2& new_stance = step0_ == Support::kLeft ? in.right_foot : in.left_foot;
      last_zmp_ += new_stance.position() - old_stance.position();
    }
    step0_ = step0_ == Support::kDouble ? first_stance_ : other_foot(step0_);
    j_ = 0;
    ++step_id_;
    const Pose2& lift = step0_ == Support::kLeft ? in.right_foot : in.left_foot;
    swing_.start(lift, s_.step_duration, s_.swing_apex, in.time);
    have_landing_ = false;
  }
  const HorizonLayout layout{ns_, m_, j_, T};
  const int N = layout.samples();
  const bool ds = step0_ == Support::kDouble;
  std::array<Support, kMaxSteps> feet{};
  feet[0] = step0_;
  feet[1] = ds ? first_stance_ : other_foot(step0_);
  for (int q = 2; q < m_; ++q) feet[q] = other_foot(feet[q - 1]);
  Pose2 stance;
  SupportRegion region0;
  if (ds) {
    stance =
        Pose2{0.5 * (in.left_foot.x + in.right_foot.x), 0.5 * (in.left_foot.y + in.right_foot.y),
              mean_yaw(in.left_foot.yaw, in.right_foot.yaw)};
    if (!make_region(support_polygon(in), stance.position(), s_.cop_margin, region0)) {
      fallback(in, CycleStatus::kInvalidInput);
      ++j_;
      return;
    }
  } else {
    stance = step0_ == Support::kLeft ? in.left_foot : in.right_foot;
    region0 = rotated(out_.push_recovery ? full_sole_region_ : sole_region_, stance.yaw);
  }

  const Vec2 f0 = stance.position();
  const double time_left = (ns_ - j_) * T;
  const Mat2 R0t = rotation2(stance.yaw).transpose();

  // --- step 1: known (double support), frozen (touch-down close), or reachable box ---
  OrientationMpcInput oin;
  TranslationMpcInput tin;
  const Pose2* known = nullptr;
  if (ds) known = first_stance_ == Support::kLeft ? &in.left_foot : &in.right_foot;
  const bool frozen =
      !ds && have_landing_ && !out_.push_recovery && time_left <= s_.landing_freeze_time + 1e-9;
  if (landed_early) known = step0_ == Support::kLeft ? &in.right_foot : &in.left_foot;
  if (known || frozen) {
    const Pose2& p = known ? *known : landing_;
    tin.step1_fixed = true;
    tin.step1_value = R0t * (p.position() - f0);
    oin.step1_fixed = true;
    oin.step1_yaw = p.yaw;
  } else if (!ds) {
    const SwingFootState sw = swing_.evaluate(in.time);
    const Vec2 rel = R0t * (sw.position.head<2>() - f0);
    const double reach = s_.swing_max_speed * time_left;
    tin.step1_lo = rel.array() - reach;
    tin.step1_hi = rel.array() + reach;
  }

  // --- orientation QP first (paper §II-E), then the translation QP with its yaws ---
  const auto to = Clock::now();
  oin.layout = layout;
  oin.yaw = in.yaw;
  oin.yaw_rate = in.yaw_rate;
  oin.yaw_acc = yaw_acc_;
  oin.foot_yaw0 = stance.yaw;
  oin.yaw_rate_ref = out_.command.wz;
  const OrientationMpcResult& orr = orientation_.solve(oin);
  out_.orientation_us = us_since(to);
  out_.orientation_status = orr.status;
  out_.orientation_iterations = orr.iterations;
  if (orr.status != qp::QpStatus::kOptimal) {
    fallback(in, CycleStatus::kFallbackPreviousPlan);
    ++j_;
    return;
  }
  const auto tt = Clock::now();
  tin.layout = layout;
  tin.cycle = cycle_;
  tin.step_id = step_id_;
  tin.com = Vec2(in.com.x(), in.com.y());
  tin.cp = tin.com + in.com_velocity / omega_;
  tin.previous_zmp = have_last_zmp_ ? last_zmp_ : tin.cp;
  tin.f0 = f0;
  for (int q = 0; q < m_; ++q) tin.yaws[q] = orr.foot_yaws[q];
  tin.feet = feet;
  tin.region0 = region0;
  tin.trunk_yaw = orr.trunk_yaw.data();
  tin.velocity_ref = Vec2(out_.command.vx, out_.command.vy);
  tin.full_sole = out_.push_recovery;
  const TranslationMpcResult& tr = translation_.solve(tin);
  out_.translation_us = us_since(tt);
  out_.translation_status = tr.status;
  out_.translation_iterations = tr.iterations;
  out_.active_constraints = tr.active;
  if (tr.status != qp::QpStatus::kOptimal) {
    fallback(in, CycleStatus::kFallbackPreviousPlan);
    ++j_;
    return;
  }
  solved_last_ = true;

  // --- outputs ---
  out_.status = CycleStatus::kOk;
  out_.zmp_ref = Vec2(tr.zmp_x(0), tr.zmp_y(0));
  out_.com_ref = Vec3(tr.com_x(0), tr.com_y(0), robot_.com_height);
  out_.cp_ref = Vec2(tr.cp_x(0), tr.cp_y(0));
  out_.com_velocity_ref = omega_ * (out_.cp_ref - out_.com_ref.head<2>());
  out_.yaw_ref = orr.trunk_yaw(1);
  out_.yaw_rate_ref = orr.trunk_yaw_rate(1);
  yaw_acc_ = orr.yaw_acc_next;
  out_.support = step0_;
  out_.stance_foot = stance;
  landing_ = Pose2{tr.footsteps[1].x(), tr.footsteps[1].y(), orr.foot_yaws[1]};
  have_landing_ = !ds;
  out_.landing = landing_;
  // Push recovery, at the last cycle of a step (docs/formulation.md, "Push recovery"): the step
  // may wait one more cycle (the swing foot lands T later). It waits when this cycle detected a
  // push (it may still go on), when the swing foot's reach held the landing back, or when the CP
  // at touch-down would be outside what the steps after the landing can capture laterally (the
  // next step must go back to the other side: the step bounds forbid crossing) — provided that
  // waiting takes the CP no farther outside that range.
  bool extend = false;
  if (!ds && out_.push_recovery && j_ == ns_ - 1 && extend_wait_ < s_.push_recovery_extend_cycles &&
      !tin.step1_fixed) {
    const bool fresh = out_.cp_error > s_.push_recovery_trigger;
    bool binding = false;
    const Vec2 rel1 = R0t * (tr.footsteps[1] - f0);
    const StepBounds& sb = s_.step_bounds;
    const bool left1 = feet[1] == Support::kLeft;
    const Vec2 blo(-sb.max_backward, left1 ? sb.min_width : -sb.max_width);
    const Vec2 bhi(sb.max_forward, left1 ? sb.max_width : -sb.min_width);
    for (int c = 0; c < 2; ++c) {
      const double tol = 1e-6;
      binding = binding || (tin.step1_lo(c) > blo(c) + tol && rel1(c) < tin.step1_lo(c) + tol) ||
                (tin.step1_hi(c) < bhi(c) - tol && rel1(c) > tin.step1_hi(c) - tol);
    }
    // The CP at touch-down now (the end of this cycle) and one cycle later, under this cycle's
    // ZMP (eq. 1); a push detected this cycle may go on: as much again.
    Vec2 xi_later = out_.zmp_ref + (out_.cp_ref - out_.zmp_ref) * cp_growth_;
    if (fresh) xi_later += cp_error_;
    const int side = left1 ? 0 : 1;
    const double sign = left1 ? 1.0 : -1.0;  // outwards of the landing foot along its y
    const Mat2 R1t = rotation2(landing_.yaw).transpose();  // the landing foot's frame
    auto outside = [&](const Vec2& xi) {
      const double o = sign * (R1t * (xi - landing_.position())).y();
      return std::max({0.0, o - capture_out_[side], -capture_in_[side] - o});
    };
    const double now = outside(out_.cp_ref), later = outside(xi_later);
    extend = (fresh || binding || now > 0.0) && later <= now;
  }
  if (extend) {
    ++extend_wait_;
    swing_.extend(in.time, T);
  }
  out_.extended_cycles = extend_wait_;
  if (!ds) {
    swing_.replan(in.time, landing_);
    out_.swing = swing_.evaluate(in.time);
  } else {
    const Pose2& next_swing = first_stance_ == Support::kLeft ? in.right_foot : in.left_foot;
    out_.swing = SwingFootState{};
    out_.swing.position = Vec3(next_swing.x, next_swing.y, 0.0);
    out_.swing.yaw = next_swing.yaw;
  }
  out_.swing_trajectory = swing_;
  out_.phase = static_cast<double>(j_) / ns_;
  if (extend) --j_;  // the last sample of the step again next cycle
  out_.touchdown_at_cycle_end = !ds && j_ == ns_ - 1;
  out_.late_cycles = late_wait_;
  out_.step_index = step_id_;
  last_zmp_ = out_.zmp_ref;
  have_last_zmp_ = true;
  // keep the plan for the fallback
  plan_len_ = N;
  plan_age_ = 0;
  plan_zmp_x_.head(N) = tr.zmp_x.head(N);
  plan_zmp_y_.head(N) = tr.zmp_y.head(N);
  plan_com_x_.head(N) = tr.com_x.head(N);
  plan_com_y_.head(N) = tr.com_y.head(N);
  plan_cp_x_.head(N) = tr.cp_x.head(N);
  plan_cp_y_.head(N) = tr.cp_y.head(N);
  ++j_;
}

void WalkingController::fallback(const ControllerInput& in, CycleStatus why) {
  // Level 1: the previous plan shifted by one cycle (at most kMaxPlanAge cycles).
  ++plan_age_;
  out_.status = why;
  if (plan_len_ > plan_age_ && plan_age_ <= kMaxPlanAge) {
    const int k = plan_age_;
    out_.zmp_ref = Vec2(plan_zmp_x_(k), plan_zmp_y_(k));
    out_.com_ref = Vec3(plan_com_x_(k), plan_com_y_(k), robot_.com_height);
    out_.cp_ref = Vec2(plan_cp_x_(k), plan_cp_y_(k));
    if (why != CycleStatus::kInvalidInput) out_.status = CycleStatus::kFallbackPreviousPlan;
  } else {
    // Level 2: ZMP at the point of the support polygon closest to the CP (the largest
    // decelerating action available), when the state is usable; else hold the last ZMP.
    const bool usable = std::isfinite(in.com.x()) && std::isfinite(in.com.y()) &&
                        finite2(in.com_velocity) && finite_pose(in.left_foot) &&
                        finite_pose(in.right_foot);
    if (usable) {
      const Vec2 c(in.com.x(), in.com.y());
      const Vec2 xi = c + in.com_velocity / omega_;
      out_.zmp_ref = closest_point(support_polygon(in), xi);
      for (int h = 0; h < 2; ++h) {
        const Vec2 x1 = lipm_.A * Vec2(c(h), xi(h)) + lipm_.B * out_.zmp_ref(h);
        out_.com_ref(h) = x1(0);
        out_.cp_ref(h) = x1(1);
      }
      out_.com_ref.z() = robot_.com_height;
    } else {
      out_.zmp_ref = last_zmp_;
    }
    if (why != CycleStatus::kInvalidInput) out_.status = CycleStatus::kFallbackCapture;
  }
  out_.com_velocity_ref = omega_ * (out_.cp_ref - out_.com_ref.head<2>());
  if (mode_ == GaitMode::kStepping) {
    out_.support = step0_;
    out_.phase = static_cast<double>(std::min(j_, ns_ - 1)) / ns_;
    out_.touchdown_at_cycle_end = step0_ != Support::kDouble && j_ == ns_ - 1;
    if (step0_ != Support::kDouble) {
      const bool time_ok = std::isfinite(in.time) && std::abs(in.time) <= kMaxTime;
      out_.swing = swing_.evaluate(time_ok ? in.time : swing_.t_start());
      out_.landing = swing_.landing();
    }
    out_.swing_trajectory = swing_;
  }
  last_zmp_ = out_.zmp_ref;
  have_last_zmp_ = true;
}

}  // namespace cpwalk
