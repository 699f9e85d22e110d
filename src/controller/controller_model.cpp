#include "cpwalk/controller/controller_model.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk {

namespace {
const WalkingControllerSettings& validated(const WalkingControllerSettings& s,
                                           const RobotDescription& r) {
  validate_controller_setup(s, r);  // the checks of Scenario::validate() too
  return s;
}
}  // namespace

ControllerModel::ControllerModel(const WalkingControllerSettings& s, const RobotDescription& r)
    : settings(validated(s, r)),
      robot(r),
      samples_per_step(s.samples_per_step()),
      step_cycles(step_time_cycles(s)),
      steps(s.steps_in_horizon),
      omega(r.omega()),
      lipm(discretize_lipm(r.omega(), s.sampling_time)),
      cp_growth(std::exp(r.omega() * s.sampling_time)),  // eq. (1) about a fixed ZMP
      // With the CoP at the sole's edge, fixed timing, the steps alternating between the two
      // sides within the step bounds (docs/sweep.md).
      capture(lateral_capture_range(r.omega(), s.step_duration, s.step_bounds.min_width,
                                    s.step_bounds.max_width, r.sole_polygon,
                                    kPushRecoveryCaptureSteps)) {
  // The swing path's keep-out (eq. S2): the sole (at most Polygon2::kMaxVertices vertices, checked
  // by RobotDescription::validate) and the margin; the stance pose is set every cycle.
  swing_keep_out.count =
      static_cast<int>(std::min<std::size_t>(r.sole_polygon.size(), SwingKeepOut::kMaxVertices));
  for (int i = 0; i < swing_keep_out.count; ++i) swing_keep_out.sole[i] = r.sole_polygon[i];
  swing_keep_out.margin = s.step_bounds.sole_clearance;
}

}  // namespace cpwalk
