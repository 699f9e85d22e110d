// Swing-foot trajectories (gait/swing_foot.hpp): quintic boundary conditions, the swing profile
// (rest at lift-off and touch-down, apex at mid-step), C² continuity across a re-plan, landing on
// the last landing pose, yaw unwrapping across ±π.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "cpwalk/gait/swing_foot.hpp"

using cpwalk::Pose2;
using cpwalk::Quintic;
using cpwalk::SwingFootState;
using cpwalk::SwingFootTrajectory;
using cpwalk::Vec3;

namespace {
constexpr double kPi = 3.14159265358979323846;
// Tolerances: the quintic is evaluated in double precision on t ≤ 1 s with coefficients up to
// ~1e4 (accelerations of 1e2 over 0.05 s): 1e-9 absolute on p, v, a is several orders above
// round-off and far below anything physical.
constexpr double kTol = 1e-9;
}  // namespace

TEST(swing_foot, QuinticBoundaryConditions) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1, 1), dur(0.05, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double p0 = u(rng), v0 = u(rng), a0 = 5 * u(rng);
    const double p1 = u(rng), v1 = u(rng), a1 = 5 * u(rng), T = dur(rng);
    const Quintic q = Quintic::between(p0, v0, a0, p1, v1, a1, T);
    const Vec3 s0 = q.evaluate(0.0), s1 = q.evaluate(T);
    EXPECT_NEAR(s0(0), p0, kTol);
    EXPECT_NEAR(s0(1), v0, kTol);
    EXPECT_NEAR(s0(2), a0, kTol);
    EXPECT_NEAR(s1(0), p1, kTol * 10);
    EXPECT_NEAR(s1(1), v1, kTol * 10);
    EXPECT_NEAR(s1(2), a1, kTol * 100);
    // the derivatives returned are those of the position (central differences at mid-time)
    const double t = 0.37 * T, h = 1e-5;
    // (truncation error h²/6·|p'''| relative ~1e-7 for these coefficients: relative 1e-6)
    const Vec3 st = q.evaluate(t);
    EXPECT_NEAR(st(1), (q.evaluate(t + h)(0) - q.evaluate(t - h)(0)) / (2 * h),
                1e-6 * (1 + std::abs(st(1))));
    EXPECT_NEAR(st(2), (q.evaluate(t + h)(1) - q.evaluate(t - h)(1)) / (2 * h),
                1e-6 * (1 + std::abs(st(2))));
    // clamped outside [0, T]
    EXPECT_EQ(q.evaluate(-1.0), s0);
    EXPECT_EQ(q.evaluate(T + 1.0), s1);
  }
  const Quintic c = Quintic::between(1, 2, 3, 4, 5, 6, 0.0);  // non-positive duration: constant p1
  EXPECT_EQ(c.evaluate(0.3), Vec3(4, 0, 0));
}

TEST(swing_foot, HeightProfile) {
  for (double Tsp : {0.4, 0.64}) {
    for (double apex : {0.028, 0.05}) {
      const Vec3 z0 = SwingFootTrajectory::height_profile(0.0, Tsp, apex);
      const Vec3 z1 = SwingFootTrajectory::height_profile(Tsp, Tsp, apex);
      const Vec3 zm = SwingFootTrajectory::height_profile(0.5 * Tsp, Tsp, apex);
      EXPECT_NEAR(z0.norm(), 0.0, kTol);
      EXPECT_NEAR(z1.norm(), 0.0, kTol);
      EXPECT_NEAR(zm(0), apex, kTol);
      EXPECT_NEAR(zm(1), 0.0, kTol);
      // continuous at lift-off, touch-down and mid-step, non-negative, apex is the maximum
      for (double e : {1e-7}) {
        EXPECT_NEAR(SwingFootTrajectory::height_profile(e, Tsp, apex)(0), 0.0, 1e-9);
        EXPECT_NEAR(SwingFootTrajectory::height_profile(Tsp - e, Tsp, apex)(0), 0.0, 1e-9);
        const Vec3 a = SwingFootTrajectory::height_profile(0.5 * Tsp - e, Tsp, apex);
        const Vec3 b = SwingFootTrajectory::height_profile(0.5 * Tsp + e, Tsp, apex);
        EXPECT_NEAR(a(0), b(0), 1e-8);
        EXPECT_NEAR(a(1), b(1), 1e-5);
        EXPECT_NEAR(a(2), b(2), 1e-3 * apex / (Tsp * Tsp) + 1e-6);
      }
      for (int k = 0; k <= 100; ++k) {
        const double z = SwingFootTrajectory::height_profile(k * Tsp / 100, Tsp, apex)(0);
        EXPECT_GE(z, -kTol);
        EXPECT_LE(z, apex + kTol);
      }
      EXPECT_EQ(SwingFootTrajectory::height_profile(-0.1, Tsp, apex), Vec3::Zero());
      EXPECT_EQ(SwingFootTrajectory::height_profile(Tsp + 0.1, Tsp, apex), Vec3::Zero());
    }
  }
}

