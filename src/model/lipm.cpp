#include "cpwalk/model/lipm.hpp"

#include <cmath>

namespace cpwalk {

LipmDiscrete discretize_lipm(double omega, double T) {
  LipmDiscrete d;
  d.omega = omega;
  d.T = T;
  const double ep = std::exp(omega * T), em = std::exp(-omega * T);
  // eq. (3)
  d.A << em, 0.5 * ep * (1.0 - em * em), 0.0, ep;
  d.B << 1.0 - 0.5 * ep * (1.0 + em * em), 1.0 - ep;
  return d;
}

LipmPlanarState lipm_step(const LipmDiscrete& lipm, const Vec2& com, const Vec2& cp,
                          const Vec2& zmp) {
  LipmPlanarState next;
  for (int h = 0; h < 2; ++h) {
    const Vec2 x1 = lipm.A * Vec2(com(h), cp(h)) + lipm.B * zmp(h);  // eq. (3)
    next.com(h) = x1(0);
    next.cp(h) = x1(1);
  }
  return next;
}

void lipm_continuous(double omega, Mat2& Ac, Vec2& Bc) {
  Ac << -omega, omega, 0.0, omega;  // eq. (1)
  Bc << 0.0, -omega;
}

Vec2 lipm_propagate(double omega, const Vec2& x, double p, double dt) {
  // Closed form of eq. (1): ξ(t) = p + e^{ωt}(ξ0 − p) (eq. 8), and
  // c(t) = p + e^{−ωt}(c0 − p) + sinh(ωt)(ξ0 − p).
  const double ep = std::exp(omega * dt), em = std::exp(-omega * dt);
  const double xi = p + ep * (x(1) - p);
  const double c = p + em * (x(0) - p) + 0.5 * (ep - em) * (x(1) - p);
  return {c, xi};
}

}  // namespace cpwalk
