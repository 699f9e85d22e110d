#include "cpwalk/controller/delay_line.hpp"

#include <algorithm>

namespace cpwalk {

void DelayLine::push(const Vec2& zmp) {
  head_ = (head_ + 1) % kMaxDelayCompensation;
  zmp_[head_] = zmp;
  count_ = std::min(count_ + 1, kMaxDelayCompensation);
}

int DelayLine::predict(const LipmDiscrete& lipm, int cycles, Vec2& com, Vec2& cp) const {
  const int d = std::clamp(cycles, 0, count_);
  for (int i = d - 1; i >= 0; --i) {
    const LipmPlanarState next = lipm_step(lipm, com, cp, zmp(i));
    com = next.com;
    cp = next.cp;
  }
  return d;
}

}  // namespace cpwalk
