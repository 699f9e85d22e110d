// GoogleTest checks shared by the closed-loop tests of both plants: every command segment of a
// scenario tracked within a tolerance, and the measured ZMP inside the support polygon.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "run_checks.hpp"

namespace cpwalk::testing {

/// Every command segment of `sc` tracked within `tol` (m/s and rad/s, stride-averaged,
/// tracking_error); returns the worst error over the segments and axes.
inline double expect_segments_tracked(const Scenario& sc, const RunLog& log, double tol) {
  double worst = 0.0;
  for (std::size_t s = 0; s < sc.commands.size(); ++s) {
    const CommandSegment& c = sc.commands[s];
    const double t1 = s + 1 < sc.commands.size() ? sc.commands[s + 1].t : sc.duration;
    const SegmentError e = tracking_error(log, c.t, t1, c.vx, c.vy, c.wz);
    EXPECT_GT(e.samples, 10) << "segment " << s;
    EXPECT_LE(std::abs(e.vx), tol) << "segment " << s;
    EXPECT_LE(std::abs(e.vy), tol) << "segment " << s;
    EXPECT_LE(std::abs(e.wz), tol) << "segment " << s;
    worst = std::max({worst, std::abs(e.vx), std::abs(e.vy), std::abs(e.wz)});
  }
  return worst;
}

/// At least `fraction` of the cycles have the measured ZMP within `tol` of the support polygon.
inline void expect_measured_zmp_inside(const RunLog& log, double tol, double fraction) {
  EXPECT_GE(cycles_within(log, "zmp", tol), fraction * log.rows())
      << "worst " << worst_outside(log, "zmp") << " m outside";
}

}  // namespace cpwalk::testing
