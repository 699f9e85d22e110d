// The frame fields every plant shares, from the controller's last output and plan.
#include <algorithm>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/serve/live_adapters.hpp"

namespace cpwalk::serve {

int plan_after_landing(const WalkingController& controller, std::array<Pose2, kMaxSteps>& plan) {
  if (controller.output().mode != GaitMode::kStepping) return 0;
  const auto& tr = controller.translation_mpc().result();
  const auto& yaw = controller.orientation_mpc().result().foot_yaws;
  const int m = controller.settings().steps_in_horizon;
  int n = 0;
  for (int q = 2; q < m && q < kMaxSteps; ++q)  // f_0 is the stance, f_1 the landing
    plan[n++] = Pose2{tr.footsteps[q].x(), tr.footsteps[q].y(), yaw[q]};
  return n;
}

void controller_frame(const WalkingController& controller, LiveFrame& f) {
  const ControllerOutput& out = controller.output();
  f.status = static_cast<int>(out.status);
  f.qp_status =
      std::max(static_cast<int>(out.orientation_status), static_cast<int>(out.translation_status));
  f.mode = static_cast<int>(out.mode);
  f.support = static_cast<int>(out.support);
  f.cycle_us = out.total_us;
  f.push_recovery = out.push_recovery;
  f.zmp_ref = out.zmp_ref;
  f.landing = out.landing;
  f.swing = out.swing.position;
  f.applied = out.command;
  f.plan_count = plan_after_landing(controller, f.plan);
}

}  // namespace cpwalk::serve
