#pragma once
/// @file
/// @brief What the controller knows of the robot: mass, the LIPM's constant CoM height, the sole
/// polygon.
///
/// Frames: the sole frame has its origin at the sole centre (the footstep position f of the
/// paper), x forward, y left. All values SI.

#include <string>
#include <vector>

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief The robot as the controller models it (a YAML `robot:` section, docs/scenarios.md).
struct RobotDescription {
  std::string name = "icub-like";  ///< robot name (informative)
  double mass = 33.1;              ///< kg, total mass (iCub 2.5)
  double com_height = 0.53;  ///< m, z_c: constant CoM height above the soles (eq. 1, ω = √(g/z_c))
  double gravity = 9.81;     ///< m/s²
  /** @brief Sole polygon, convex, counter-clockwise, in the sole frame (m). Default: the iCub 2.5
   * sole, 0.16 m × 0.072 m, centred on the footstep position. */
  std::vector<Vec2> sole_polygon{{0.08, -0.036}, {0.08, 0.036}, {-0.08, 0.036}, {-0.08, -0.036}};
  double foot_separation = 0.15;  ///< m, lateral distance between sole centres when standing

  /** @brief Field-wise equality. */
  bool operator==(const RobotDescription&) const = default;

  /// @brief ω = √(g / z_c), 1/s.
  double omega() const;
  /// @brief Throws ConfigError naming the field when a value is not physical (non-positive mass,
  /// height, gravity; polygon with < 3 vertices, not convex / not counter-clockwise, or not
  /// containing the sole origin strictly inside; feet overlapping at the standing separation).
  void validate() const;
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, RobotDescription& s) {
  v("name", s.name, "robot name");
  v("mass", s.mass, "kg, total mass");
  v("com_height", s.com_height, "m, CoM height z_c of the LIPM, omega*T in [0.001, 1]");
  v("gravity", s.gravity, "m/s^2");
  v("sole_polygon", s.sole_polygon, "m, convex CCW vertices in the sole frame");
  v("foot_separation", s.foot_separation, "m, lateral distance between sole centres standing");
}

}  // namespace cpwalk
