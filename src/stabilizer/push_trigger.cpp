#include "cpwalk/stabilizer/push_trigger.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

PushTriggerAllowance::PushTriggerAllowance(const PushTriggerSettings& settings, int bins,
                                           double step_duration)
    : s_(settings) {
  s_.validate();
  require_positive("push_trigger step_duration", step_duration);
  if (bins < 1) fail_field("push_trigger bins", std::to_string(bins), ">= 1 cycle");
  a_ = s_.time_constant > 0.0 ? std::min(1.0, step_duration / s_.time_constant) : 1.0;
  mean_sq_.assign(static_cast<std::size_t>(bins) + 1, s_.initial_deviation * s_.initial_deviation);
}

int PushTriggerAllowance::index(int bin) const {
  const int standing = static_cast<int>(mean_sq_.size()) - 1;
  return bin < 0 ? standing : std::min(bin, standing - 1);
}

void PushTriggerAllowance::update(double error, int bin, bool triggered) {
  if (triggered || !std::isfinite(error)) return;
  double& m = mean_sq_[static_cast<std::size_t>(index(bin))];
  m += a_ * (error * error - m);
}

double PushTriggerAllowance::deviation(int bin) const {
  return std::sqrt(mean_sq_[static_cast<std::size_t>(index(bin))]);
}

double PushTriggerAllowance::allowance(int bin) const {
  if (s_.touchdown_cycles > 0 && (bin < 0 || bin >= s_.touchdown_cycles)) return 0.0;
  return s_.deviation_gain * std::max(0.0, deviation(bin) - s_.dead_zone);
}

}  // namespace cpwalk
