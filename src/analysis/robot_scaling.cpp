// A shipped scenario made for another robot: settings, speeds and pushes (docs/robot_model.md,
// "Shipped robots").

#include "cpwalk/analysis/robot_scaling.hpp"

#include <filesystem>

#include "cpwalk/analysis/capturability.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/settings/sweep_settings.hpp"

namespace cpwalk {

namespace fs = std::filesystem;

double representative_push_bound(const WalkingControllerSettings& settings,
                                 const RobotDescription& robot, const Vec2& u, double duration) {
  // The free-timing bound (the push sweep's headline, docs/sweep.md "Free step timing"), with the
  // sweep's default step-time limits for these settings on the full robot, where the scaled
  // scenarios run (scenario_for_robot(): a MuJoCo model): no T_max.
  PushSweepSettings sweep;
  sweep.sim = "mujoco";
  sweep.base.controller = settings;
  StepTimingLimits free;
  free.min_duration = sweep.bound_min_step_time_resolved();
  free.max_duration = sweep.bound_max_step_time_resolved();
  free.current_step_by_reach = true;
  double sum = 0.0;
  for (const bool left : {true, false}) {
    PushState state;
    state.stance = Pose2{0.0, (left ? 0.5 : -0.5) * robot.foot_separation, 0.0};
    state.cp = Vec2(state.stance.x, state.stance.y);
    state.stance_left = left;
    state.time_left = 0.5 * settings.step_duration;
    // Stepping in place mid-step: the swing foot above its lift-off (and landing) spot.
    state.swing_known = true;
    state.swing = Vec2(0.0, (left ? -0.5 : 0.5) * robot.foot_separation);
    sum += free_timing_push_bound(settings, robot, robot.mass, state, u, duration, 3, free).impulse;
  }
  return 0.5 * sum;
}

void scale_pushes(Scenario& sc, const RobotDescription& robot,
                  const WalkingControllerSettings& reference,
                  const RobotDescription& reference_robot) {
  const double stretch = sc.controller.step_duration / reference.step_duration;
  for (Push& p : sc.pushes) {
    const Vec2 j(p.impulse[0], p.impulse[1]);
    if (j.norm() > 0.0) {
      const Vec2 u = j.normalized();
      const double k = representative_push_bound(sc.controller, robot, u, p.duration) /
                       representative_push_bound(reference, reference_robot, u, p.duration);
      for (double& c : p.impulse) c *= k;
    }
    p.t *= stretch;
  }
  if (!sc.pushes.empty()) sc.duration *= stretch;
}

RobotDescription mujoco_robot_description(const Scenario& sc) {
  if (!sc.mujoco.robot.empty()) return load_robot_description_file(sc.mujoco.robot);
  const std::string model =
      sc.mujoco.model.empty() ? find_data_file("models/icub_like/icub_like.xml") : sc.mujoco.model;
  return load_robot_description_file((fs::path(model).parent_path() / "robot.yaml").string());
}

Scenario scenario_for_robot(const Scenario& sc, const std::string& model) {
  Scenario out = for_robot(sc, model);
  scale_speeds(out, sc.controller, own_velocity_limits(model));
  scale_pushes(out, mujoco_robot_description(out), sc.controller, mujoco_robot_description(sc));
  return out;
}

Scenario sweep_base_for_robot(const Scenario& base, const std::string& model) {
  Scenario out = for_robot(base, model);
  scale_speeds(out, base.controller, own_velocity_limits(model));
  return out;
}

}  // namespace cpwalk
