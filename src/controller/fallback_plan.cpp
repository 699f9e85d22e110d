#include "cpwalk/controller/fallback_plan.hpp"

namespace cpwalk {

FallbackPlan::FallbackPlan(int horizon_samples) {
  for (VecX* v : {&zmp_x_, &zmp_y_, &com_x_, &com_y_, &cp_x_, &cp_y_}) v->setZero(horizon_samples);
}

void FallbackPlan::keep(const TranslationMpcResult& plan) {
  const int N = plan.samples;
  len_ = N;
  age_ = 0;
  zmp_x_.head(N) = plan.zmp_x.head(N);
  zmp_y_.head(N) = plan.zmp_y.head(N);
  com_x_.head(N) = plan.com_x.head(N);
  com_y_.head(N) = plan.com_y.head(N);
  cp_x_.head(N) = plan.cp_x.head(N);
  cp_y_.head(N) = plan.cp_y.head(N);
}

FallbackRung FallbackPlan::next(const LipmDiscrete& lipm, const Polygon2* support, const Vec2& com,
                                const Vec2& cp, const Vec2& last_zmp, FallbackReference& ref) {
  // Rung 1: the previous plan shifted by one cycle (at most kMaxPlanAge cycles).
  ++age_;
  if (len_ > age_ && age_ <= kMaxPlanAge) {
    const int k = age_;
    ref.zmp = Vec2(zmp_x_(k), zmp_y_(k));
    ref.com = Vec2(com_x_(k), com_y_(k));
    ref.cp = Vec2(cp_x_(k), cp_y_(k));
    return FallbackRung::kShiftedPlan;
  }
  // Rung 2: ZMP at the point of the support polygon closest to the CP (the largest decelerating
  // action available), when the state is usable; else hold the last ZMP.
  if (!support) {
    ref.zmp = last_zmp;
    return FallbackRung::kHoldZmp;
  }
  ref.zmp = closest_point(*support, cp);
  const LipmPlanarState next = lipm_step(lipm, com, cp, ref.zmp);
  ref.com = next.com;
  ref.cp = next.cp;
  return FallbackRung::kCapturePoint;
}

}  // namespace cpwalk
