#pragma once
/// @file
/// @brief Convex support polygons (sole, or hull of both soles in double support) and their
/// description as slabs lo ≤ nᵀ(p − o) ≤ hi, the form in which eq. (29) enters the QP.
///
/// Fixed capacity, no heap.

#include <array>
#include <vector>

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Convex polygon, counter-clockwise, at most kMaxVertices vertices (world or sole frame).
struct Polygon2 {
  static constexpr int kMaxVertices = 16;  ///< capacity
  int count = 0;                           ///< vertices in use
  std::array<Vec2, kMaxVertices> v{};      ///< m, vertices 0..count−1, counter-clockwise
};

/// @brief The sole polygon (sole frame) placed at `pose` (world).
Polygon2 place_polygon(const std::vector<Vec2>& sole, const Pose2& pose);
/// @brief Convex hull (counter-clockwise) of up to kMaxVertices points.
Polygon2 convex_hull(const Vec2* points, int n);
/// @brief Hull of two placed polygons (double support).
Polygon2 hull_of(const Polygon2& a, const Polygon2& b);
/// @brief Largest signed distance of p beyond the polygon's edge lines: ≤ 0 inside (−depth), > 0
/// outside (a lower bound of the Euclidean distance, exact for the nearest edge region).
double edge_distance(const Polygon2& poly, const Vec2& p);
/// @brief Euclidean distance from p to the polygon (0 inside).
double distance_to(const Polygon2& poly, const Vec2& p);
/// @brief Euclidean distance between two convex polygons, 0 when they overlap (separating-axis
/// test); +inf when one is empty.
double polygon_distance(const Polygon2& a, const Polygon2& b);
/// @brief Closest point of the polygon to p (p itself when inside).
Vec2 closest_point(const Polygon2& poly, const Vec2& p);
/// @brief Mean of the polygon's vertices (the origin for an empty polygon).
Vec2 centroid(const Polygon2& poly);
/// @brief A sole polygon (sole frame) `width_error` m narrower in total width: every vertex's y
/// scaled towards the middle of the sole's lateral extent by (w − e)/w. Configuration only:
/// throws ConfigError naming `field` unless 0 <= e < w.
std::vector<Vec2> narrowed_sole(const std::vector<Vec2>& sole, double width_error,
                                const char* field = "sole_width_error");

/// @brief Lateral keep-out bound h(θ) of eq. (27a) (docs/formulation.md, "Safe swing paths"): a
/// landing sole yawed by θ (rad) relative to the stance sole, its centre at Δy (m) along the
/// stance sole's y axis, is at least `margin` m from the stance sole (both `sole`, sole frame)
/// when Δy ≥ h(θ) (landing on the left, `landing_left`) or Δy ≤ −h(θ) (on the right), whatever
/// Δx: h(θ) = max_u u_y − min_v (R(θ)v)_y + margin on the left, max_v (R(θ)v)_y − min_u u_y +
/// margin on the right. Allocates nothing.
double lateral_keep_out(const std::vector<Vec2>& sole, double theta, double margin,
                        bool landing_left);
/// @brief The largest h(θ) over |θ| ≤ max_turn and both sides, exact: the extremes of the
/// sinusoids (R(θ)v)_y are at the interval's ends or at their stationary angles.
double max_lateral_keep_out(const std::vector<Vec2>& sole, double max_turn, double margin);

/// @brief A convex region as up to kMax slabs lo_d ≤ n_dᵀ(p − origin) ≤ hi_d.
///
/// lo may be −inf when the polygon has no edge parallel and opposite. Offsets are relative to the
/// region's origin, so a region of a sole rotates with the foot by rotating its normals only.
struct SupportRegion {
  static constexpr int kMax = 8;    ///< capacity (slabs)
  int count = 0;                    ///< slabs in use
  std::array<Vec2, kMax> normal{};  ///< unit normals n_d
  std::array<double, kMax> lo{};    ///< m, lower offsets lo_d (may be −inf)
  std::array<double, kMax> hi{};    ///< m, upper offsets hi_d
};

/// @brief Slabs of `poly` relative to `origin`, shrunk by `margin` (m) on every edge. Returns false
/// (and leaves `out` empty) when the shrunk polygon does not contain `origin` (in particular when
/// the margin empties it) or it needs more than kMax slabs.
/// Allocates nothing: usable inside the control cycle.
bool make_region(const Polygon2& poly, const Vec2& origin, double margin, SupportRegion& out);
/// @brief As make_region, for configuration time: throws ConfigError naming the problem.
SupportRegion region_of(const Polygon2& poly, const Vec2& origin, double margin);
/// @brief The same region with its normals rotated by yaw (about its origin).
SupportRegion rotated(const SupportRegion& r, double yaw);
/// @brief True when lo − tol ≤ nᵀ(p − origin) ≤ hi + tol for every slab.
bool region_contains(const SupportRegion& r, const Vec2& origin, const Vec2& p, double tol);

}  // namespace cpwalk
