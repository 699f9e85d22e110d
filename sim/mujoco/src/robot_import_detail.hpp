#pragma once
// Internals of robot_import (sim/mujoco/src only): the source compiled to MJCF, the XML edits
// (tinyxml2), the standing keyframe's solver.

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "cpwalk/settings/robot_import_settings.hpp"

namespace cpwalk::mujoco::import_detail {

/// The leg joints' role names, hip to ankle (cpwalk's joint names are "l_" / "r_" + these).
inline constexpr std::array<const char*, 6> kLegRoles = {"hip_pitch", "hip_roll",    "hip_yaw",
                                                         "knee",      "ankle_pitch", "ankle_roll"};
/// cpwalk's name of leg joint `i` of side 'l' or 'r'.
std::string leg_joint_name(char side, int i);

/// Loads an MJCF or URDF with MuJoCo; throws ConfigError naming `what` = `shown` (default: the
/// path) and MuJoCo's message.
mjModel* load_with_mujoco(const std::string& path, const std::string& what,
                          const std::string& shown = "");
/// A URDF's joint `effort` limits by joint name (N·m; empty for an MJCF).
using EffortLimits = std::map<std::string, double>;
/// The source (URDF or MJCF) checked (masses > 0), loaded by MuJoCo and saved as MJCF at `out`;
/// returns the URDF's effort limits (MuJoCo's URDF reader drops them).
EffortLimits source_to_mjcf(const std::string& source, const std::string& work_dir,
                            const std::string& out);

/// Loads an XML file; throws ConfigError naming the file.
void load_xml(tinyxml2::XMLDocument& doc, const std::string& path);
/// Saves; throws ConfigError naming the file.
void save_xml(tinyxml2::XMLDocument& doc, const std::string& path);

/// Step 1 on the source's MJCF: renames the config's elements to cpwalk's names, the free joint,
/// the sole boxes, contact bits of every geom, floor, light, options (errors name the field).
void prepare_model(tinyxml2::XMLDocument& doc, const RobotImportSettings& config);
/// Step 2, with the compiled step-1 model: sole, IMU and hand sites, servos, sensors, camera.
void add_instruments(tinyxml2::XMLDocument& doc, const mjModel* m,
                     const RobotImportSettings& config, const EffortLimits& efforts);

/// The standing keyframe: joint values and root pose, and the servo targets.
struct StandingPose {
  std::vector<double> qpos, ctrl;
  double com_height = 0.0;  ///< m above the soles
  double knee_bend = 0.0;   ///< rad
};
/// Solves the keyframe on the step-2 model (docs/porting.md, "The standing keyframe").
StandingPose solve_standing(const mjModel* m, const RobotImportSettings& config);
/// Adds `<keyframe><key name="walk_ready" …/>`.
void add_keyframe(tinyxml2::XMLDocument& doc, const StandingPose& pose);

/// Numbers as MJCF attribute text (core's format_number, space-separated).
std::string numbers(const double* v, int n);

}  // namespace cpwalk::mujoco::import_detail
