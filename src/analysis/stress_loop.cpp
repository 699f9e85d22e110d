// A long closed loop of varied walking (include/cpwalk/analysis/stress_loop.hpp).
#include "cpwalk/analysis/stress_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

void StressLoopSettings::validate() const {
  require_range("StressLoopSettings::segment_duration", segment_duration, 0.04, 1e4);
  require_range("StressLoopSettings::push_period", push_period, 0.04, 1e4);
  require_range("StressLoopSettings::min_impulse", min_impulse, 0.0, 1e3);
  require_range("StressLoopSettings::max_impulse", max_impulse, min_impulse, 1e3);
  require_int_range("StressLoopSettings::invalid_every", invalid_every, 0, 1 << 30);
}

StressLoop::StressLoop(const WalkingControllerSettings& controller, const RobotDescription& robot,
                       const StressLoopSettings& settings)
    : cs_(controller), robot_(robot), s_(settings), rng_(settings.seed) {
  s_.validate();
  per_segment_ =
      std::max(1, static_cast<int>(std::lround(s_.segment_duration / cs_.sampling_time)));
  push_every_ = std::max(1, static_cast<int>(std::lround(s_.push_period / cs_.sampling_time)));
  restart();
}

void StressLoop::restart() {
  controller_ = std::make_unique<WalkingController>(cs_, robot_);
  sim_ = std::make_unique<LipmSimulator>(robot_, LipmSimSettings{});
  since_start_ = 0;
}

const ControllerInput& StressLoop::prepare() {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long k = cycles_;
  if (k % per_segment_ == 0) {
    switch ((k / per_segment_) % 6) {
      case 0:
        command_ = {0.15 * (1 + u(rng_)) / 2, 0.0, 0.0};
        break;
      case 1:
        command_ = {-0.1 * (1 + u(rng_)) / 2, 0.02 * u(rng_), 0.0};
        break;
      case 2:
        command_ = {0.0, 0.035 * u(rng_), 0.2 * u(rng_)};
        break;
      case 3:
        command_ = {0.0, 0.0, 0.0};
        break;
      case 4:
        command_ = {0.1 * u(rng_), 0.0, 0.3 * u(rng_)};
        break;
      default:
        command_ = {0.5, 0.1, 0.5};
        break;  // beyond the limits: saturated
    }
  }
  const double t = since_start_ * cs_.sampling_time;
  if (k % push_every_ == push_every_ / 2) {
    const double a = 3.14159265358979323846 * u(rng_);
    const double j = s_.min_impulse + (s_.max_impulse - s_.min_impulse) * (1 + u(rng_)) / 2;
    sim_->add_impulse(t, Vec2(j * std::cos(a), j * std::sin(a)));
    since_push_ = -1;
  }
  in_ = sim_->measure();
  in_.time = t;
  in_.walk = since_start_ >= 10;
  in_.command = command_;
  if (s_.invalid_every > 0 && k % s_.invalid_every == s_.invalid_every / 2)
    in_.com.y() = std::numeric_limits<double>::quiet_NaN();
  return in_;
}

bool StressLoop::finish(const ControllerOutput& out) {
  sim_->advance(out, cs_.sampling_time);
  ++cycles_;
  ++since_start_;
  ++since_push_;
  if (!sim_->state().fallen) return false;
  ++restarts_;
  restart();
  return true;
}

}  // namespace cpwalk
