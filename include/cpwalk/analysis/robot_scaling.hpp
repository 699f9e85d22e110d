#pragma once
/// @file
/// @brief A shipped scenario made for another robot (docs/robot_model.md, "Shipped robots"):
/// its model, derived settings and overrides (io/robots.hpp), its speeds scaled to the robot's
/// step bounds, its pushes scaled to the robot's capturability bound (docs/sweep.md).

#include <string>

#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/settings/scenario.hpp"

namespace cpwalk {

/// @brief The free-timing LIPM capturability bound (N·s, 3 steps, the push sweep's headline
/// bound with its default step-time limits on the full robot, where the scaled scenarios run: no
/// T_max, PushSweepSettings::bound_max_step_time_resolved(); docs/sweep.md "Free step timing") of a
/// push of `duration` s along the unit direction `u`, at a representative state: stepping in place,
/// the capture point over the stance sole centre with half a step left, the swing foot above its
/// spot, averaged over the two stance feet. Only its ratio between two robots is used: the one
/// definition of "a push scaled to the robot".
double representative_push_bound(const WalkingControllerSettings& settings,
                                 const RobotDescription& robot, const Vec2& u, double duration);

/// @brief The pushes of `sc` (written for `reference` with `reference_robot`) scaled to `sc`'s
/// robot `robot`: each impulse times the ratio of the two representative bounds along its
/// direction, its time and the scenario's duration stretched by the ratio of the step durations
/// (the same step and phase of the step).
void scale_pushes(Scenario& sc, const RobotDescription& robot,
                  const WalkingControllerSettings& reference,
                  const RobotDescription& reference_robot);

/// @brief The robot description a MuJoCo scenario uses: `mujoco.robot`, or robot.yaml next to
/// `mujoco.model` (the shipped icub_like's when empty).
RobotDescription mujoco_robot_description(const Scenario& sc);

/// @brief `sc` for the robot whose MJCF is `model`: for_robot(), then scale_speeds() and
/// scale_pushes() against `sc`'s own settings and robot. For the robot `sc` was written for, the
/// scenario is unchanged (but for `mujoco.model` naming its model).
Scenario scenario_for_robot(const Scenario& sc, const std::string& model);

/// @brief The base scenario of a push sweep (`PushSweepSettings::base`) for the robot whose MJCF
/// is `model`: for_robot(), then scale_speeds() against `base`'s own settings, as
/// scenario_for_robot() does for `cpwalk run --robot`. The velocity limits grow with the robot's
/// step bounds (h1_2_like's by 2.82), so a walking sweep can ask for the robot's own speeds; the
/// sweep's `walking_speed` stays as given (m/s), and its pushes are scaled by each cell's bound.
Scenario sweep_base_for_robot(const Scenario& base, const std::string& model);

}  // namespace cpwalk
