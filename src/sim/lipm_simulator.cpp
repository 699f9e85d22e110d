#include "cpwalk/sim/lipm_simulator.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/model/lipm.hpp"
#include "cpwalk/model/support_polygon.hpp"

namespace cpwalk {

LipmSimulator::LipmSimulator(const RobotDescription& robot, const LipmSimSettings& settings)
    : robot_(robot), s_(settings), rng_(settings.seed) {
  robot_.validate();
  s_.validate();
  // The simulated soles (model error): what the real feet can press on.
  if (s_.sole_width_error > 0)
    robot_.sole_polygon =
        narrowed_sole(robot_.sole_polygon, s_.sole_width_error, "lipm.sole_width_error");
  omega_ = std::sqrt(robot.gravity / (robot.com_height * s_.com_height_scale));
  mass_ = robot.mass * s_.mass_scale;
  delay_.resize(s_.delay_cycles + 1);
  reset();
}

void LipmSimulator::reset(const Pose2& mid) {
  const Mat2 R = rotation2(mid.yaw);
  const Vec2 off = R * Vec2(0.0, 0.5 * robot_.foot_separation);
  state_ = LipmState{};
  state_.left_foot = Pose2{mid.x + off.x(), mid.y + off.y(), mid.yaw};
  state_.right_foot = Pose2{mid.x - off.x(), mid.y - off.y(), mid.yaw};
  state_.com = mid.position();
  state_.cp = mid.position();
  state_.zmp = mid.position();
  state_.yaw = mid.yaw;
  state_.support = Support::kDouble;
  impulses_.clear();
  rng_.seed(s_.seed);
  delay_head_ = 0;
  for (auto& d : delay_) d = Sample{state_.com, Vec2::Zero(), state_.zmp, state_.yaw, 0.0};
}

Polygon2 LipmSimulator::support_polygon() const {
  const Polygon2 lp = place_polygon(robot_.sole_polygon, state_.left_foot);
  const Polygon2 rp = place_polygon(robot_.sole_polygon, state_.right_foot);
  if (state_.support == Support::kLeft) return lp;
  if (state_.support == Support::kRight) return rp;
  return hull_of(lp, rp);
}

void LipmSimulator::add_impulse(double t, const Vec2& impulse) {
  impulses_.push_back({t, impulse});
}

void LipmSimulator::push_sample() {
  std::normal_distribution<double> n01(0.0, 1.0);
  Sample smp;
  smp.com = state_.com;
  smp.vel = omega_ * (state_.cp - state_.com);
  smp.zmp = state_.zmp;
  smp.yaw = state_.yaw;
  smp.yaw_rate = state_.yaw_rate;
  if (s_.noise_com_position > 0) smp.com += s_.noise_com_position * Vec2(n01(rng_), n01(rng_));
  if (s_.noise_com_velocity > 0) smp.vel += s_.noise_com_velocity * Vec2(n01(rng_), n01(rng_));
  if (s_.bias_com_x != 0 || s_.bias_com_y != 0) smp.com += Vec2(s_.bias_com_x, s_.bias_com_y);
  if (s_.noise_zmp > 0) smp.zmp += s_.noise_zmp * Vec2(n01(rng_), n01(rng_));
  // A stuck estimate: the measurements taken in [freeze_time, freeze_time + cycles·period)
  // repeat the last one before it.
  const Sample& newest = delay_[delay_head_];
  const bool frozen = s_.freeze_time >= 0 && period_ > 0 && state_.time >= s_.freeze_time - 1e-9 &&
                      state_.time < s_.freeze_time + s_.freeze_cycles * period_ - 1e-9;
  if (frozen) smp = newest;
  delay_head_ = (delay_head_ + 1) % static_cast<int>(delay_.size());
  delay_[delay_head_] = smp;
}

Vec2 LipmSimulator::measured_zmp() const {
  const int n = static_cast<int>(delay_.size());
  return delay_[(delay_head_ + 1) % n].zmp;
}

ControllerInput LipmSimulator::measure() const {
  // The oldest entry of the delay line is `delay_cycles` cycles old.
  const int n = static_cast<int>(delay_.size());
  const Sample& smp = delay_[(delay_head_ + 1) % n];
  ControllerInput in;
  in.time = state_.time;
  in.com = Vec3(smp.com.x(), smp.com.y(), robot_.com_height);
  in.com_velocity = smp.vel;
  in.yaw = smp.yaw;
  in.yaw_rate = smp.yaw_rate;
  in.left_foot = state_.left_foot;
  in.right_foot = state_.right_foot;
  return in;
}

void LipmSimulator::advance(const ControllerOutput& out, double period) {
  begin_cycle(out, period);
  advance_within(period);
  end_cycle(out, true);
}

void LipmSimulator::begin_cycle(const ControllerOutput& out, double period) {
  cycle_period_ = period;
  cycle_steps_ = cycle_done_ = 0;
  if (state_.fallen) return;
  state_.support = out.support;
  cycle_poly_ = support_polygon();
  // The ZMP a real foot can produce: the command clamped to the support polygon.
  cycle_zmp_ = closest_point(cycle_poly_, out.zmp_ref);
  state_.zmp = cycle_zmp_;
  cycle_steps_ = std::max(1, static_cast<int>(std::lround(period / s_.time_step)));
  cycle_dt_ = period / cycle_steps_;
  cycle_done_ = 0;
  cycle_t0_ = state_.time;
  cycle_period_ = period_ = period;
  cycle_yaw0_ = state_.yaw;
  // Contact lost for this control period: no horizontal force on the CoM (p = c).
  cycle_no_contact_ = s_.contact_loss_time >= 0 && state_.time >= s_.contact_loss_time - 1e-9 &&
                      state_.time < s_.contact_loss_time + period - 1e-9;
}

double LipmSimulator::advance_within(double duration) {
  if (cycle_complete()) return cycle_period_;
  const double want = std::min(duration / cycle_dt_, static_cast<double>(cycle_steps_));
  const int n = std::clamp(static_cast<int>(std::lround(want)), 1, cycle_steps_ - cycle_done_);
  const double dt = cycle_dt_;
  for (int k = cycle_done_; k < cycle_done_ + n && !state_.fallen; ++k) {
    const double t = cycle_t0_ + k * dt;
    for (const auto& imp : impulses_) {
      if (imp.first >= t - 1e-12 && imp.first < t + dt - 1e-12) {
        // ċ jumps by J/m, c does not: ξ jumps by J/(mω).
        state_.cp += imp.second / (mass_ * omega_);
      }
    }
    Vec2 peff = cycle_no_contact_ ? Vec2(state_.com) : cycle_zmp_;
    if (force_) peff -= force_(t + 0.5 * dt, force_user_) / (mass_ * omega_ * omega_);
    for (int h = 0; h < 2; ++h) {
      const Vec2 x = lipm_propagate(omega_, Vec2(state_.com(h), state_.cp(h)), peff(h), dt);
      state_.com(h) = x(0);
      state_.cp(h) = x(1);
    }
  }
  cycle_done_ += n;
  return cycle_complete() ? cycle_period_ : cycle_done_ * dt;
}

void LipmSimulator::end_cycle(const ControllerOutput& out, bool touchdown) {
  if (state_.fallen) return;
  const bool whole = cycle_complete();
  state_.time = whole ? cycle_t0_ + cycle_period_ : cycle_t0_ + cycle_done_ * cycle_dt_;
  if (whole) {
    state_.yaw = out.yaw_ref;
  } else {  // part-way: the yaw reference's share of the period
    const double share = static_cast<double>(cycle_done_) / cycle_steps_;
    state_.yaw = cycle_yaw0_ + share * wrap_angle(out.yaw_ref - cycle_yaw0_);
  }
  state_.yaw_rate = out.yaw_rate_ref;
  if (touchdown && out.touchdown_at_cycle_end) {
    Pose2& swing = out.support == Support::kLeft ? state_.right_foot : state_.left_foot;
    swing = out.landing;
  }
  if (distance_to(cycle_poly_, state_.com) > s_.fall_com_distance ||
      !std::isfinite(state_.com.x()) || !std::isfinite(state_.com.y()))
    state_.fallen = true;
  push_sample();
}

ControllerInput LipmSimulator::true_input() const {
  ControllerInput in;
  in.time = cycle_t0_ + cycle_done_ * cycle_dt_;
  in.com = Vec3(state_.com.x(), state_.com.y(), robot_.com_height);
  in.com_velocity = omega_ * (state_.cp - state_.com);
  in.yaw = state_.yaw;
  in.yaw_rate = state_.yaw_rate;
  in.left_foot = state_.left_foot;
  in.right_foot = state_.right_foot;
  return in;
}

}  // namespace cpwalk
