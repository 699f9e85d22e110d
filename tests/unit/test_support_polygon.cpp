// Support polygons and their slab regions (model/support_polygon.hpp), the form in which eq. (29)
// enters the QP. Geometry is checked against independent computations written here (signed
// distances to edge lines, dense boundary sampling).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/model/support_polygon.hpp"

using cpwalk::Polygon2;
using cpwalk::Pose2;
using cpwalk::SupportRegion;
using cpwalk::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<Vec2> kSole{{0.08, -0.036}, {0.08, 0.036}, {-0.08, 0.036}, {-0.08, -0.036}};

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// max over edges of the signed distance of p beyond the edge line (≤ 0 inside), written here
double outside_by(const Polygon2& P, const Vec2& p) {
  double w = -1e300;
  for (int i = 0; i < P.count; ++i) {
    const Vec2 a = P.v[i], b = P.v[(i + 1) % P.count];
    const Vec2 e = (b - a).normalized();
    w = std::max(w, -cross(e, p - a));  // CCW: inside is to the left of each edge
  }
  return w;
}

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  const double t = std::clamp(e.dot(p - a) / e.squaredNorm(), 0.0, 1.0);
  return (a + t * e - p).norm();
}

double boundary_distance(const Polygon2& P, const Vec2& p) {
  double d = 1e300;
  for (int i = 0; i < P.count; ++i)
    d = std::min(d, segment_distance(P.v[i], P.v[(i + 1) % P.count], p));
  return d;
}

void expect_ccw_convex(const Polygon2& P) {
  ASSERT_GE(P.count, 3);
  for (int i = 0; i < P.count; ++i) {
    const Vec2 a = P.v[i], b = P.v[(i + 1) % P.count], c = P.v[(i + 2) % P.count];
    EXPECT_GT(cross(b - a, c - b), 0.0) << "vertex " << (i + 1) % P.count;  // strictly left turn
  }
  // winds once: the turning angles add up to 2π
  double turn = 0.0;
  for (int i = 0; i < P.count; ++i) {
    const Vec2 e0 = P.v[(i + 1) % P.count] - P.v[i];
    const Vec2 e1 = P.v[(i + 2) % P.count] - P.v[(i + 1) % P.count];
    turn += std::atan2(cross(e0, e1), e0.dot(e1));
  }
  EXPECT_NEAR(turn, 2 * kPi, 1e-9);
}

Polygon2 random_hull(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  std::vector<Vec2> pts(n);
  for (Vec2& p : pts) p = Vec2(u(rng), u(rng));
  return cpwalk::convex_hull(pts.data(), n);
}

}  // namespace

TEST(support_polygon, ConvexHullOfRandomPoints) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + static_cast<int>(rng() % (Polygon2::kMaxVertices - 2));  // 3..16 points
    std::vector<Vec2> pts(n);
    for (Vec2& p : pts) p = Vec2(u(rng), u(rng));
    const Polygon2 H = cpwalk::convex_hull(pts.data(), n);
    expect_ccw_convex(H);
    for (const Vec2& p : pts) EXPECT_LE(outside_by(H, p), 1e-12);  // every point inside
    for (int i = 0; i < H.count; ++i) {                            // vertices are input points
      bool found = false;
      for (const Vec2& p : pts) found |= (p - H.v[i]).norm() == 0.0;
      EXPECT_TRUE(found);
    }
  }
  // collinear and duplicate points do not create vertices
  std::vector<Vec2> sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {1, 0.5}, {0, 0}, {0.5, 0.5}};
  const Polygon2 S = cpwalk::convex_hull(sq.data(), static_cast<int>(sq.size()));
  EXPECT_EQ(S.count, 4);
  expect_ccw_convex(S);
}

TEST(support_polygon, HullOfTwoSoles) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.05, 0.05), yaw(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 left{u(rng), 0.075 + u(rng), yaw(rng)}, right{u(rng), -0.075 + u(rng), yaw(rng)};
    const Polygon2 L = cpwalk::place_polygon(kSole, left), R = cpwalk::place_polygon(kSole, right);
    ASSERT_EQ(L.count, 4);
    // place_polygon: rigid motion of the sole
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR((L.v[i] - (left.position() + cpwalk::rotation2(left.yaw) * kSole[i])).norm(), 0,
                  1e-15);
    const Polygon2 H = cpwalk::hull_of(L, R);
    expect_ccw_convex(H);
    EXPECT_LE(H.count, 8);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LE(outside_by(H, L.v[i]), 1e-12);
      EXPECT_LE(outside_by(H, R.v[i]), 1e-12);
    }
    // the midpoint of the sole centres is strictly inside (the double-support reference point)
    EXPECT_LT(outside_by(H, 0.5 * (left.position() + right.position())), -0.01);
  }
  // parallel feet side by side: the hull is the bounding rectangle
  const Polygon2 H = cpwalk::hull_of(cpwalk::place_polygon(kSole, Pose2{0, 0.075, 0}),
                                     cpwalk::place_polygon(kSole, Pose2{0, -0.075, 0}));
  EXPECT_EQ(H.count, 4);
}

