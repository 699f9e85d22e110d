// Regression: make_region once returned true for a region that the margin had emptied, when the
// origin violated only a two-sided slab of a polygon that also has one-sided slabs.

#include <gtest/gtest.h>

#include "cpwalk/model/support_polygon.hpp"

using namespace cpwalk;

TEST(SupportPolygonMargin, MarginEmptyingATrapezoidIsReported) {
  // Trapezoid: base y = 0 (x in [0, 1]), top y = 1 (x in [0.495, 0.505]): one two-sided slab
  // (the parallel base and top) and two one-sided slanted edges. Its inradius is about 0.31, so
  // a margin of 0.35 empties it. The origin (0.5, 0.1) is inside the polygon, 0.40 m from the
  // slanted edges (their one-sided slabs keep hi > 0) but only 0.1 m above the base.
  Polygon2 P;
  P.count = 4;
  P.v[0] = Vec2(0, 0);
  P.v[1] = Vec2(1, 0);
  P.v[2] = Vec2(0.505, 1);
  P.v[3] = Vec2(0.495, 1);
  const Vec2 origin(0.5, 0.1);
  SupportRegion r;
  EXPECT_FALSE(make_region(P, origin, 0.35, r)) << "accepted an empty region";
  EXPECT_EQ(r.count, 0);
  // With a margin the trapezoid can take, the region is accepted and matches the shrunk polygon
  // at the origin.
  ASSERT_TRUE(make_region(P, origin, 0.05, r));
  EXPECT_TRUE(region_contains(r, origin, origin, 0.0));
  EXPECT_FALSE(region_contains(r, origin, Vec2(0.5, 0.04), 0.0));
}