// A swing with re-plans every 0.04 s towards moving targets: at rest at lift-off and touch-down,
// C² across each re-plan, lands exactly on the last landing pose.
TEST(swing_foot, ReplannedSwingIsSmoothAndLands) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const double Tsp = 0.64, apex = 0.028, t0 = 3.2, T = 0.04;
  for (int trial = 0; trial < 10; ++trial) {
    SwingFootTrajectory sw;
    const Pose2 lift{0.1, -0.07, 0.2};
    sw.start(lift, Tsp, apex, t0);
    EXPECT_DOUBLE_EQ(sw.t_start(), t0);
    EXPECT_DOUBLE_EQ(sw.t_end(), t0 + Tsp);
    // before any re-plan: at the lift-off pose, at rest
    const SwingFootState s0 = sw.evaluate(t0);
    EXPECT_NEAR(s0.position.x(), lift.x, kTol);
    EXPECT_NEAR(s0.position.y(), lift.y, kTol);
    EXPECT_NEAR(s0.position.z(), 0.0, kTol);
    EXPECT_NEAR(s0.yaw, lift.yaw, kTol);
    EXPECT_NEAR(s0.velocity.norm() + s0.acceleration.norm(), 0.0, kTol);
    EXPECT_NEAR(std::abs(s0.yaw_rate) + std::abs(s0.yaw_acc), 0.0, kTol);
    Pose2 target{0.35, 0.09, 0.4};
    for (int k = 0; k < 16; ++k) {
      const double t = t0 + k * T;
      const SwingFootState before = sw.evaluate(t);
      target = Pose2{target.x + u(rng), target.y + u(rng), target.yaw + 2 * u(rng)};
      sw.replan(t, target);
      const SwingFootState after = sw.evaluate(t);
      EXPECT_NEAR((before.position - after.position).norm(), 0.0, kTol) << k;
      EXPECT_NEAR((before.velocity - after.velocity).norm(), 0.0, kTol) << k;
      EXPECT_NEAR((before.acceleration - after.acceleration).norm(), 0.0, 1e-7) << k;
      EXPECT_NEAR(before.yaw, after.yaw, kTol);
      EXPECT_NEAR(before.yaw_rate, after.yaw_rate, kTol);
      EXPECT_NEAR(before.yaw_acc, after.yaw_acc, 1e-7);
      EXPECT_EQ(sw.landing(), target);
      // mid-step: the apex height (the height profile does not depend on re-plans)
      EXPECT_NEAR(sw.evaluate(t0 + 0.5 * Tsp).position.z(), apex, kTol);
    }
    const SwingFootState e = sw.evaluate(sw.t_end());
    EXPECT_NEAR(e.position.x(), target.x, kTol);
    EXPECT_NEAR(e.position.y(), target.y, kTol);
    EXPECT_NEAR(e.position.z(), 0.0, kTol);
    EXPECT_NEAR(std::remainder(e.yaw - target.yaw, 2 * kPi), 0.0, kTol);
    EXPECT_NEAR(e.velocity.norm() + e.acceleration.norm(), 0.0, 1e-6);
    EXPECT_NEAR(std::abs(e.yaw_rate) + std::abs(e.yaw_acc), 0.0, 1e-6);
    // after the end: the landing pose, at rest
    const SwingFootState late = sw.evaluate(sw.t_end() + 0.5);
    EXPECT_NEAR(late.position.x(), target.x, kTol);
    EXPECT_NEAR(late.position.y(), target.y, kTol);
    EXPECT_NEAR(late.position.z(), 0.0, kTol);
  }
}

