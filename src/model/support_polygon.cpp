#include "cpwalk/model/support_polygon.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

Polygon2 place_polygon(const std::vector<Vec2>& sole, const Pose2& pose) {
  Polygon2 out;
  const Mat2 R = rotation2(pose.yaw);
  const int n = std::min<int>(static_cast<int>(sole.size()), Polygon2::kMaxVertices);
  for (int i = 0; i < n; ++i) out.v[i] = pose.position() + R * sole[i];
  out.count = n;
  return out;
}

namespace {
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

Polygon2 convex_hull(const Vec2* points, int n) {
  // Andrew's monotone chain on a fixed-size copy.
  std::array<Vec2, 2 * Polygon2::kMaxVertices> pts{};
  n = std::min<int>(n, 2 * Polygon2::kMaxVertices);
  for (int i = 0; i < n; ++i) pts[i] = points[i];
  std::sort(pts.begin(), pts.begin() + n, [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::array<Vec2, 4 * Polygon2::kMaxVertices> h{};
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 1e-15) --k;
    h[k++] = pts[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 1e-15) --k;
    h[k++] = pts[i];
  }
  Polygon2 out;
  out.count = std::min(std::max(k - 1, 0), Polygon2::kMaxVertices);
  for (int i = 0; i < out.count; ++i) out.v[i] = h[i];
  return out;
}

Polygon2 hull_of(const Polygon2& a, const Polygon2& b) {
  std::array<Vec2, 2 * Polygon2::kMaxVertices> pts{};
  int n = 0;
  for (int i = 0; i < a.count; ++i) pts[n++] = a.v[i];
  for (int i = 0; i < b.count; ++i) pts[n++] = b.v[i];
  return convex_hull(pts.data(), n);
}

double edge_distance(const Polygon2& poly, const Vec2& p) {
  double worst = -kInf;
  for (int i = 0; i < poly.count; ++i) {
    const Vec2& a = poly.v[i];
    const Vec2& b = poly.v[(i + 1) % poly.count];
    const Vec2 e = b - a;
    const Vec2 n(e.y(), -e.x());  // outward for CCW
    worst = std::max(worst, n.dot(p - a) / n.norm());
  }
  return worst;
}

Vec2 closest_point(const Polygon2& poly, const Vec2& p) {
  if (edge_distance(poly, p) <= 0.0) return p;
  Vec2 best = poly.v[0];
  double best_d = kInf;
  for (int i = 0; i < poly.count; ++i) {
    const Vec2& a = poly.v[i];
    const Vec2& b = poly.v[(i + 1) % poly.count];
    const Vec2 e = b - a;
    const double t = std::clamp(e.dot(p - a) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
    const Vec2 q = a + t * e;
    const double d = (p - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = q;
    }
  }
  return best;
}

double distance_to(const Polygon2& poly, const Vec2& p) {
  return (closest_point(poly, p) - p).norm();
}

namespace {
// Separating-axis test over the edge normals of `a`: one of them separates a from b.
bool separated_by_edges_of(const Polygon2& a, const Polygon2& b) {
  for (int i = 0; i < a.count; ++i) {
    const Vec2 e = a.v[(i + 1) % a.count] - a.v[i];
    const Vec2 axis(-e.y(), e.x());
    double amin = kInf, amax = -kInf, bmin = kInf, bmax = -kInf;
    for (int k = 0; k < a.count; ++k) {
      amin = std::min(amin, axis.dot(a.v[k]));
      amax = std::max(amax, axis.dot(a.v[k]));
    }
    for (int k = 0; k < b.count; ++k) {
      bmin = std::min(bmin, axis.dot(b.v[k]));
      bmax = std::max(bmax, axis.dot(b.v[k]));
    }
    if (amax < bmin || bmax < amin) return true;
  }
  return false;
}
}  // namespace

double polygon_distance(const Polygon2& a, const Polygon2& b) {
  if (a.count == 0 || b.count == 0) return kInf;
  if (!separated_by_edges_of(a, b) && !separated_by_edges_of(b, a)) return 0.0;  // they overlap
  // Disjoint convex polygons: the closest pair has a vertex of one of them.
  double d = kInf;
  for (int i = 0; i < a.count; ++i) d = std::min(d, distance_to(b, a.v[i]));
  for (int k = 0; k < b.count; ++k) d = std::min(d, distance_to(a, b.v[k]));
  return d;
}

Vec2 centroid(const Polygon2& poly) {
  Vec2 c = Vec2::Zero();
  for (int i = 0; i < poly.count; ++i) c += poly.v[i];
  return poly.count > 0 ? Vec2(c / poly.count) : c;
}

double lateral_keep_out(const std::vector<Vec2>& sole, double theta, double margin,
                        bool landing_left) {
  // Eq. (27a): the stance sole's lateral extent plus the rotated landing sole's, plus the margin.
  const double c = std::cos(theta), s = std::sin(theta);
  double stance_lo = kInf, stance_hi = -kInf, land_lo = kInf, land_hi = -kInf;
  for (const Vec2& v : sole) {
    stance_lo = std::min(stance_lo, v.y());
    stance_hi = std::max(stance_hi, v.y());
    const double y = s * v.x() + c * v.y();
    land_lo = std::min(land_lo, y);
    land_hi = std::max(land_hi, y);
  }
  return (landing_left ? stance_hi - land_lo : land_hi - stance_lo) + margin;
}

double max_lateral_keep_out(const std::vector<Vec2>& sole, double max_turn, double margin) {
  constexpr double kPiRad = 3.14159265358979323846;
  double h = -kInf;
  const auto at = [&](double th) {
    if (!(std::abs(th) <= max_turn)) return;
    h = std::max(
        {h, lateral_keep_out(sole, th, margin, true), lateral_keep_out(sole, th, margin, false)});
  };
  at(max_turn);
  at(-max_turn);
  at(0.0);
  // (R(θ)v)_y = sinθ v_x + cosθ v_y is stationary where tanθ = v_x / v_y (mod π).
  for (const Vec2& v : sole) {
    const double th = std::atan2(v.x(), v.y());
    for (double k : {-2.0, -1.0, 0.0, 1.0, 2.0}) at(th + k * kPiRad);
  }
  return h;
}

std::vector<Vec2> narrowed_sole(const std::vector<Vec2>& sole, double width_error,
                                const char* field) {
  double lo = kInf, hi = -kInf;
  for (const Vec2& v : sole) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  const double w = hi - lo;
  if (sole.empty() || !(width_error >= 0.0 && width_error < w))
    fail_field(field, format_number(width_error),
               "in [0, " + format_number(std::max(0.0, w)) + ") m, the sole's width");
  const double mid = 0.5 * (lo + hi), k = (w - width_error) / w;
  std::vector<Vec2> out = sole;
  for (Vec2& v : out) v.y() = mid + k * (v.y() - mid);
  return out;
}

bool make_region(const Polygon2& poly, const Vec2& origin, double margin, SupportRegion& r) {
  r = SupportRegion{};
  const int ne = poly.count;
  if (ne < 3) return false;
  std::array<Vec2, Polygon2::kMaxVertices> nrm{};
  std::array<double, Polygon2::kMaxVertices> off{};
  for (int i = 0; i < ne; ++i) {
    const Vec2 e = poly.v[(i + 1) % ne] - poly.v[i];
    const double len = e.norm();
    if (!(len > 1e-12)) return false;
    nrm[i] = Vec2(e.y(), -e.x()) / len;
    off[i] = nrm[i].dot(poly.v[i] - origin) - margin;
  }
  std::array<bool, Polygon2::kMaxVertices> used{};
  for (int i = 0; i < ne; ++i) {
    if (used[i]) continue;
    used[i] = true;
    int opp = -1;
    for (int k = i + 1; k < ne; ++k)
      if (!used[k] && opp < 0 && nrm[i].dot(nrm[k]) < -1.0 + 1e-9) opp = k;
    if (r.count >= SupportRegion::kMax) {
      r = SupportRegion{};
      return false;
    }
    r.normal[r.count] = nrm[i];
    r.hi[r.count] = off[i];
    r.lo[r.count] = -kInf;
    if (opp >= 0) {
      used[opp] = true;
      r.lo[r.count] = -off[opp];
    }
    if (r.lo[r.count] > r.hi[r.count]) {
      r = SupportRegion{};
      return false;
    }
    ++r.count;
  }
  // The shrunk region must contain the origin (the footstep point or the double-support point):
  // a region that does not is empty or of no use as a support, whatever its other slabs.
  for (int d = 0; d < r.count; ++d)
    if (r.hi[d] < 0.0 || r.lo[d] > 0.0) {
      r = SupportRegion{};
      return false;
    }
  return true;
}

SupportRegion region_of(const Polygon2& poly, const Vec2& origin, double margin) {
  SupportRegion r;
  if (!make_region(poly, origin, margin, r))
    fail_field("support polygon",
               std::to_string(poly.count) + " vertices with margin " + format_number(margin),
               "a convex polygon of at most 16 edges that the margin (cop_margin) does not empty");
  return r;
}

SupportRegion rotated(const SupportRegion& r, double yaw) {
  SupportRegion out = r;
  const Mat2 R = rotation2(yaw);
  for (int d = 0; d < r.count; ++d) out.normal[d] = R * r.normal[d];
  return out;
}

bool region_contains(const SupportRegion& r, const Vec2& origin, const Vec2& p, double tol) {
  for (int d = 0; d < r.count; ++d) {
    const double v = r.normal[d].dot(p - origin);
    if (v > r.hi[d] + tol || v < r.lo[d] - tol) return false;
  }
  return true;
}

}  // namespace cpwalk
