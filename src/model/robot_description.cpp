// RobotDescription: ω and validation (model/robot_description.hpp).

#include "cpwalk/model/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"

namespace cpwalk {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string point(const Vec2& p) {
  return "[" + format_number(p.x()) + ", " + format_number(p.y()) + "]";
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

double RobotDescription::omega() const { return std::sqrt(gravity / com_height); }

void RobotDescription::validate() const {
  require_positive("mass", mass);
  require_positive("com_height", com_height);
  require_positive("gravity", gravity);

  const std::vector<Vec2>& p = sole_polygon;
  const auto n = p.size();
  if (n < 3) fail_field("sole_polygon", std::to_string(n) + " vertices", "at least 3 vertices");
  // The controller's polygons hold at most Polygon2::kMaxVertices (16) vertices.
  if (n > 16) fail_field("sole_polygon", std::to_string(n) + " vertices", "at most 16 vertices");
  for (std::size_t i = 0; i < n; ++i)
    if (!p[i].allFinite())
      fail_field("sole_polygon[" + std::to_string(i) + "]", point(p[i]), "finite coordinates");

  // Convex and counter-clockwise: every turn strictly to the left, and the turns add up to one
  // full revolution (excludes self-intersecting "stars" whose turns are all to the left).
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = p[i] - p[(i + n - 1) % n];
    const Vec2 e1 = p[(i + 1) % n] - p[i];
    const double c = cross(e0, e1);
    if (!(c > 0.0))
      fail_field("sole_polygon[" + std::to_string(i) + "]", point(p[i]),
                 "a vertex of a convex counter-clockwise polygon (the boundary turns " +
                     std::string(c < 0.0 ? "clockwise" : "straight or back") + " here)");
    turning += std::atan2(c, e0.dot(e1));
  }
  if (std::abs(turning - 2.0 * kPi) > 1e-6)
    fail_field("sole_polygon",
               "a polygon winding " + format_number(turning / (2.0 * kPi)) + " times",
               "a simple convex counter-clockwise polygon (winding once)");

  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    if (!(cross(b - a, -a) > 0.0))
      fail_field("sole_polygon", "edge " + point(a) + " - " + point(b),
                 "the sole origin [0, 0] strictly inside the polygon");
  }

  require_positive("foot_separation", foot_separation);
  double y_min = p[0].y(), y_max = p[0].y();
  for (const Vec2& v : p) {
    y_min = std::min(y_min, v.y());
    y_max = std::max(y_max, v.y());
  }
  const double width = y_max - y_min;
  if (!(foot_separation >= width))
    fail_field("foot_separation", format_number(foot_separation),
               "a number >= the sole's lateral extent (" + format_number(width) +
                   ") so that the soles do not overlap when standing");
}

}  // namespace cpwalk
