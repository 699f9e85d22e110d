#include "cpwalk/gait/swing_foot.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {
namespace {

constexpr int kClearanceSamples = 12;  // interior samples of the remaining path (eq. S2)
constexpr int kDetourIterations = 4;   // amplitude corrections of the detour
constexpr double kMaxDetour = 0.1;     // m, the largest lateral detour
constexpr double kMinBump = 0.25;      // floor of b(s) in the amplitude correction

double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double l2 = e.squaredNorm();
  const double u = l2 > 0.0 ? std::clamp((p - a).dot(e) / l2, 0.0, 1.0) : 0.0;
  return (p - a - u * e).norm();
}

// Largest separation of q's vertices beyond p's edge lines (outward normals of CCW p).
double max_separation(const Vec2* p, int np, const Vec2* q, int nq) {
  double best = -kInf;
  for (int i = 0; i < np; ++i) {
    const Vec2 e = p[(i + 1) % np] - p[i];
    const double len = e.norm();
    if (!(len > 0.0)) continue;
    const Vec2 n(e.y() / len, -e.x() / len);
    double sep = kInf;
    for (int k = 0; k < nq; ++k) sep = std::min(sep, n.dot(q[k] - p[i]));
    best = std::max(best, sep);
  }
  return best;
}

// A lower bound of the clearance: the gap between the two soles' extents along the stance
// sole's axes (a separating-axis test along x and y), cheap to evaluate for every sample.
double axis_gap(const SwingKeepOut& k, const Pose2& swing) {
  const Mat2 Rt = rotation2(k.stance.yaw).transpose();
  const Vec2 rel = Rt * (swing.position() - k.stance.position());
  const Mat2 R = rotation2(swing.yaw - k.stance.yaw);
  Vec2 slo(kInf, kInf), shi(-kInf, -kInf), wlo(kInf, kInf), whi(-kInf, -kInf);
  for (int i = 0; i < k.count; ++i) {
    const Vec2 w = rel + R * k.sole[i];
    slo = slo.cwiseMin(k.sole[i]);
    shi = shi.cwiseMax(k.sole[i]);
    wlo = wlo.cwiseMin(w);
    whi = whi.cwiseMax(w);
  }
  return std::max({wlo.x() - shi.x(), slo.x() - whi.x(), wlo.y() - shi.y(), slo.y() - whi.y()});
}

}  // namespace

double convex_distance(const Vec2* a, int na, const Vec2* b, int nb) {
  const double sep = std::max(max_separation(a, na, b, nb), max_separation(b, nb, a, na));
  if (!(sep > 0.0)) return sep;
  double d = kInf;  // disjoint: the nearest vertex–edge pair
  for (int i = 0; i < na; ++i)
    for (int k = 0; k < nb; ++k) {
      d = std::min(d, point_segment(a[i], b[k], b[(k + 1) % nb]));
      d = std::min(d, point_segment(b[k], a[i], a[(i + 1) % na]));
    }
  return d;
}

double sole_clearance(const SwingKeepOut& k, const Pose2& swing) {
  std::array<Vec2, SwingKeepOut::kMaxVertices> st, sw;
  const Mat2 Rs = rotation2(k.stance.yaw), Rw = rotation2(swing.yaw);
  for (int i = 0; i < k.count; ++i) {
    st[i] = k.stance.position() + Rs * k.sole[i];
    sw[i] = swing.position() + Rw * k.sole[i];
  }
  return convex_distance(st.data(), k.count, sw.data(), k.count);
}

Vec3 Quintic::evaluate(double t) const {
  t = std::clamp(t, 0.0, std::max(duration, 0.0));
  const double p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  const double v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
  const double a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
  return {p, v, a};
}

double Quintic::value(double t) const {
  t = std::clamp(t, 0.0, std::max(duration, 0.0));
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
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
  t_warp_ = kInf;
  profile_duration_ = step_duration;
  detour_ = 0.0;
  x_ = Quintic::between(lift_off.x, 0, 0, lift_off.x, 0, 0, step_duration);
  y_ = Quintic::between(lift_off.y, 0, 0, lift_off.y, 0, 0, step_duration);
  yaw_ = Quintic::between(lift_off.yaw, 0, 0, lift_off.yaw, 0, 0, step_duration);
}

void SwingFootTrajectory::replan(double t, const Pose2& landing, const SwingKeepOut* keep_out) {
  const double left = t_end() - t;
  Vec3 sx = x_.evaluate(t - t_plan_), sy = y_.evaluate(t - t_plan_);
  const Vec3 sa = yaw_.evaluate(t - t_plan_);
  if (detour_ != 0.0) {  // the state includes the current detour: the new path continues it
    const Vec3 b = detour_ * bump(t);
    sx += detour_dir_.x() * b;
    sy += detour_dir_.y() * b;
  }
  // Unwrap the target yaw next to the current one.
  const double target_yaw = sa(0) + wrap_angle(landing.yaw - sa(0));
  x_ = Quintic::between(sx(0), sx(1), sx(2), landing.x, 0, 0, left);
  y_ = Quintic::between(sy(0), sy(1), sy(2), landing.y, 0, 0, left);
  yaw_ = Quintic::between(sa(0), sa(1), sa(2), target_yaw, 0, 0, left);
  t_plan_ = t;
  landing_ = landing;
  detour_ = 0.0;
  if (keep_out != nullptr) plan_detour(t, *keep_out);
}

