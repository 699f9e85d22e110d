#include "cpwalk/controller/command_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {

VelocityCommand CommandLimiter::limit(const VelocityCommand& c, const VelocityLimits& l, double T,
                                      bool& saturated) {
  auto clip = [T](double want, double prev, double max, double rate) {
    const double v = std::clamp(want, -max, max);
    return rate > 0.0 ? std::clamp(v, prev - rate * T, prev + rate * T) : v;
  };
  const VelocityCommand& p = applied_;
  const VelocityCommand o{clip(c.vx, p.vx, l.vx, l.ax), clip(c.vy, p.vy, l.vy, l.ay),
                          clip(c.wz, p.wz, l.wz, l.awz)};
  saturated = !(o == c);
  applied_ = o;
  return o;
}

VelocityLimits command_limits_with_margin(const WalkingControllerSettings& s,
                                          const VelocityCommand& margin) {
  VelocityLimits l = s.velocity_limits;
  if (margin.vx == 0.0 && margin.vy == 0.0 && margin.wz == 0.0) return l;
  const StepBounds& b = s.step_bounds;
  const double T = s.step_duration;
  auto raise = [](double limit, double m, double bound) {
    return std::max(limit, std::min(limit + std::abs(m), bound));
  };
  l.vx = raise(l.vx, margin.vx, std::min(b.max_forward, b.max_backward) / T);
  l.vy = raise(l.vy, margin.vy, (b.max_width - b.min_width) / (2.0 * T));
  l.wz = raise(l.wz, margin.wz, b.max_turn / T);
  return l;
}

}  // namespace cpwalk