TEST(support_polygon, ClosestPointAndDistance) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int trial = 0; trial < 30; ++trial) {
    const Polygon2 P = random_hull(rng, 3 + static_cast<int>(rng() % 10));
    // dense boundary sample
    std::vector<Vec2> bnd;
    for (int i = 0; i < P.count; ++i)
      for (int k = 0; k < 400; ++k)
        bnd.push_back(P.v[i] + (k / 400.0) * (P.v[(i + 1) % P.count] - P.v[i]));
    for (int q = 0; q < 50; ++q) {
      const Vec2 p(u(rng), u(rng));
      const Vec2 c = cpwalk::closest_point(P, p);
      const double out = outside_by(P, p);
      if (out <= 0.0) {
        EXPECT_EQ(c, p);  // inside: itself
        EXPECT_EQ(cpwalk::distance_to(P, p), 0.0);
        EXPECT_NEAR(cpwalk::edge_distance(P, p), out, 1e-12);
        continue;
      }
      EXPECT_LT(boundary_distance(P, c), 1e-12);  // on the boundary
      const double d = (c - p).norm();
      double best = 1e300;
      for (const Vec2& b : bnd) best = std::min(best, (b - p).norm());
      EXPECT_LE(d, best + 1e-12);  // no sampled boundary point is closer
      EXPECT_NEAR(d, boundary_distance(P, p), 1e-12);
      EXPECT_NEAR(cpwalk::distance_to(P, p), d, 1e-15);
      // edge_distance: a lower bound of the distance, positive outside
      EXPECT_GT(cpwalk::edge_distance(P, p), 0.0);
      EXPECT_LE(cpwalk::edge_distance(P, p), d + 1e-12);
    }
  }
}

// A point is in the region iff it is inside the polygon shrunk by the margin
// (max_e signed distance beyond edge e ≤ −margin), on samples away from the shrunk boundary.
TEST(support_polygon, RegionMatchesShrunkPolygon) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> u(-0.25, 0.25), yaw(-kPi, kPi);
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Polygon2 P;
    Vec2 origin;
    if (trial % 3 == 0) {  // sole, placed
      const Pose2 pose{u(rng), u(rng), yaw(rng)};
      P = cpwalk::place_polygon(kSole, pose);
      origin = pose.position();
    } else if (trial % 3 == 1) {  // double support hull
      const Pose2 l{u(rng) * 0.2, 0.08, yaw(rng) * 0.2}, r{u(rng) * 0.2, -0.08, yaw(rng) * 0.2};
      P = cpwalk::hull_of(cpwalk::place_polygon(kSole, l), cpwalk::place_polygon(kSole, r));
      origin = 0.5 * (l.position() + r.position());
    } else {
      P = random_hull(rng, 4 + static_cast<int>(rng() % 5));
      Vec2 c = Vec2::Zero();
      for (int i = 0; i < P.count; ++i) c += P.v[i];
      origin = c / P.count;
    }
    const double margin = (trial % 4) * 0.004;
    SupportRegion r;
    if (!cpwalk::make_region(P, origin, margin, r)) {
      EXPECT_EQ(r.count, 0);
      continue;  // e.g. more than 8 slabs for a random hull; failure cases are tested below
    }
    EXPECT_LE(r.count, SupportRegion::kMax);
    for (int d = 0; d < r.count; ++d) EXPECT_NEAR(r.normal[d].norm(), 1.0, 1e-12);
    for (int q = 0; q < 400; ++q) {
      const Vec2 p = origin + Vec2(u(rng), u(rng)) * 0.6;
      const double s = outside_by(P, p) + margin;  // ≤ 0 iff inside the shrunk polygon
      if (std::abs(s) < 1e-9) continue;
      EXPECT_EQ(cpwalk::region_contains(r, origin, p, 0.0), s < 0.0)
          << "trial " << trial << " s=" << s;
      ++checked;
    }
    const SupportRegion r2 = cpwalk::region_of(P, origin, margin);
    EXPECT_EQ(r2.count, r.count);
  }
  EXPECT_GT(checked, 10000);
}

