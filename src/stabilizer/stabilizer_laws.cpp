// The stabilizer's laws, one class or function each (stabilizer/stabilizer.hpp,
// docs/stabilizer.md).

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"
#include "cpwalk/stabilizer/stabilizer.hpp"

namespace cpwalk {

namespace {

// The polygon `local` (sole frame) placed at `pose` (world); no heap.
Polygon2 place(const Polygon2& local, const Pose2& pose) {
  Polygon2 out;
  out.count = local.count;
  const Mat2 r = rotation2(pose.yaw);
  for (int i = 0; i < local.count; ++i) out.v[i] = r * local.v[i] + pose.position();
  return out;
}

Vec2 closest_or_self(const Polygon2& poly, const Vec2& p) {
  return poly.count >= 3 ? closest_point(poly, p) : p;
}

}  // namespace

Polygon2 shrink_polygon(const Polygon2& poly, double margin) {
  const int n = poly.count;
  if (n < 3) throw ConfigError("shrink_polygon: expected a polygon of at least 3 vertices");
  // Edge i (v_i → v_{i+1}, counter-clockwise) moved inwards: n_iᵀ x = n_iᵀ v_i + margin, with
  // n_i its inward normal; vertex i of the result is where edges i − 1 and i meet.
  std::array<Vec2, Polygon2::kMaxVertices> nrm{};
  std::array<double, Polygon2::kMaxVertices> off{};
  for (int i = 0; i < n; ++i) {
    const Vec2 e = poly.v[(i + 1) % n] - poly.v[i];
    nrm[i] = Vec2(-e.y(), e.x()).normalized();
    off[i] = nrm[i].dot(poly.v[i]) + margin;
  }
  Polygon2 out;
  out.count = n;
  for (int i = 0; i < n; ++i) {
    const int p = (i + n - 1) % n;
    Mat2 a;
    a << nrm[p].x(), nrm[p].y(), nrm[i].x(), nrm[i].y();
    out.v[i] = a.inverse() * Vec2(off[p], off[i]);
  }
  const Vec2 c = centroid(poly);
  for (int i = 0; i < n; ++i)
    if (!out.v[i].allFinite() || nrm[i].dot(c) < off[i])
      fail_field("zmp_margin", format_number(margin), "a margin that leaves the sole non-empty");
  return out;
}

double leaky_integrate(double x, double u, double dt, double leak_time, double limit) {
  return std::clamp(std::exp(-dt / leak_time) * x + dt * u, -limit, limit);
}

// ---- law 1: DCM tracking ----
DcmTracker::DcmTracker(const StabilizerSettings& s, double omega, double period)
    : kp_(s.dcm_gain),
      ki_(s.dcm_integral_gain),
      limit_(s.dcm_integral_limit),
      leak_(s.dcm_integral_leak),
      dt_(period) {
  (void)omega;  // the law is stated in ZMP units; ω enters through the error's decay rate only
}

DcmTracker::Output DcmTracker::update(const Vec2& zmp_ff, const Vec2& cp_error,
                                      const Polygon2& polygon) {
  Output o;
  o.cp_error = cp_error;
  // Kajita 2010 / Caron 2019: p_d = p_ff + k_p e + k_i ∫e (e = ξ − ξ_ref).
  o.zmp_feedback = zmp_ff + kp_ * cp_error + ki_ * integral_;
  o.zmp_desired = closest_or_self(polygon, o.zmp_feedback);
  o.saturated = (o.zmp_desired - o.zmp_feedback).squaredNorm() > 1e-18;
  // Anti-windup: integrate only while the ZMP is realisable; always leak.
  const Vec2 u = o.saturated ? Vec2::Zero() : cp_error;
  for (int k = 0; k < 2; ++k)
    integral_[k] = leaky_integrate(integral_[k], u[k], dt_, leak_, limit_);
  return o;
}

// ---- law 2: wrench distribution ----
WrenchDistribution distribute_wrench(const Vec2& zmp, const Pose2& left, const Pose2& right,
                                     const Polygon2& sole, Support support) {
  WrenchDistribution w;
  const Polygon2 pl = place(sole, left), pr = place(sole, right);
  const Vec2 l = left.position(), r = right.position();
  if (support != Support::kDouble) {
    const bool on_left = support == Support::kLeft;
    w.right_fraction = on_left ? 0.0 : 1.0;
    w.left_cop = on_left ? closest_or_self(pl, zmp) : l;
    w.right_cop = on_left ? r : closest_or_self(pr, zmp);
    return w;
  }
  // α: the ZMP's position along the segment between the sole centres (Kajita 2010 Sec. III-B).
  const Vec2 d = r - l;
  const double len2 = d.squaredNorm();
  const double alpha = len2 > 1e-12 ? std::clamp(d.dot(zmp - l) / len2, 0.0, 1.0) : 0.5;
  const Vec2 residual = zmp - (l + alpha * d);
  w.right_fraction = alpha;
  w.left_cop = closest_or_self(pl, l + residual);
  w.right_cop = closest_or_self(pr, r + residual);
  return w;
}

// ---- law 3: foot CoP (ankle) admittance ----
AnkleAdmittance::AnkleAdmittance(const StabilizerSettings& s, double period)
    : a_(s.ankle_admittance), leak_(s.ankle_leak), limit_(s.ankle_limit), dt_(period) {}

const Vec2& AnkleAdmittance::update(const Vec2& cop_desired, const Vec2& cop_measured,
                                    double normal_force) {
  // τ = (f c_y, −f c_x): τ_d − τ_m = f (Δc_y, −Δc_x), Δc = c_d − c_m. Δθ̇ = −A (τ_d − τ_m):
  // a CoP wanted further forward pitches the toes down (+pitch), further left lowers the left
  // edge (−roll) — the sole pushes harder where the CoP should go (Caron 2019 eq. 15).
  const Vec2 dc = cop_desired - cop_measured;
  const Vec2 torque_error(normal_force * dc.y(), -normal_force * dc.x());
  for (int k = 0; k < 2; ++k)
    offset_[k] = leaky_integrate(offset_[k], -a_ * torque_error[k], dt_, leak_, limit_);
  return offset_;
}

const Vec2& AnkleAdmittance::relax() {
  for (int k = 0; k < 2; ++k) offset_[k] = leaky_integrate(offset_[k], 0.0, dt_, leak_, limit_);
  return offset_;
}

// ---- law 4: foot force difference control ----
ForceDifferenceControl::ForceDifferenceControl(const StabilizerSettings& s, double period)
    : k_(s.force_difference_gain),
      leak_(s.force_difference_leak),
      limit_(s.force_difference_limit),
      dt_(period) {}

double ForceDifferenceControl::update(double difference_measured, double difference_desired) {
  // Kajita 2010 eq. 27: ż = K (Δf_m − Δf_d) − z/T; the sole that carries too much rises.
  z_ = leaky_integrate(z_, k_ * (difference_measured - difference_desired), dt_, leak_, limit_);
  return z_;
}

double ForceDifferenceControl::relax() {
  z_ = leaky_integrate(z_, 0.0, dt_, leak_, limit_);
  return z_;
}

// ---- law 5: CoM admittance ----
ComAdmittance::ComAdmittance(const StabilizerSettings& s, double period)
    : a_(s.com_admittance), leak_(s.com_leak), limit_(s.com_limit), dt_(period) {}

const Vec2& ComAdmittance::update(const Vec2& zmp_measured, const Vec2& zmp_desired) {
  // p = c − c̈/ω²: a measured ZMP ahead of the desired one asks for more forward acceleration,
  // so the CoM target moves forward (Caron 2019 eq. 19, first-order form).
  const Vec2 u = a_ * (zmp_measured - zmp_desired);
  for (int k = 0; k < 2; ++k) offset_[k] = leaky_integrate(offset_[k], u[k], dt_, leak_, limit_);
  return offset_;
}

const Vec2& ComAdmittance::relax() {
  for (int k = 0; k < 2; ++k) offset_[k] = leaky_integrate(offset_[k], 0.0, dt_, leak_, limit_);
  return offset_;
}

// ---- law 6: contact events ----
ContactMonitor::ContactMonitor(const ContactMonitorSettings& s, double period)
    : s_(s), dt_(period) {
  reset();
}

void ContactMonitor::reset() {
  ev_ = ContactEvents{};
  ev_.left_contact = ev_.right_contact = true;
}

const ContactEvents& ContactMonitor::update(double t, double left_force, double right_force,
                                            double planned_touchdown) {
  const auto next = [&](bool was, double f) {
    if (!std::isfinite(f)) f = 0.0;
    return was ? f >= s_.off_force : f > s_.on_force;  // hysteresis
  };
  const bool l = next(ev_.left_contact, left_force), r = next(ev_.right_contact, right_force);
  ev_.touchdown = (l && !ev_.left_contact) || (r && !ev_.right_contact);
  ev_.touchdown_in_window = ev_.touchdown && std::isfinite(planned_touchdown) &&
                            std::abs(t - planned_touchdown) <= s_.touchdown_window;
  ev_.left_contact = l;
  ev_.right_contact = r;
  ev_.unloaded_time = (l || r) ? 0.0 : ev_.unloaded_time + dt_;
  ev_.contact_lost = !l && !r && ev_.unloaded_time >= s_.loss_time - 1e-12;
  return ev_;
}

}  // namespace cpwalk
