#include "cpwalk/analysis/capturability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

double capturable_offset(const CapturabilityInput& in) {
  require_positive("capturability.omega", in.omega);
  require_nonnegative("capturability.time_left", in.time_left);
  require_nonnegative("capturability.step_duration", in.step_duration);
  require_finite("capturability.cop_reach", in.cop_reach);
  require_finite("capturability.first_step_reach", in.first_step_reach);
  require_finite("capturability.next_step_reach", in.next_step_reach);
  require_int_range("capturability.steps", in.steps, 0, 1000);
  return n_step_capture_offset(in);
}

double cop_reach(const std::vector<Vec2>& sole_polygon, double yaw, const Vec2& u) {
  const Mat2 R = rotation2(yaw);
  double best = -std::numeric_limits<double>::infinity();
  for (const Vec2& v : sole_polygon) best = std::max(best, u.dot(R * v));
  return best;
}

double step_reach(const StepBounds& b, bool stance_left, double yaw, const Vec2& u) {
  const Vec2 ul = rotation2(yaw).transpose() * u;  // u in the stance frame
  const double ylo = stance_left ? -b.max_width : b.min_width;
  const double yhi = stance_left ? -b.min_width : b.max_width;
  return std::max(ul.x() * b.max_forward, -ul.x() * b.max_backward) +
         std::max(ul.y() * ylo, ul.y() * yhi);
}

namespace {

/// ωτ/(1 − e^{−ωτ}): a push spread over τ needs this much more impulse than an instantaneous one.
double spread_factor(double omega, double push_duration) {
  const double wt = omega * push_duration;
  return wt > 1e-9 ? wt / (1.0 - std::exp(-wt)) : 1.0;
}

}  // namespace

PushBound directional_bound(const WalkingControllerSettings& settings,
                            const RobotDescription& robot, double mass, const PushState& state,
                            const Vec2& e, double push_duration, int steps) {
  require_positive("mass", mass);
  require_nonnegative("push_duration", push_duration);
  PushBound pb;
  const double omega = robot.omega();
  pb.cop_reach = cop_reach(robot.sole_polygon, state.stance.yaw, e);
  pb.first_step_reach = step_reach(settings.step_bounds, state.stance_left, state.stance.yaw, e);
  // The next stance foot is the other one; its yaw is taken as the current one's.
  pb.next_step_reach = step_reach(settings.step_bounds, !state.stance_left, state.stance.yaw, e);
  pb.time_left = std::max(0.0, state.time_left);
  pb.cp_offset = e.dot(state.cp - state.stance.position());
  CapturabilityInput in;
  in.omega = omega;
  in.cop_reach = pb.cop_reach;
  in.first_step_reach = pb.first_step_reach;
  in.next_step_reach = pb.next_step_reach;
  in.time_left = pb.time_left;
  in.step_duration = settings.step_duration;
  in.steps = steps;
  pb.capturable_offset = capturable_offset(in);
  // With the CoP held at r from the push on, a force J/τ over [0, τ) moves ξ(τ) as much as an
  // instantaneous impulse J (1 − e^{−ωτ})/(ωτ) at 0 would (ξ̇ = ω(ξ − r) + F/(mω)).
  pb.impulse =
      mass * omega * (pb.capturable_offset - pb.cp_offset) * spread_factor(omega, push_duration);
  pb.projected_impulse = pb.impulse;
  return pb;
}

PushBound push_bound(const WalkingControllerSettings& settings, const RobotDescription& robot,
                     double mass, const PushState& state, const Vec2& u, double push_duration,
                     int steps) {
  require_finite("direction.x", u.x());
  require_finite("direction.y", u.y());
  const double projected =
      directional_bound(settings, robot, mass, state, u, push_duration, steps).impulse;
  const Mat2 R = rotation2(state.stance.yaw);
  const Vec2 ul = R.transpose() * u;  // u in the stance frame
  PushBound best;
  bool have = false;
  for (int a = 0; a < 2; ++a) {
    if (std::abs(ul(a)) < 1e-9) continue;
    const Vec2 e = R.col(a) * (ul(a) > 0 ? 1.0 : -1.0);
    PushBound pb = directional_bound(settings, robot, mass, state, e, push_duration, steps);
    pb.impulse /= std::abs(ul(a));
    pb.limiting_axis = a == 0 ? 'x' : 'y';
    if (!have || pb.impulse < best.impulse) best = pb;
    have = true;
  }
  best.projected_impulse = projected;
  return best;
}

