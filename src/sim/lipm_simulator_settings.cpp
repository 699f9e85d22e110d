// Validation of the ideal robot's settings (sim/lipm_simulator_settings.hpp).

#include "cpwalk/sim/lipm_simulator_settings.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"

namespace cpwalk {
namespace {

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void positive(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail_field(field, num(v), "a finite number > 0");
}

void range(std::string_view field, double v, double lo, double hi) {
  if (!std::isfinite(v) || !(v >= lo) || !(v <= hi))
    fail_field(field, num(v), "a number in [" + num(lo) + ", " + num(hi) + "]");
}

void nonnegative(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail_field(field, num(v), "a finite number >= 0");
}

}  // namespace

void LipmSimSettings::validate() const {
  // The substeps of a run (docs/robustness.md F6): at most 1/kMinLipmTimeStep per simulated
  // second.
  if (!std::isfinite(time_step) || !(time_step >= kMinLipmTimeStep))
    fail_field("time_step", num(time_step), "a finite number >= " + num(kMinLipmTimeStep) + " s");
  // Model mismatch, not another robot: a tiny scale would overflow the simulated pendulum.
  range("mass_scale", mass_scale, kMinModelScale, kMaxModelScale);
  range("com_height_scale", com_height_scale, kMinModelScale, kMaxModelScale);
  nonnegative("noise_com_position", noise_com_position);
  nonnegative("noise_com_velocity", noise_com_velocity);
  nonnegative("noise_zmp", noise_zmp);
  require_int_range("delay_cycles", delay_cycles, 0, 1000);
  require_finite("freeze_time", freeze_time);
  require_int_range("freeze_cycles", freeze_cycles, 0, 1000);
  require_finite("contact_loss_time", contact_loss_time);
  positive("fall_com_distance", fall_com_distance);
  positive("hand_height", hand_height);
}

}  // namespace cpwalk
