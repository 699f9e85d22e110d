#pragma once
// Closed-loop checks of walking by the hands (admittance), shared by the ideal-robot
// (tests/scenario/test_interaction.cpp) and the full-robot
// (tests/mujoco/test_interaction_mujoco.cpp) tests: the acceptance of issue 4 §3 as properties of a
// run log.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "run_checks.hpp"

namespace cpwalk::testing {

inline double mean_of(const RunLog& log, const std::string& col, double t0, double t1) {
  const auto t = log.column("t"), v = log.column(col);
  double s = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0 && t[k] < t1) s += v[k], ++n;
  return n ? s / n : 0.0;
}

/// The admittance's steady state for a force (N) or a vertical torque (N·m) on the hands.
inline double admittance_steady_state(const AdmittanceSettings& a, double amount, bool yaw) {
  return yaw ? dead_zone(amount / a.yaw_damping, a.yaw_dead_zone)
             : dead_zone(amount / a.damping, a.dead_zone);
}

/// Every force of `sc` (one axis each: forward, sideways or a vertical torque) makes the robot
/// walk or turn at the admittance's steady state within 25% (stride-averaged, second half of the
/// force), the feedback velocity is that steady state within 10%, and 3 s after the force ends
/// the robot steps in place again (< 0.02 m/s, < 0.02 rad/s).
inline void expect_walks_where_the_hands_are_pulled(const RunLog& log, const Scenario& sc) {
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  for (const ExternalForce& f : sc.forces) {
    const bool yaw = f.torque[2] != 0.0, forward = !yaw && f.force[0] != 0.0;
    const double amount = yaw ? f.torque[2] : forward ? f.force[0] : f.force[1];
    const double want = admittance_steady_state(sc.admittance, amount, yaw);
    ASSERT_GT(std::abs(want), 0.01) << "a force inside the dead-zone tests nothing";
    const double t0 = f.t + 0.5 * f.duration, t1 = f.t + f.duration;
    const SegmentError e = tracking_error(log, t0, t1, 0, 0, 0, 0.0);
    ASSERT_GT(e.samples, 0);
    const double got = yaw ? e.wz : forward ? e.vx : e.vy;
    EXPECT_NEAR(got, want, 0.25 * std::abs(want)) << "force at t = " << f.t;
    const double fb = mean_of(log, yaw ? "fb_wz" : forward ? "fb_vx" : "fb_vy", t0, t1);
    EXPECT_NEAR(fb, want, 0.1 * std::abs(want)) << "force at t = " << f.t;
    const SegmentError after = tracking_error(log, t1 + 3.0 - 2 * sc.controller.step_duration,
                                              t1 + 3.0 + 0.2, 0, 0, 0, 0.0);
    EXPECT_LT(std::hypot(after.vx, after.vy), 0.02) << "force at t = " << f.t;
    EXPECT_LT(std::abs(after.wz), 0.02) << "force at t = " << f.t;
  }
}

/// transport.yaml: the partner pulls straight ahead until 10 s, turns to the heading of its last
/// pull by 16 s and lets go at the end of that pull. The robot walks straight before the turn,
/// along the partner's new heading after it (direction within 0.15 rad, trunk yaw within
/// 0.1 rad, speed within 25% of the admittance's steady state), and steps in place 3 s after
/// the partner lets go.
inline void expect_follows_the_partner(const RunLog& log, const Scenario& sc) {
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const ExternalForce& last = sc.forces.back();
  const double heading = std::atan2(last.force[1], last.force[0]);
  const double release = last.t + last.duration;
  const auto t = log.column("t"), x = log.column("com_x"), y = log.column("com_y"),
             yaw = log.column("yaw");
  auto at = [&](double tt) {
    return static_cast<std::size_t>(std::lround(tt / log.sampling_time));
  };
  const double T2 = 2 * sc.controller.step_duration;  // stride-aligned windows
  const std::size_t a0 = at(10.0 - 3 * T2), a1 = at(10.0), b0 = at(release - 4 * T2),
                    b1 = at(release);
  ASSERT_LT(b1, t.size());
  EXPECT_NEAR(std::atan2(y[a1] - y[a0], x[a1] - x[a0]), 0.0, 0.1);
  EXPECT_NEAR(std::atan2(y[b1] - y[b0], x[b1] - x[b0]), heading, 0.15);
  EXPECT_NEAR(yaw[b1], heading, 0.1);
  const double speed = std::hypot(y[b1] - y[b0], x[b1] - x[b0]) / (t[b1] - t[b0]);
  const double want =
      admittance_steady_state(sc.admittance, std::hypot(last.force[0], last.force[1]), false);
  EXPECT_NEAR(speed, want, 0.25 * want);
  const SegmentError after = tracking_error(log, release + 3.0 - T2, release + 3.2, 0, 0, 0, 0.0);
  EXPECT_LT(std::hypot(after.vx, after.vy), 0.02);
  EXPECT_LT(std::abs(after.wz), 0.02);
}

/// No force: the feedback stays inside the dead-zone (exactly zero) and the stride-averaged CoM
/// moves less than 5 cm from where it was after the first stride.
inline void expect_no_drift(const RunLog& log, const Scenario& sc, double from = 0.0) {
  ASSERT_FALSE(log.fallen);
  const auto t = log.column("t"), x = log.column("com_x"), y = log.column("com_y");
  const auto fbx = log.column("fb_vx"), fby = log.column("fb_vy"), fbw = log.column("fb_wz");
  const int w = static_cast<int>(std::lround(2 * sc.controller.step_duration / log.sampling_time));
  auto stride_mean = [&](std::size_t k) {
    Vec2 m = Vec2::Zero();
    for (std::size_t i = k - w; i < k; ++i) m += Vec2(x[i], y[i]);
    return Vec2(m / w);
  };
  const std::size_t k0 = static_cast<std::size_t>(std::lround(from / log.sampling_time)) + w;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(fbx[k], 0.0) << t[k];
    EXPECT_EQ(fby[k], 0.0) << t[k];
    EXPECT_EQ(fbw[k], 0.0) << t[k];
    if (k >= k0) EXPECT_LT((stride_mean(k) - stride_mean(k0)).norm(), 0.05) << t[k];
  }
}

}  // namespace cpwalk::testing
