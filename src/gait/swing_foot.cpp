#include "cpwalk/gait/swing_foot.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {

Vec3 Quintic::evaluate(double t) const {
  t = std::clamp(t, 0.0, std::max(duration, 0.0));
  const double p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  const double v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
  const double a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
  return {p, v, a};
}

Quintic Quintic::between(double p0, double v0, double a0, double p1, double v1, double a1,
                         double T) {
  Quintic q;
  q.duration = T;
  if (!(T > 1e-9)) {
    q.c[0] = p1;
    q.duration = 0.0;
    return q;
  }
  // Standard boundary-value solution of the quintic.
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double h = p1 - p0;
  q.c[0] = p0;
  q.c[1] = v0;
  q.c[2] = 0.5 * a0;
  q.c[3] = (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
  q.c[4] = (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4);
  q.c[5] = (12 * h - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T5);
  return q;
}

void SwingFootTrajectory::start(const Pose2& lift_off, double step_duration, double apex,
                                double t_start) {
  t_start_ = t_start;
  t_plan_ = t_start;
  step_duration_ = step_duration;
  apex_ = apex;
  landing_ = lift_off;
  t_descent_ = kInf;
  profile_duration_ = step_duration;
  x_ = Quintic::between(lift_off.x, 0, 0, lift_off.x, 0, 0, step_duration);
  y_ = Quintic::between(lift_off.y, 0, 0, lift_off.y, 0, 0, step_duration);
  yaw_ = Quintic::between(lift_off.yaw, 0, 0, lift_off.yaw, 0, 0, step_duration);
}

void SwingFootTrajectory::replan(double t, const Pose2& landing) {
  const double left = t_end() - t;
  const Vec3 sx = x_.evaluate(t - t_plan_), sy = y_.evaluate(t - t_plan_),
             sa = yaw_.evaluate(t - t_plan_);
  // Unwrap the target yaw next to the current one.
  const double target_yaw = sa(0) + wrap_angle(landing.yaw - sa(0));
  x_ = Quintic::between(sx(0), sx(1), sx(2), landing.x, 0, 0, left);
  y_ = Quintic::between(sy(0), sy(1), sy(2), landing.y, 0, 0, left);
  yaw_ = Quintic::between(sa(0), sa(1), sa(2), target_yaw, 0, 0, left);
  t_plan_ = t;
  landing_ = landing;
}

Vec3 SwingFootTrajectory::height_profile(double tau, double Tsp, double apex) {
  const double half = 0.5 * Tsp;
  if (tau <= 0.0 || tau >= Tsp) return Vec3::Zero();
  const Quintic up = Quintic::between(0, 0, 0, apex, 0, 0, half);
  if (tau <= half) return up.evaluate(tau);
  const Quintic down = Quintic::between(apex, 0, 0, 0, 0, 0, half);
  return down.evaluate(tau - half);
}

void SwingFootTrajectory::extend(double t, double extra) {
  if (!(extra > 0.0) || !(t < t_end())) return;
  const Vec3 z = height(t);
  step_duration_ += extra;
  z_descent_ = Quintic::between(z(0), z(1), z(2), 0.0, 0.0, 0.0, t_end() - t);
  t_descent_ = t;
}

Vec3 SwingFootTrajectory::height(double t) const {
  if (t >= t_descent_) {
    // The descent from a foot already on its way down undershoots the ground slightly (by about
    // 0.03 mm for one cycle from 0.04 s before touch-down): the foot skims the ground instead.
    const Vec3 z = t >= t_end() ? Vec3::Zero() : z_descent_.evaluate(t - t_descent_);
    return z(0) > 0.0 ? z : Vec3::Zero();
  }
  return height_profile(t - t_start_, profile_duration_, apex_);
}

SwingFootState SwingFootTrajectory::evaluate(double t) const {
  SwingFootState s;
  const Vec3 sx = x_.evaluate(t - t_plan_), sy = y_.evaluate(t - t_plan_),
             sa = yaw_.evaluate(t - t_plan_);
  const Vec3 sz = height(t);
  s.position = {sx(0), sy(0), sz(0)};
  s.velocity = {sx(1), sy(1), sz(1)};
  s.acceleration = {sx(2), sy(2), sz(2)};
  s.yaw = sa(0);
  s.yaw_rate = sa(1);
  s.yaw_acc = sa(2);
  return s;
}

}  // namespace cpwalk
