#pragma once
/// @file
/// @brief The shipped robots (models/robots.yaml, one line each) and a scenario made for one of
/// them: its model, its derived controller settings and overrides, its speeds
/// (docs/robot_model.md, "Shipped robots").

#include <string>
#include <string_view>
#include <vector>

#include "cpwalk/settings/scenario.hpp"

namespace cpwalk {

/// @brief A shipped robot: the name of its model's directory and the model's path.
struct ShippedRobot {
  std::string name;   ///< the model directory's name (`icub_like`, `icub`)
  std::string model;  ///< the MJCF's path (found with find_data_file, or as listed)
};

/// @brief The robots of models/robots.yaml, in its order, their models found with
/// find_data_file(). Throws ConfigError when the list or a listed model is missing.
std::vector<ShippedRobot> shipped_robots();
/// @brief A robot list's text (a YAML sequence of model paths), paths kept as written.
std::vector<ShippedRobot> parse_robot_list(std::string_view yaml, std::string_view source_name);
/// @brief The shipped robot named `name_or_dir`, or else an import directory (DIR/model.xml) or
/// an MJCF path. Throws ConfigError naming the value when it is none of them.
ShippedRobot find_robot(const std::string& name_or_dir);

/// @brief `sc` for the robot whose MJCF is `model`: `mujoco.model` set, then the controller.yaml
/// (the import's derived settings) and overrides.yaml (the robot's documented overrides) next to
/// the model, where present, merged over the scenario's keys. Throws ConfigError naming the file.
Scenario for_robot(const Scenario& sc, const std::string& model);

/// @brief Which of the x and y velocity limits a robot's overrides.yaml sets itself: a speed
/// measured on the robot (docs/porting.md §4), kept instead of scaled.
struct OwnVelocityLimits {
  bool vx = false;  ///< `controller.velocity_limits.vx` is set in overrides.yaml
  bool vy = false;  ///< `controller.velocity_limits.vy` is set in overrides.yaml
};

/// @brief The velocity limits that the overrides.yaml next to `model` sets, if any. Throws
/// ConfigError naming the file when it is not readable YAML.
OwnVelocityLimits own_velocity_limits(const std::string& model);

/// @brief The commanded velocities and the velocity limits scaled to `sc`'s step bounds against
/// `reference`'s (docs/porting.md §4): x by the ratio of `max_forward / step_duration`, y by
/// that of `(max_width - min_width) / step_duration`; the yaw rates are kept. The limits are
/// `reference`'s scaled, except those in `own`, which keep `sc`'s value (the robot's
/// overrides.yaml, merged by for_robot()); the scaled commands are clamped to the limits.
void scale_speeds(Scenario& sc, const WalkingControllerSettings& reference,
                  const OwnVelocityLimits& own = {});

}  // namespace cpwalk
