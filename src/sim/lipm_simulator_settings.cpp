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

void nonnegative(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail_field(field, num(v), "a finite number >= 0");
}

}  // namespace

void LipmSimSettings::validate() const {
  positive("time_step", time_step);
  positive("mass_scale", mass_scale);
  positive("com_height_scale", com_height_scale);
  nonnegative("noise_com_position", noise_com_position);
  nonnegative("noise_com_velocity", noise_com_velocity);
  nonnegative("noise_zmp", noise_zmp);
  require_int_range("delay_cycles", delay_cycles, 0, 1000);
  positive("fall_com_distance", fall_com_distance);
  positive("hand_height", hand_height);
}

}  // namespace cpwalk
