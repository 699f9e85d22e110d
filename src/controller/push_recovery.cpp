#include "cpwalk/controller/push_recovery.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {

Vec2 PushRecovery::predicted_at(double time) const {
  // The cycle's own end (every cycle on a fixed grid): the plan's CP, as it was computed.
  if (!have_ahead_ || std::abs(time - (ahead_.t0 + ahead_.T)) <= 1e-9) return prediction_;
  const double g = std::exp(ahead_.omega * (time - ahead_.t0));
  return ahead_.zmp + (ahead_.cp0 - ahead_.zmp) * g;
}

double PushRecovery::error_at(const Vec2& cp, double time) const {
  if (!have_prediction_) return 0.0;
  const double e = (cp - predicted_at(time)).norm();
  return std::isfinite(e) ? e : 0.0;
}

double PushRecovery::measure(const Vec2& cp, double time, const WalkingControllerSettings& s,
                             double allowance) {
  allowance_ = std::isfinite(allowance) && allowance > 0.0 ? allowance : 0.0;
  error_ = have_prediction_ ? Vec2(cp - predicted_at(time)) : Vec2::Zero();
  // A state so far out that the difference overflows is no prediction to compare with.
  if (!std::isfinite(error_.x()) || !std::isfinite(error_.y()) || !std::isfinite(error_.norm()))
    error_.setZero();
  error_norm_ = error_.norm();
  if (s.push_recovery_trigger > 0.0 && error_norm_ > s.push_recovery_trigger + allowance_)
    until_ = time + s.push_recovery_time;
  return error_norm_;
}

double outside_capture_range(const LateralCaptureRange& range, const Pose2& landing, bool left,
                             const Vec2& xi) {
  const int side = left ? 0 : 1;
  const double sign = left ? 1.0 : -1.0;                // outwards of the landing foot along its y
  const Mat2 R1t = rotation2(landing.yaw).transpose();  // the landing foot's frame
  const double o = sign * (R1t * (xi - landing.position())).y();
  return std::max({0.0, o - range.outward[side], -range.inward[side] - o});
}

bool PushRecovery::should_extend(const ControllerModel& model, const StepExtensionQuery& q) const {
  const bool is_fresh = fresh(model.settings);
  // The CP at touch-down now (the end of this cycle) and one cycle later, under this cycle's ZMP
  // (eq. 1); a push detected this cycle may go on: as much again.
  Vec2 xi_later = q.zmp + (q.cp_end - q.zmp) * model.cp_growth;
  if (is_fresh) xi_later += error_;
  const double now = outside_capture_range(model.capture, q.landing, q.landing_left, q.cp_end);
  const double later = outside_capture_range(model.capture, q.landing, q.landing_left, xi_later);
  return (is_fresh || q.reach_binding || now > 0.0) && later <= now;
}

}  // namespace cpwalk