std::vector<StepTimingWindow> step_timing_windows(const StepTimingLimits& limits, double time_left,
                                                  double step_duration, int steps) {
  const double t = std::max(0.0, time_left);
  const double elapsed = step_duration - t;
  std::vector<StepTimingWindow> w(static_cast<std::size_t>(std::max(0, steps)));
  for (int k = 1; k <= steps; ++k) {
    StepTimingWindow& wk = w[k - 1];
    if (k > limits.free_steps) {
      wk = k == 1 ? StepTimingWindow{t, t} : StepTimingWindow{step_duration, step_duration};
    } else if (k == 1) {
      wk.min = std::max(0.0, limits.min_duration - elapsed);
      wk.max = std::max(wk.min, limits.max_duration - elapsed);
    } else {
      wk = {limits.min_duration, limits.max_duration};
    }
  }
  return w;
}

StepTimingLimits controller_step_timing(const WalkingControllerSettings& c, double time_left) {
  // The controller's step timing (docs/formulation.md, "Step timing"): with the adaptation every
  // step lasts from T_min to T_max; without it, never early, and up to T_max in the steps that end
  // while push recovery lasts (the step extension; none without push recovery).
  const StepTimeCycles cycles = step_time_cycles(c);
  StepTimingLimits l;
  if (c.step_timing_adaptation) {
    l.min_duration = cycles.min * c.sampling_time;
    l.max_duration = cycles.max * c.sampling_time;
    return l;  // free_steps: every step
  }
  l.min_duration = c.step_duration;  // never early
  l.max_duration = c.push_recovery_trigger > 0.0 ? cycles.max * c.sampling_time : c.step_duration;
  l.free_steps = 0;
  while (l.free_steps < 1000 && std::max(0.0, time_left) + l.free_steps * c.step_duration <=
                                    c.push_recovery_time + c.sampling_time + 1e-9)
    ++l.free_steps;
  return l;
}

