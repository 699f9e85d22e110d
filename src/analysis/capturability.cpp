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
  const double wt = omega * push_duration;
  const double spread = wt > 1e-9 ? wt / (1.0 - std::exp(-wt)) : 1.0;
  pb.impulse = mass * omega * (pb.capturable_offset - pb.cp_offset) * spread;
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

namespace {

/// J_a / |u_a| per stance-frame axis a (push_bound()'s candidates); +∞ where u_a ≈ 0.
std::array<double, 2> axis_impulses(const WalkingControllerSettings& settings,
                                    const RobotDescription& robot, double mass,
                                    const PushState& state, const Vec2& u, double push_duration,
                                    int steps) {
  const Mat2 R = rotation2(state.stance.yaw);
  const Vec2 ul = R.transpose() * u;
  std::array<double, 2> j{std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity()};
  for (int a = 0; a < 2; ++a) {
    if (std::abs(ul(a)) < 1e-9) continue;
    const Vec2 e = R.col(a) * (ul(a) > 0 ? 1.0 : -1.0);
    j[a] = directional_bound(settings, robot, mass, state, e, push_duration, steps).impulse /
           std::abs(ul(a));
  }
  return j;
}

}  // namespace

FreeTimingBound free_timing_push_bound(const WalkingControllerSettings& settings,
                                       const RobotDescription& robot, double mass,
                                       const PushState& state, const Vec2& u, double push_duration,
                                       int steps, double earliest, double latest) {
  require_finite("direction.x", u.x());
  require_finite("direction.y", u.y());
  require_finite("earliest", earliest);
  require_finite("latest", latest);
  if (latest < earliest)
    fail_field("latest", format_number(latest), ">= earliest (" + format_number(earliest) + ")");
  const double t0 = std::max(0.0, state.time_left + earliest);
  const double t1 = std::max(t0, state.time_left + latest);
  auto at = [&](double t) {
    PushState s = state;
    s.time_left = t;
    return axis_impulses(settings, robot, mass, s, u, push_duration, steps);
  };
  FreeTimingBound best{-std::numeric_limits<double>::infinity(), t0};
  auto consider = [&best](double t, const std::array<double, 2>& j) {
    const double v = std::min(j[0], j[1]);
    if (v > best.impulse) best = {v, t};
  };
  const std::array<double, 2> j0 = at(t0), j1 = at(t1);
  consider(t0, j0);
  consider(t1, j1);
  // The axes' bounds are monotone in Δt_1, so is their difference: one crossing at most.
  const double g0 = j0[0] - j0[1], g1 = j1[0] - j1[1];
  if (std::isfinite(g0) && std::isfinite(g1) && (g0 < 0) != (g1 < 0)) {
    double lo = t0, hi = t1;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      const std::array<double, 2> j = at(mid);
      ((j[0] - j[1] < 0) == (g0 < 0) ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi);
    consider(t, at(t));
  }
  return best;
}

}  // namespace cpwalk
