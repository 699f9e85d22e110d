#include "cpwalk/control/compensator.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

double dead_zone(double x, double w) {
  if (std::abs(x) <= w) return 0.0;
  return x > 0 ? x - w : x + w;
}

Vec2 felt_zmp_error(const Vec2& cop_mean, const Vec2& cp_start, const Vec2& cp_end, double omega,
                    double period) {
  const double e = std::exp(omega * period);
  return cop_mean - (cp_end - e * cp_start) / (1.0 - e);
}

Vec2 felt_force(double mass, const Vec2& com_velocity_start, const Vec2& com_velocity_end,
                const Vec2& contact_force_mean, double period) {
  return mass * (com_velocity_end - com_velocity_start) / period - contact_force_mean;
}

namespace {
VelocityCommand saturate(const Vec3& v, const VelocityLimits& l) {
  return {std::clamp(v.x(), -l.vx, l.vx), std::clamp(v.y(), -l.vy, l.vy),
          std::clamp(v.z(), -l.wz, l.wz)};
}
}  // namespace

Compensator::Compensator(const CompensatorSettings& s, const VelocityLimits& limits, double mass,
                         double omega, double period)
    : s_(s), limits_(limits) {
  s.validate();
  require_positive("mass", mass);
  require_positive("omega", omega);
  require_positive("period", period);
  force_per_zmp_ = mass * omega * omega;
  // Exact discretisation of v̇ = −a v + b u with u held over the period.
  ax_ = std::exp(-s.rate * period);
  bx_ = (1.0 - ax_) * s.gain / s.rate;
  ay_ = std::exp(-s.yaw_rate * period);
  by_ = (1.0 - ay_) * s.yaw_gain / s.yaw_rate;
  const int n = std::max(1, static_cast<int>(std::lround(s.average_time / period)));
  window_.assign(n, Vec3::Zero());
}

void Compensator::reset() {
  state_.setZero();
  std::fill(window_.begin(), window_.end(), Vec3::Zero());
  window_sum_.setZero();
  window_head_ = window_count_ = 0;
}

VelocityCommand Compensator::update(double t, const Vec2& zmp_error, double moment_error) {
  const bool finite =
      std::isfinite(zmp_error.x()) && std::isfinite(zmp_error.y()) && std::isfinite(moment_error);
  // The moving average runs before the loop is closed too, so that it is full when it closes.
  Vec3 u = window_count_ > 0 ? Vec3(window_sum_ / window_count_) : Vec3::Zero();
  if (finite) {
    const Vec3 in(force_per_zmp_ * zmp_error.x(), force_per_zmp_ * zmp_error.y(), moment_error);
    const int n = static_cast<int>(window_.size());
    if (window_count_ == n) window_sum_ -= window_[window_head_];
    window_[window_head_] = in;
    window_sum_ += in;
    window_head_ = (window_head_ + 1) % n;
    window_count_ = std::min(window_count_ + 1, n);
    u = window_sum_ / window_count_;
  }
  if (!(t >= s_.enable_time)) {
    state_.setZero();
    return {};
  }
  if (finite) {
    state_.x() = ax_ * state_.x() + bx_ * u.x();
    state_.y() = ax_ * state_.y() + bx_ * u.y();
    state_.z() = ay_ * state_.z() + by_ * u.z();
  }
  const Vec3 dz(dead_zone(state_.x(), s_.dead_zone), dead_zone(state_.y(), s_.dead_zone),
                dead_zone(state_.z(), s_.yaw_dead_zone));
  return saturate(dz, limits_);
}

Admittance::Admittance(const AdmittanceSettings& s, const VelocityLimits& limits, double period)
    : s_(s), limits_(limits), T_(period) {
  s.validate();
  require_positive("period", period);
}

void Admittance::reset() {
  v_.setZero();
  x_.setZero();
}

VelocityCommand Admittance::update(const Vec2& force, double torque) {
  if (std::isfinite(force.x()) && std::isfinite(force.y()) && std::isfinite(torque)) {
    const double f[3] = {force.x(), force.y(), torque};
    const double m[3] = {s_.mass, s_.mass, s_.inertia};
    const double d[3] = {s_.damping, s_.damping, s_.yaw_damping};
    const double k[3] = {s_.stiffness, s_.stiffness, s_.yaw_stiffness};
    for (int i = 0; i < 3; ++i) {
      if (k[i] == 0.0) {
        // Exact: v̇ = (F − D v)/M with F held over the period.
        const double e = std::exp(-d[i] / m[i] * T_);
        v_(i) = e * v_(i) + (1.0 - e) * f[i] / d[i];
        x_(i) += v_(i) * T_;
      } else {
        // Semi-implicit (symplectic) Euler in 10 sub-steps: stable for the stiffness ranges of
        // an admittance (ω_n T ≪ 1).
        const double h = T_ / 10.0;
        for (int n = 0; n < 10; ++n) {
          v_(i) += h * (f[i] - d[i] * v_(i) - k[i] * x_(i)) / m[i];
          x_(i) += h * v_(i);
        }
      }
    }
  }
  const Vec3 dz(dead_zone(v_.x(), s_.dead_zone), dead_zone(v_.y(), s_.dead_zone),
                dead_zone(v_.z(), s_.yaw_dead_zone));
  return saturate(dz, limits_);
}

}  // namespace cpwalk