namespace {

/// J_a/|u_a| of one stance-frame axis as a function of P_k = Π_{j≤k} e^{−ωΔt_j}:
/// gain · (base + Σ_k ℓ_k P_k), base = r_a − o_a; linear, except that with the swing reach ℓ_1
/// depends on Δt_1 (first_reach()).
struct AxisLine {
  bool active = false;
  double gain = 0.0, base = 0.0;
  std::vector<double> reach;
  bool swing = false;         ///< ℓ_1(Δt_1) = min(reach[0], offset + speed (Δt_1 + age))
  double swing_offset = 0.0;  ///< m, s_a
  double speed = 0.0, age = 0.0, omega = 1.0;
  double first_reach(double dt1) const {
    return swing ? std::min(reach[0], swing_offset + speed * (dt1 + age)) : reach[0];
  }
  /// s, the Δt_1 after which the step box limits ℓ_1 instead of the swing foot's reach
  double kink() const { return swing ? (reach[0] - swing_offset) / speed - age : -INFINITY; }
  double at(const std::vector<double>& p) const {
    double s = base;
    for (std::size_t k = 0; k < p.size(); ++k)
      s += (k == 0 ? first_reach(-std::log(p[0]) / omega) : reach[k]) * p[k];
    return gain * s;
  }
};

std::array<AxisLine, 2> axis_lines(const WalkingControllerSettings& settings,
                                   const RobotDescription& robot, double mass,
                                   const PushState& state, const Vec2& u, double push_duration,
                                   int steps) {
  const Mat2 R = rotation2(state.stance.yaw);
  const Vec2 ul = R.transpose() * u;
  std::array<AxisLine, 2> lines;
  for (AxisLine& line : lines) line.reach.assign(static_cast<std::size_t>(std::max(0, steps)), 0.0);
  for (int a = 0; a < 2; ++a) {
    if (std::abs(ul(a)) < 1e-9) continue;
    const Vec2 e = R.col(a) * (ul(a) > 0 ? 1.0 : -1.0);
    const PushBound pb = directional_bound(settings, robot, mass, state, e, push_duration, steps);
    CapturabilityInput in;
    in.first_step_reach = pb.first_step_reach;
    in.next_step_reach = pb.next_step_reach;
    in.steps = steps;
    lines[a] = {
        true, mass * robot.omega() * spread_factor(robot.omega(), push_duration) / std::abs(ul(a)),
        pb.cop_reach - pb.cp_offset, step_reaches(in)};
  }
  return lines;
}

/// The swing foot's reach on the current step's landing (the header's "Swing reach").
void add_swing_reach(std::array<AxisLine, 2>& l, const WalkingControllerSettings& settings,
                     const RobotDescription& robot, const PushState& state, const Vec2& u) {
  require_finite("swing.x", state.swing.x());
  require_finite("swing.y", state.swing.y());
  require_nonnegative("swing_age", state.swing_age);
  const Mat2 R = rotation2(state.stance.yaw);
  const Vec2 ul = R.transpose() * u;
  const Vec2 rel = R.transpose() * (state.swing - state.stance.position());
  for (int a = 0; a < 2; ++a) {
    l[a].omega = robot.omega();
    if (!l[a].active) continue;
    l[a].swing = true;
    l[a].swing_offset = ul(a) > 0 ? rel(a) : -rel(a);
    l[a].speed = settings.swing_max_speed;
    l[a].age = state.swing_age;
  }
}

/// The products P_k of a timing vector.
std::vector<double> products(double omega, const std::vector<double>& dt) {
  std::vector<double> p(dt.size());
  double acc = 1.0;
  for (std::size_t k = 0; k < dt.size(); ++k) p[k] = acc *= std::exp(-omega * dt[k]);
  return p;
}

/// max over Δt_1 ∈ w1 of e^{−ωΔt_1} (W(Δt_1) + v2), W = cx ℓ_{x,1} + cy ℓ_{y,1}: concave and
/// piecewise linear (kinks where each axis's swing reach meets its step box), so on each linear
/// piece W = W(a) + B (t − a) the function's derivative e^{−ωt}(B − ω(W + v2)) changes sign once:
/// the maximum is at the piece's ends or at t = a + (B/ω − W(a) − v2)/B, clamped. Exact.
double best_first_step(const std::array<AxisLine, 2>& l, double cx, double cy, double v2,
                       double omega, const StepTimingWindow& w1) {
  auto weight = [&](double t) { return cx * l[0].first_reach(t) + cy * l[1].first_reach(t); };
  auto value = [&](double t) { return std::exp(-omega * t) * (weight(t) + v2); };
  std::array<double, 4> cuts{w1.min, std::clamp(l[0].kink(), w1.min, w1.max),
                             std::clamp(l[1].kink(), w1.min, w1.max), w1.max};
  std::sort(cuts.begin(), cuts.end());
  double best_t = w1.min, best = value(w1.min);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    double t = b;
    if (b > a) {
      const double slope = (weight(b) - weight(a)) / (b - a);
      if (slope > 0.0) t = std::clamp(a + (slope / omega - weight(a) - v2) / slope, a, b);
    }
    for (double c : {t, b})
      if (value(c) > best) best = value(c), best_t = c;
  }
  return best_t;
}

/// The inner maximum of the dual: max over the timing of λ J_x + (1 − λ) J_y, and its timing.
/// Stages k ≥ 2 by max_timed_sum(); the first by best_first_step() when the swing reach applies.
TimedSum combined_max(const std::array<AxisLine, 2>& l, double lambda, double omega,
                      const std::vector<StepTimingWindow>& windows) {
  const double cx = lambda * l[0].gain, cy = (1.0 - lambda) * l[1].gain;
  std::vector<double> w(windows.size());
  for (std::size_t k = 0; k < w.size(); ++k) w[k] = cx * l[0].reach[k] + cy * l[1].reach[k];
  TimedSum t;
  if (w.empty() || !(l[0].swing || l[1].swing)) {
    t = max_timed_sum(omega, w, windows);
  } else {
    const TimedSum tail =
        max_timed_sum(omega, std::vector<double>(w.begin() + 1, w.end()),
                      std::vector<StepTimingWindow>(windows.begin() + 1, windows.end()));
    const double dt1 = best_first_step(l, cx, cy, tail.value, omega, windows[0]);
    t.dt.assign(1, dt1);
    t.dt.insert(t.dt.end(), tail.dt.begin(), tail.dt.end());
    t.value = std::exp(-omega * dt1) *
              (cx * l[0].first_reach(dt1) + cy * l[1].first_reach(dt1) + tail.value);
  }
  t.value += cx * l[0].base + cy * l[1].base;
  return t;
}

