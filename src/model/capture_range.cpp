#include "cpwalk/model/capture_range.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {

double n_step_capture_offset(const CapturabilityInput& in) {
  const double r = in.cop_reach;
  double d = r;                          // d_0: no step left, only the CoP
  for (int k = in.steps; k >= 1; --k) {  // k = 1 is the step that ends the current stance
    const double dt = k == 1 ? in.time_left : in.step_duration;
    const double l = (k % 2 == 1) ? in.first_step_reach : in.next_step_reach;
    d = r + (d - r + l) * std::exp(-in.omega * dt);
  }
  return d;
}

TimedSum max_timed_sum(double omega, const std::vector<double>& weights,
                       const std::vector<StepTimingWindow>& windows) {
  TimedSum out;
  const std::size_t n = std::min(weights.size(), windows.size());
  out.dt.assign(n, 0.0);
  double v = 0.0;  // V_{k+1}
  for (std::size_t i = n; i-- > 0;) {
    const double a = weights[i] + v;
    out.dt[i] = a >= 0.0 ? windows[i].min : windows[i].max;
    v = a * std::exp(-omega * out.dt[i]);
  }
  out.value = v;
  return out;
}

double n_step_capture_offset(const CapturabilityInput& in, const std::vector<double>& dt) {
  const double r = in.cop_reach;
  double d = r;
  for (int k = in.steps; k >= 1; --k) {
    const double l = (k % 2 == 1) ? in.first_step_reach : in.next_step_reach;
    d = r + (d - r + l) * std::exp(-in.omega * dt[k - 1]);
  }
  return d;
}

std::vector<double> step_reaches(const CapturabilityInput& in) {
  std::vector<double> l(static_cast<std::size_t>(std::max(0, in.steps)));
  for (std::size_t i = 0; i < l.size(); ++i)
    l[i] = i % 2 == 0 ? in.first_step_reach : in.next_step_reach;
  return l;
}

FreeTimingOffset free_timing_capture_offset(const CapturabilityInput& in,
                                            const std::vector<StepTimingWindow>& windows) {
  const TimedSum t = max_timed_sum(in.omega, step_reaches(in), windows);
  return {in.cop_reach + t.value, t.dt};
}

LateralCaptureRange lateral_capture_range(double omega, double step_duration, double min_width,
                                          double max_width, const std::vector<Vec2>& sole_polygon,
                                          int steps) {
  LateralCaptureRange range;
  for (int side = 0; side < 2; ++side) {
    double r_out = 0.0, r_in = 0.0;
    for (const Vec2& v : sole_polygon) {
      r_out = std::max(r_out, side == 0 ? v.y() : -v.y());
      r_in = std::max(r_in, side == 0 ? -v.y() : v.y());
    }
    CapturabilityInput in;
    in.omega = omega;
    in.time_left = step_duration;  // the foot has just landed: a whole step to the next one
    in.step_duration = step_duration;
    in.steps = steps;
    // Outwards the next step goes inwards by at least min_width, the one after outwards by at
    // most max_width; inwards the other way round.
    in.cop_reach = r_out;
    in.first_step_reach = -min_width;
    in.next_step_reach = max_width;
    range.outward[side] = n_step_capture_offset(in);
    in.cop_reach = r_in;
    in.first_step_reach = max_width;
    in.next_step_reach = -min_width;
    range.inward[side] = n_step_capture_offset(in);
  }
  return range;
}

}  // namespace cpwalk