// rotated(region of the sole at the origin, yaw) is the region of the sole placed with that yaw,
// relative to its centre: the construction used for every future footstep in eq. (29).
TEST(support_polygon, RotatedRegions) {
  std::mt19937_64 rng(45);
  std::uniform_real_distribution<double> u(-0.2, 0.2), yaw(-4, 4);
  const double margin = 0.005;
  const SupportRegion base =
      cpwalk::region_of(cpwalk::place_polygon(kSole, Pose2{}), Vec2::Zero(), margin);
  EXPECT_EQ(base.count, 2);  // a rectangle: two two-sided slabs
  for (int trial = 0; trial < 50; ++trial) {
    const Pose2 pose{u(rng), u(rng), yaw(rng)};
    const SupportRegion r = cpwalk::rotated(base, pose.yaw);
    const Polygon2 P = cpwalk::place_polygon(kSole, pose);
    for (int q = 0; q < 300; ++q) {
      const Vec2 p = pose.position() + Vec2(u(rng), u(rng)) * 0.6;
      // in the sole frame: |x| ≤ 0.08 − m, |y| ≤ 0.036 − m
      const Vec2 loc = cpwalk::rotation2(pose.yaw).transpose() * (p - pose.position());
      const double s =
          std::max(std::abs(loc.x()) - (0.08 - margin), std::abs(loc.y()) - (0.036 - margin));
      if (std::abs(s) < 1e-9) continue;
      EXPECT_EQ(cpwalk::region_contains(r, pose.position(), p, 0.0), s < 0.0);
      EXPECT_EQ(s < 0.0, outside_by(P, p) + margin < 0.0);
      // tolerance of region_contains widens every slab by tol
      EXPECT_TRUE(cpwalk::region_contains(r, pose.position(), p, std::max(s, 0.0) + 1e-9));
    }
  }
}

TEST(support_polygon, RegionFailures) {
  const Polygon2 sole = cpwalk::place_polygon(kSole, Pose2{});
  SupportRegion r;
  // margin larger than half the sole width empties it
  EXPECT_FALSE(cpwalk::make_region(sole, Vec2::Zero(), 0.037, r));
  EXPECT_EQ(r.count, 0);
  EXPECT_THROW(cpwalk::region_of(sole, Vec2::Zero(), 0.037), cpwalk::ConfigError);
  EXPECT_TRUE(cpwalk::make_region(sole, Vec2::Zero(), 0.035, r));
  // a triangle emptied by the margin (inradius of this triangle: 0.1/(2+√2)·... < 0.05)
  Polygon2 tri;
  tri.count = 3;
  tri.v[0] = Vec2(0, 0);
  tri.v[1] = Vec2(0.1, 0);
  tri.v[2] = Vec2(0, 0.1);
  const Vec2 incentre(0.1 / (2 + std::sqrt(2.0)), 0.1 / (2 + std::sqrt(2.0)));
  EXPECT_TRUE(cpwalk::make_region(tri, incentre, 0.02, r));
  EXPECT_EQ(r.count, 3);
  EXPECT_FALSE(cpwalk::make_region(tri, incentre, 0.05, r));
  EXPECT_THROW(cpwalk::region_of(tri, incentre, 0.05), cpwalk::ConfigError);
  // fewer than 3 vertices
  Polygon2 seg;
  seg.count = 2;
  seg.v[1] = Vec2(1, 0);
  EXPECT_FALSE(cpwalk::make_region(seg, Vec2::Zero(), 0.0, r));
  EXPECT_THROW(cpwalk::region_of(seg, Vec2::Zero(), 0.0), cpwalk::ConfigError);
  // more slabs than SupportRegion::kMax: a regular 9-gon has no parallel edges
  Polygon2 nine;
  nine.count = 9;
  for (int i = 0; i < 9; ++i)
    nine.v[i] = Vec2(std::cos(2 * kPi * i / 9), std::sin(2 * kPi * i / 9));
  EXPECT_FALSE(cpwalk::make_region(nine, Vec2::Zero(), 0.0, r));
  EXPECT_THROW(cpwalk::region_of(nine, Vec2::Zero(), 0.0), cpwalk::ConfigError);
  // a regular 16-gon has 8 pairs of parallel edges: 8 slabs
  Polygon2 sixteen;
  sixteen.count = 16;
  for (int i = 0; i < 16; ++i)
    sixteen.v[i] = Vec2(std::cos(2 * kPi * i / 16), std::sin(2 * kPi * i / 16));
  EXPECT_TRUE(cpwalk::make_region(sixteen, Vec2::Zero(), 0.0, r));
  EXPECT_EQ(r.count, 8);
}