/// The primal timing at the dual optimum λ*: on the segment (in P) between the inner maximisers
/// on either side of λ*, where the two axes' bounds cross (or the better end).
std::vector<double> primal_products(const std::array<AxisLine, 2>& l, double lambda, double omega,
                                    const std::vector<StepTimingWindow>& windows) {
  const std::vector<double> pa =
      products(omega, combined_max(l, std::max(0.0, lambda - 1e-7), omega, windows).dt);
  const std::vector<double> pb =
      products(omega, combined_max(l, std::min(1.0, lambda + 1e-7), omega, windows).dt);
  const double ha = l[0].at(pa) - l[1].at(pa), hb = l[0].at(pb) - l[1].at(pb);
  double theta = std::min(l[0].at(pa), l[1].at(pa)) >= std::min(l[0].at(pb), l[1].at(pb)) ? 0 : 1;
  if ((ha < 0) != (hb < 0) && ha != hb) theta = ha / (ha - hb);
  std::vector<double> p(pa.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = (1.0 - theta) * pa[k] + theta * pb[k];
  return p;
}

/// The timing vector of products P (Δt_k = −ln(P_k / P_{k−1}) / ω).
std::vector<double> timing_of(double omega, const std::vector<double>& p) {
  std::vector<double> dt(p.size());
  double prev = 1.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    dt[k] = -std::log(p[k] / prev) / omega;
    prev = p[k];
  }
  return dt;
}

}  // namespace

FreeTimingBound free_timing_push_bound(const WalkingControllerSettings& settings,
                                       const RobotDescription& robot, double mass,
                                       const PushState& state, const Vec2& u, double push_duration,
                                       int steps, const StepTimingLimits& limits) {
  require_finite("direction.x", u.x());
  require_finite("direction.y", u.y());
  require_nonnegative("min_duration", limits.min_duration);
  require_finite("max_duration", limits.max_duration);
  if (limits.max_duration < limits.min_duration)
    fail_field("max_duration", format_number(limits.max_duration),
               ">= min_duration (" + format_number(limits.min_duration) + ")");
  require_int_range("steps", steps, 0, 1000);
  std::array<AxisLine, 2> l = axis_lines(settings, robot, mass, state, u, push_duration, steps);
  if (state.swing_known && steps >= 1) add_swing_reach(l, settings, robot, state, u);
  std::vector<StepTimingWindow> windows =
      step_timing_windows(limits, state.time_left, settings.step_duration, steps);
  if (state.swing_known && limits.current_step_by_reach && limits.free_steps >= 1 && steps >= 1)
    windows[0].min = 0.0;
  const double omega = robot.omega();
  // One axis only (u along a stance-frame axis): its own greedy maximum; else the dual's λ.
  double lo = l[1].active ? 0.0 : 1.0, hi = l[0].active ? 1.0 : 0.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {  // golden section: φ(λ) is convex
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (combined_max(l, a, omega, windows).value <= combined_max(l, b, omega, windows).value)
      hi = b;
    else
      lo = a;
  }
  const double lambda = 0.5 * (lo + hi);
  FreeTimingBound fb;
  fb.impulse = combined_max(l, lambda, omega, windows).value;
  const bool both = l[0].active && l[1].active;
  const std::vector<double> p = both ? primal_products(l, lambda, omega, windows)
                                     : products(omega, combined_max(l, lambda, omega, windows).dt);
  fb.dt = timing_of(omega, p);
  fb.time_left = fb.dt.empty() ? std::max(0.0, state.time_left) : fb.dt[0];
  fb.reached = std::min(l[0].active ? l[0].at(p) : INFINITY, l[1].active ? l[1].at(p) : INFINITY);
  return fb;
}

}  // namespace cpwalk
