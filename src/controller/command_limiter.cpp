#include "cpwalk/controller/command_limiter.hpp"

#include <algorithm>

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

}  // namespace cpwalk