Vec3 SwingFootTrajectory::bump(double t) const {
  // b(s) = 64 s³(1−s)³, s = (t − t_detour) / D (eq. S2), and its time derivatives.
  const double D = detour_duration_;
  const double u = D > 0.0 ? (t - t_detour_) / D : 0.0;
  if (!(u > 0.0 && u < 1.0)) return Vec3::Zero();
  const double v = 1.0 - u;
  return {64.0 * u * u * u * v * v * v, 192.0 * u * u * v * v * (v - u) / D,
          384.0 * u * v * ((v - u) * (v - u) - u * v) / (D * D)};
}

double SwingFootTrajectory::min_clearance(const SwingKeepOut& k, int& worst) const {
  double best = kInf;
  worst = 0;
  for (int j = 0; j < kClearanceSamples; ++j) {
    const double t = t_detour_ + detour_duration_ * (j + 1.0) / (kClearanceSamples + 1.0);
    const Pose2 p = ground_pose(t);
    // Exact (S1) only where the cheap lower bound does not already show the margin.
    const double gap = axis_gap(k, p);
    const double c = gap >= k.margin ? gap : sole_clearance(k, p);
    if (c < best) {
      best = c;
      worst = j;
    }
  }
  return best;
}

void SwingFootTrajectory::plan_detour(double t, const SwingKeepOut& k) {
  // Eq. (S2): the smallest d (few corrections, capped) for which the sampled path keeps the
  // margin; n points from the stance sole towards the landing's side of it.
  t_detour_ = t;
  detour_duration_ = t_end() - t;
  if (!(detour_duration_ > 1e-9) || k.count < 3 || k.count > SwingKeepOut::kMaxVertices) return;
  const Mat2 R = rotation2(k.stance.yaw);
  const Vec2 rel = R.transpose() * (landing_.position() - k.stance.position());
  detour_dir_ = R * Vec2(0.0, rel.y() >= 0.0 ? 1.0 : -1.0);
  double d = 0.0;
  for (int it = 0; it < kDetourIterations; ++it) {
    int j = 0;
    const double c = min_clearance(k, j);
    if (!(c < k.margin) || !std::isfinite(c)) break;
    const double u = (j + 1.0) / (kClearanceSamples + 1.0);
    const double b = 64.0 * std::pow(u * (1.0 - u), 3);
    d = std::min(d + (k.margin - c) / std::max(b, kMinBump), kMaxDetour);
    detour_ = d;
  }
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

void SwingFootTrajectory::retime(double t, double t_end_new) {
  if (!(t < t_end()) || !(t_end_new > t) || std::abs(t_end_new - t_end()) < 1e-12) return;
  const double tau = std::clamp(
      t >= t_warp_ ? tau_warp_ + (t - t_warp_) * warp_rate_ : t - t_start_, 0.0, profile_duration_);
  t_warp_ = t;
  tau_warp_ = tau;
  warp_rate_ = (profile_duration_ - tau) / (t_end_new - t);
  step_duration_ = t_end_new - t_start_;
}

Vec3 SwingFootTrajectory::height(double t) const {
  if (t >= t_descent_) {
    // The descent from a foot already on its way down undershoots the ground slightly (by about
    // 0.03 mm for one cycle from 0.04 s before touch-down): the foot skims the ground instead.
    const Vec3 z = t >= t_end() ? Vec3::Zero() : z_descent_.evaluate(t - t_descent_);
    return z(0) > 0.0 ? z : Vec3::Zero();
  }
  if (t >= t_warp_) {  // retime(): the profile at the rate that ends it at t_end()
    const double k = warp_rate_;
    const Vec3 z = height_profile(tau_warp_ + (t - t_warp_) * k, profile_duration_, apex_);
    return {z(0), z(1) * k, z(2) * k * k};
  }
  return height_profile(t - t_start_, profile_duration_, apex_);
}

Pose2 SwingFootTrajectory::ground_pose(double t) const {
  // The same arithmetic as evaluate(t)'s position and yaw (min_clearance needs no more: the
  // height profile builds two quintics an evaluation).
  Pose2 p{x_.value(t - t_plan_), y_.value(t - t_plan_), yaw_.value(t - t_plan_)};
  if (detour_ != 0.0) {  // eq. (S2): b(s) = 64 s³(1−s)³ (bump)
    const double D = detour_duration_;
    const double u = D > 0.0 ? (t - t_detour_) / D : 0.0;
    const double v = 1.0 - u;
    const double b = (u > 0.0 && u < 1.0) ? detour_ * (64.0 * u * u * u * v * v * v) : 0.0;
    p.x += b * detour_dir_.x();
    p.y += b * detour_dir_.y();
  }
  return p;
}

SwingFootState SwingFootTrajectory::evaluate(double t) const {
  SwingFootState s;
  const Vec3 sx = x_.evaluate(t - t_plan_), sy = y_.evaluate(t - t_plan_),
             sa = yaw_.evaluate(t - t_plan_);
  const Vec3 sz = height(t);
  s.position = {sx(0), sy(0), sz(0)};
  s.velocity = {sx(1), sy(1), sz(1)};
  s.acceleration = {sx(2), sy(2), sz(2)};
  if (detour_ != 0.0) {  // eq. (S2)
    const Vec3 b = detour_ * bump(t);
    s.position.head<2>() += b(0) * detour_dir_;
    s.velocity.head<2>() += b(1) * detour_dir_;
    s.acceleration.head<2>() += b(2) * detour_dir_;
  }
  s.yaw = sa(0);
  s.yaw_rate = sa(1);
  s.yaw_acc = sa(2);
  return s;
}

}  // namespace cpwalk
