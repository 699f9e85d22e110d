// Footstep positions from relative steps, eqs. (16)-(22), and the end-of-horizon CP, eq. (19)
// (relative to the last footstep, in its frame): footstep_matrices against composing eq. (16)
// step by step with random yaws and displacements.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cpwalk/reference/footsteps.hpp"

using cpwalk::MatX;
using cpwalk::Vec2;
using cpwalk::VecX;

TEST(footsteps, MatricesMatchStepByStepComposition) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> yaw(-3.5, 3.5), d(-0.3, 0.3);
  for (int m : {1, 2, 3, 4, 7}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> th(m);
      for (double& t : th) t = yaw(rng);
      const int nw = 2 * m;
      VecX w(nw);
      for (int k = 0; k < nw; ++k) w(k) = d(rng);
      // Outputs larger than needed and filled with garbage: only the leading block is defined.
      MatX Fx = MatX::Constant(m + 3, nw + 2, 7.0), Fy = MatX::Constant(m + 3, nw + 2, -7.0);
      cpwalk::footstep_matrices(th.data(), m, Fx, Fy);
      const Vec2 f0(d(rng), d(rng));
      // eq. (16), written out with cos/sin
      std::vector<Vec2> f(m);
      f[0] = f0;
      for (int s = 1; s < m; ++s) {
        const double dx = w(2 * (s - 1)), dy = w(2 * (s - 1) + 1);
        const double c = std::cos(th[s - 1]), sn = std::sin(th[s - 1]);
        f[s] = f[s - 1] + Vec2(c * dx - sn * dy, sn * dx + c * dy);
      }
      for (int s = 0; s < m; ++s) {
        const Vec2 got = f0 + Vec2(Fx.row(s).head(nw).dot(w), Fy.row(s).head(nw).dot(w));
        EXPECT_NEAR((got - f[s]).norm(), 0.0, 1e-13) << "m=" << m << " s=" << s;
        // the ξ_N^rel columns do not move the footsteps
        EXPECT_EQ(Fx(s, nw - 2), 0.0);
        EXPECT_EQ(Fx(s, nw - 1), 0.0);
        EXPECT_EQ(Fy(s, nw - 2), 0.0);
        EXPECT_EQ(Fy(s, nw - 1), 0.0);
      }
      // row m: ξ_N^w = f_{m−1} + R(θ_{m−1}) ξ_N^rel  (eq. 19 as decided)
      const double c = std::cos(th[m - 1]), sn = std::sin(th[m - 1]);
      const Vec2 rel(w(nw - 2), w(nw - 1));
      const Vec2 xiN = f[m - 1] + Vec2(c * rel.x() - sn * rel.y(), sn * rel.x() + c * rel.y());
      const Vec2 got = f0 + Vec2(Fx.row(m).head(nw).dot(w), Fy.row(m).head(nw).dot(w));
      EXPECT_NEAR((got - xiN).norm(), 0.0, 1e-13) << "m=" << m;
      // a step displacement only moves the steps from its own on (eq. 18's block triangle)
      for (int s = 0; s < m; ++s)
        for (int q = s + 1; q < m; ++q) {
          EXPECT_EQ(Fx(s, 2 * (q - 1)), 0.0);
          EXPECT_EQ(Fy(s, 2 * (q - 1) + 1), 0.0);
        }
    }
  }
}

// Rotation invariance: rotating every yaw by φ rotates every footstep offset by φ.
TEST(footsteps, RotatingAllYawsRotatesThePlan) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> yaw(-1, 1), d(-0.3, 0.3);
  const int m = 4, nw = 8;
  std::vector<double> th(m), th2(m);
  const double phi = 0.7;
  for (int s = 0; s < m; ++s) {
    th[s] = yaw(rng);
    th2[s] = th[s] + phi;
  }
  VecX w(nw);
  for (int k = 0; k < nw; ++k) w(k) = d(rng);
  MatX Fx(m + 1, nw), Fy(m + 1, nw), Gx(m + 1, nw), Gy(m + 1, nw);
  cpwalk::footstep_matrices(th.data(), m, Fx, Fy);
  cpwalk::footstep_matrices(th2.data(), m, Gx, Gy);
  const double c = std::cos(phi), s = std::sin(phi);
  for (int r = 0; r <= m; ++r) {
    const Vec2 a(Fx.row(r).dot(w), Fy.row(r).dot(w));
    const Vec2 b(Gx.row(r).dot(w), Gy.row(r).dot(w));
    EXPECT_NEAR((b - Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y())).norm(), 0.0, 1e-13);
  }
}