// The landing yaw is reached the short way round: from 3.0 rad to −3.0 rad is +0.283 rad, not
// −6.0 rad; the yaw stays continuous (no 2π jump) and lands on the target modulo 2π.
TEST(swing_foot, YawUnwrapsAcrossPi) {
  for (double sign : {1.0, -1.0}) {
    SwingFootTrajectory sw;
    const double Tsp = 0.64, t0 = 0.0;
    const double y0 = sign * 3.0, y1 = -sign * 3.0;
    sw.start(Pose2{0, 0, y0}, Tsp, 0.028, t0);
    sw.replan(t0, Pose2{0.2, 0.1, y1});
    double prev = sw.evaluate(t0).yaw;
    double total = 0.0;
    for (int k = 1; k <= 64; ++k) {
      const double y = sw.evaluate(t0 + k * Tsp / 64).yaw;
      EXPECT_LT(std::abs(y - prev), 0.05);
      total += y - prev;
      prev = y;
    }
    EXPECT_NEAR(total, sign * (2 * kPi - 6.0), 1e-9);
    EXPECT_NEAR(std::remainder(sw.evaluate(t0 + Tsp).yaw - y1, 2 * kPi), 0.0, 1e-9);
    // a further re-plan mid-swing towards a wrapped target keeps the yaw continuous
    const double tm = t0 + 0.32;
    const double before = sw.evaluate(tm).yaw;
    sw.replan(tm, Pose2{0.2, 0.1, y1 + sign * 2 * kPi});
    EXPECT_NEAR(sw.evaluate(tm).yaw, before, 1e-12);
    EXPECT_NEAR(std::remainder(sw.evaluate(t0 + Tsp).yaw - y1, 2 * kPi), 0.0, 1e-9);
    EXPECT_LT(std::abs(sw.evaluate(t0 + Tsp).yaw - before), 0.3);
  }
}

TEST(swing_foot, ExtendedSwingLandsLaterAndStaysContinuous) {
  // Push recovery (WalkingController): the touch-down moves one cycle later, twice; the foot is
  // continuous (position, horizontal velocity) across each extension, never below the ground, and
  // at rest on the landing pose at the new end.
  SwingFootTrajectory sw;
  const double T = 0.04, Tsp = 0.64;
  sw.start(Pose2{0.0, 0.1, 0.0}, Tsp, 0.028, 1.0);
  const Pose2 landing{0.05, 0.1, 0.0};
  for (double t = 1.0; t < 1.0 + Tsp - T - 1e-9; t += T) sw.replan(t, landing);
  double t = 1.0 + Tsp - T;
  for (int k = 0; k < 2; ++k) {
    const SwingFootState before = sw.evaluate(t);
    const double end = sw.t_end();
    sw.extend(t, T);
    EXPECT_NEAR(sw.t_end(), end + T, 1e-12);
    const Pose2 farther{0.05 + 0.05 * (k + 1), 0.1, 0.0};
    sw.replan(t, farther);
    const SwingFootState after = sw.evaluate(t);
    EXPECT_NEAR((after.position - before.position).norm(), 0.0, kTol);
    EXPECT_NEAR(after.velocity.x() - before.velocity.x(), 0.0, kTol);
    for (double s = t; s <= sw.t_end() + 1e-9; s += 0.002)
      EXPECT_GE(sw.evaluate(s).position.z(), 0.0);
    t += T;
  }
  const SwingFootState end = sw.evaluate(sw.t_end());
  EXPECT_NEAR(end.position.x(), 0.15, kTol);
  EXPECT_NEAR(end.position.z(), 0.0, kTol);
  EXPECT_NEAR(end.velocity.norm(), 0.0, kTol);
  // No extension after the touch-down.
  const double e = sw.t_end();
  sw.extend(e + 0.01, T);
  EXPECT_EQ(sw.t_end(), e);
}

TEST(swing_foot, RetimedSwingLandsEarlierOrLaterAndStaysContinuous) {
  // Step timing adaptation (docs/formulation.md, "Step timing"): the touch-down moves earlier
  // (mid-swing) and later; the height stays continuous and above the ground, and the foot lands
  // at rest on the landing pose at the new end.
  const double T = 0.04, Tsp = 0.64;
  for (const double new_end : {1.0 + 0.36, 1.0 + 0.80}) {
    SwingFootTrajectory sw;
    sw.start(Pose2{0.0, 0.1, 0.0}, Tsp, 0.028, 1.0);
    const Pose2 landing{0.1, 0.1, 0.0};
    double t = 1.0;
    for (; t < 1.2 - 1e-9; t += T) sw.replan(t, landing);
    const SwingFootState before = sw.evaluate(t);
    sw.retime(t, new_end);
    EXPECT_NEAR(sw.t_end(), new_end, 1e-12);
    sw.replan(t, landing);
    const SwingFootState after = sw.evaluate(t);
    EXPECT_NEAR((after.position - before.position).norm(), 0.0, kTol);
    EXPECT_NEAR(after.velocity.x() - before.velocity.x(), 0.0, kTol);
    double top = 0.0;
    for (double s = t; s <= sw.t_end() + 1e-9; s += 0.002) {
      EXPECT_GE(sw.evaluate(s).position.z(), 0.0);
      top = std::max(top, sw.evaluate(s).position.z());
    }
    EXPECT_NEAR(top, 0.028, 1e-3);  // the apex is still reached (retimed at 0.2 s, before it)
    for (; t < sw.t_end() - 1e-9; t += T) sw.replan(t, landing);
    const SwingFootState end = sw.evaluate(sw.t_end());
    EXPECT_NEAR(end.position.x(), 0.1, kTol);
    EXPECT_NEAR(end.position.z(), 0.0, kTol);
    EXPECT_NEAR(end.velocity.norm(), 0.0, kTol);
  }
}