TEST(support_polygon, NarrowedSoleKeepsLengthAndMiddle) {
  // An asymmetric sole (a pentagon, lateral extent [-0.03, 0.05]): 2 cm narrower in total.
  const std::vector<Vec2> sole{
      {0.1, -0.03}, {0.1, 0.05}, {-0.05, 0.05}, {-0.08, 0.01}, {-0.05, -0.03}};
  const std::vector<Vec2> n = cpwalk::narrowed_sole(sole, 0.02);
  ASSERT_EQ(n.size(), sole.size());
  double lo = 1, hi = -1;
  for (std::size_t i = 0; i < n.size(); ++i) {
    EXPECT_EQ(n[i].x(), sole[i].x()) << "the length is kept";
    lo = std::min(lo, n[i].y());
    hi = std::max(hi, n[i].y());
  }
  EXPECT_NEAR(hi - lo, 0.06, 1e-15);
  EXPECT_NEAR(0.5 * (hi + lo), 0.01, 1e-15) << "about the middle of the lateral extent";
  EXPECT_NEAR(n[3].y(), 0.01, 1e-15) << "a vertex on the middle line stays";
  EXPECT_EQ(cpwalk::narrowed_sole(sole, 0.0), sole);
  EXPECT_THROW(cpwalk::narrowed_sole(sole, 0.08), cpwalk::ConfigError);
  EXPECT_THROW(cpwalk::narrowed_sole(sole, -0.01), cpwalk::ConfigError);
  EXPECT_THROW(cpwalk::narrowed_sole({}, 0.01), cpwalk::ConfigError);
}

// ---------------------------------------------------------------- lateral keep-out, eq. (27a)

// For the rectangular sole the bound is the closed form 0.036 + 0.08|sin θ| + 0.036 cos θ + c; a
// landing sole at exactly Δy = h(θ), any Δx, is at least c from the stance sole (vertex test
// along the stance y axis: every landing vertex is at y ≥ stance top + c).
TEST(lateral_keep_out, ClosedFormAndSeparation) {
  const std::vector<Vec2> sole{{0.08, -0.036}, {0.08, 0.036}, {-0.08, 0.036}, {-0.08, -0.036}};
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> th(-1.5, 1.5), dx(-0.3, 0.3);
  for (int i = 0; i < 200; ++i) {
    const double t = th(rng), c = 0.01, x = dx(rng);
    const double want = 0.036 + 0.08 * std::abs(std::sin(t)) + 0.036 * std::cos(t) + c;
    for (bool left : {true, false}) {
      const double h = cpwalk::lateral_keep_out(sole, t, c, left);
      EXPECT_NEAR(h, want, 1e-12);
      const Polygon2 p = cpwalk::place_polygon(sole, Pose2{x, left ? h : -h, t});
      for (int k = 0; k < p.count; ++k)
        EXPECT_GE(left ? p.v[k].y() : -p.v[k].y(), 0.036 + c - 1e-12);
    }
  }
}

// The exact maximum over |θ| ≤ l_θ equals a dense sampling of it, for an asymmetric sole too.
TEST(lateral_keep_out, MaximumOverTheTurnRange) {
  const std::vector<Vec2> asym{{0.1, -0.03}, {0.06, 0.05}, {-0.07, 0.04}, {-0.09, -0.04}};
  for (double lt : {0.1, 0.55, 1.2, 1.5707963267948966}) {
    double dense = -1e9;
    for (int i = 0; i <= 20000; ++i) {
      const double t = -lt + 2 * lt * i / 20000.0;
      for (bool left : {true, false})
        dense = std::max(dense, cpwalk::lateral_keep_out(asym, t, 0.01, left));
    }
    const double h = cpwalk::max_lateral_keep_out(asym, lt, 0.01);
    EXPECT_GE(h, dense - 1e-12) << lt;
    EXPECT_NEAR(h, dense, 1e-6) << lt;
  }
}