// ---------------------------------------------------------------- safe swing paths (eq. S2)

namespace {
using cpwalk::SwingKeepOut;
using cpwalk::Vec2;

SwingKeepOut sole_keep_out(const Pose2& stance, double margin) {
  SwingKeepOut k;
  const Vec2 v[4] = {{0.08, -0.036}, {0.08, 0.036}, {-0.08, 0.036}, {-0.08, -0.036}};
  for (int i = 0; i < 4; ++i) k.sole[i] = v[i];
  k.count = 4;
  k.stance = stance;
  k.margin = margin;
  return k;
}

// Brute force: the smallest distance between points sampled densely on the two boundaries (an
// upper bound within the sample spacing), 0 when a vertex of one is inside the other.
double brute_distance(const Vec2* a, int na, const Vec2* b, int nb, double& spacing) {
  const auto inside = [](const Vec2& p, const Vec2* q, int n) {
    for (int i = 0; i < n; ++i) {
      const Vec2 e = q[(i + 1) % n] - q[i], r = p - q[i];
      if (e.x() * r.y() - e.y() * r.x() < 0) return false;
    }
    return true;
  };
  for (int i = 0; i < na; ++i)
    if (inside(a[i], b, nb)) return 0.0;
  for (int i = 0; i < nb; ++i)
    if (inside(b[i], a, na)) return 0.0;
  const int S = 100;
  std::vector<Vec2> pa, pb;
  spacing = 0.0;
  for (auto [p, n, out] : {std::tuple{a, na, &pa}, std::tuple{b, nb, &pb}})
    for (int i = 0; i < n; ++i) {
      const Vec2 e = p[(i + 1) % n] - p[i];
      spacing = std::max(spacing, e.norm() / S);
      for (int s = 0; s < S; ++s) out->push_back(p[i] + (s / double(S)) * e);
    }
  double d = 1e300;
  for (const Vec2& p : pa)
    for (const Vec2& q : pb) d = std::min(d, (p - q).norm());
  return d;
}
}  // namespace

TEST(swing_foot, ConvexDistanceMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2), yaw(-kPi, kPi);
  const SwingKeepOut k0 = sole_keep_out(Pose2{}, 0.0);
  int disjoint = 0, overlapping = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const SwingKeepOut k = sole_keep_out(Pose2{u(rng), u(rng), yaw(rng)}, 0.0);
    const Pose2 p{u(rng), u(rng), yaw(rng)};
    Vec2 a[4], b[4];
    for (int i = 0; i < 4; ++i) {
      a[i] = k.stance.position() + cpwalk::rotation2(k.stance.yaw) * k0.sole[i];
      b[i] = p.position() + cpwalk::rotation2(p.yaw) * k0.sole[i];
    }
    double spacing = 0.0;
    const double want = brute_distance(a, 4, b, 4, spacing);
    const double got = cpwalk::sole_clearance(k, p);
    EXPECT_NEAR(got, cpwalk::convex_distance(a, 4, b, 4), 1e-15);
    if (got > 0.0) {
      ++disjoint;
      EXPECT_LE(got, want + 1e-12) << trial;
      EXPECT_GE(got, want - spacing) << trial;
    } else {
      ++overlapping;
      EXPECT_LE(want, spacing) << trial << ": overlap reported for disjoint soles";
    }
  }
  EXPECT_GT(disjoint, 30);
  EXPECT_GT(overlapping, 15);
}

// A swing that would pass over the stance sole's inner edge (the straight path comes within
// 2 mm of it, turning): re-planned every cycle with the keep-out, the path detours outwards and
// keeps the margin at every 5 ms sample, stays C² across re-plans and lands on the target.
TEST(swing_foot, DetourKeepsTheMarginAndStaysSmooth) {
  const double Tsp = 0.64, t0 = 1.0, T = 0.04, margin = 0.015;
  const SwingKeepOut k = sole_keep_out(Pose2{0.0, -0.038, 0.0}, margin);
  SwingFootTrajectory sw;
  const Pose2 lift{-0.2, 0.04, 0.5}, target{0.2, 0.04, -0.5};
  sw.start(lift, Tsp, 0.028, t0);
  SwingFootTrajectory plain = sw;
  plain.replan(t0, target);
  double straight = 1e9;
  for (double t = t0; t <= t0 + Tsp; t += 0.005) {
    const SwingFootState s = plain.evaluate(t);
    straight = std::min(straight, sole_clearance(k, Pose2{s.position.x(), s.position.y(), s.yaw}));
  }
  ASSERT_LT(straight, 0.5 * margin) << "the test path does not need a detour";
  for (int c = 0; c < 16; ++c) {
    const double t = t0 + c * T;
    const SwingFootState before = sw.evaluate(t);
    sw.replan(t, target, &k);
    const SwingFootState after = sw.evaluate(t);
    EXPECT_NEAR((before.position - after.position).norm(), 0.0, kTol) << c;
    EXPECT_NEAR((before.velocity - after.velocity).norm(), 0.0, kTol) << c;
    EXPECT_NEAR((before.acceleration - after.acceleration).norm(), 0.0, 1e-7) << c;
    if (c == 0) EXPECT_GT(sw.detour(), 0.0);
    for (double tt = t; tt <= t + T; tt += 0.005) {
      const SwingFootState s = sw.evaluate(tt);
      EXPECT_GE(sole_clearance(k, Pose2{s.position.x(), s.position.y(), s.yaw}), 0.95 * margin)
          << "cycle " << c << " t " << tt;
    }
  }
  const SwingFootState e = sw.evaluate(sw.t_end());
  EXPECT_NEAR(e.position.x(), target.x, kTol);
  EXPECT_NEAR(e.position.y(), target.y, kTol);
  EXPECT_NEAR(e.velocity.norm() + e.acceleration.norm(), 0.0, 1e-6);
}

// ground_pose (the clearance check's cheap evaluation) is evaluate()'s x, y, yaw bit for bit,
// with and without a detour, before, inside and after the swing.
TEST(swing_foot, GroundPoseIsEvaluatesPose) {
  const double Tsp = 0.64, t0 = 1.0, T = 0.04;
  const SwingKeepOut k = sole_keep_out(Pose2{0.0, -0.038, 0.0}, 0.015);
  SwingFootTrajectory sw;
  sw.start(Pose2{-0.2, 0.04, 0.5}, Tsp, 0.028, t0);
  int detoured = 0;
  for (int c = 0; c < 16; ++c) {
    const double t = t0 + c * T;
    sw.replan(t, Pose2{0.2, 0.04 + 0.001 * c, -0.5}, c % 4 == 3 ? nullptr : &k);
    detoured += sw.detour() != 0.0;
    for (double tt = t - 0.1; tt <= t0 + Tsp + 0.1; tt += 0.0037) {
      const SwingFootState s = sw.evaluate(tt);
      const Pose2 p = sw.ground_pose(tt);
      EXPECT_EQ(p.x, s.position.x()) << c << " " << tt;
      EXPECT_EQ(p.y, s.position.y()) << c << " " << tt;
      EXPECT_EQ(p.yaw, s.yaw) << c << " " << tt;
    }
  }
  EXPECT_GT(detoured, 5);
}

// Where the path is clear by the margin, the keep-out changes nothing (bit for bit).
TEST(swing_foot, ClearPathIsUnchangedByTheKeepOut) {
  const SwingKeepOut k = sole_keep_out(Pose2{0.0, -0.08, 0.1}, 0.015);
  SwingFootTrajectory a, b;
  a.start(Pose2{-0.1, 0.08, 0.0}, 0.64, 0.028, 0.0);
  b = a;
  for (int c = 0; c < 16; ++c) {
    const Pose2 target{0.1 + 0.001 * c, 0.075, 0.2};
    a.replan(c * 0.04, target);
    b.replan(c * 0.04, target, &k);
    EXPECT_EQ(b.detour(), 0.0);
    for (double t = c * 0.04; t < (c + 1) * 0.04; t += 0.01) {
      const SwingFootState sa = a.evaluate(t), sb = b.evaluate(t);
      EXPECT_EQ(sa.position, sb.position);
      EXPECT_EQ(sa.velocity, sb.velocity);
      EXPECT_EQ(sa.yaw, sb.yaw);
    }
  }
}
