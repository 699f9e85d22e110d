// Prediction models: eq. (1)/(3) (LIPM and its exact discretisation), eq. (2) (S, U), the change
// of variables P_ξ = U_ξ⁻¹, G_c = U_c P_ξ, eq. (4) (stride average) and eqs. (5)-(6) (yaw).
// Every check compares the library against an independent computation (numerical integration,
// step-by-step simulation, numerical inverse); no stored numbers.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cpwalk/model/lipm.hpp"
#include "cpwalk/prediction/cp_prediction.hpp"
#include "cpwalk/prediction/yaw_prediction.hpp"

using cpwalk::Mat2;
using cpwalk::Mat3;
using cpwalk::MatX;
using cpwalk::Vec2;
using cpwalk::Vec3;
using cpwalk::VecX;

namespace {

// RK4 integration of eq. (1), written from the paper (not from lipm_continuous), constant p.
Vec2 rk4_lipm(double omega, Vec2 x, double p, double duration, int steps) {
  auto f = [&](const Vec2& s) {
    return Vec2(-omega * s(0) + omega * s(1), omega * s(1) - omega * p);
  };
  const double h = duration / steps;
  for (int k = 0; k < steps; ++k) {
    const Vec2 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

struct OmegaT {
  double omega, T;
};
const std::vector<OmegaT> kCases = {{std::sqrt(9.81 / 0.53), 0.04},
                                    {std::sqrt(9.81 / 0.47), 0.04},
                                    {std::sqrt(9.81 / 0.8), 0.01},
                                    {std::sqrt(9.81 / 0.3), 0.1},
                                    {2.0, 0.25}};

}  // namespace

// eq. (3) against RK4 of eq. (1): columns of A from unit states with p = 0, B from x = 0, p = 1.
// RK4 with 4000 sub-steps has a global error ~(ωh)^4 ≈ 1e-16 relative: tolerance 1e-11.
TEST(prediction, DiscreteLipmMatchesIntegration) {
  for (const auto& c : kCases) {
    const cpwalk::LipmDiscrete d = cpwalk::discretize_lipm(c.omega, c.T);
    const Vec2 a0 = rk4_lipm(c.omega, Vec2(1, 0), 0.0, c.T, 4000);
    const Vec2 a1 = rk4_lipm(c.omega, Vec2(0, 1), 0.0, c.T, 4000);
    const Vec2 b = rk4_lipm(c.omega, Vec2(0, 0), 1.0, c.T, 4000);
    EXPECT_NEAR((d.A.col(0) - a0).norm(), 0.0, 1e-11) << c.omega << " " << c.T;
    EXPECT_NEAR((d.A.col(1) - a1).norm(), 0.0, 1e-11) << c.omega << " " << c.T;
    EXPECT_NEAR((d.B - b).norm(), 0.0, 1e-11) << c.omega << " " << c.T;
    EXPECT_DOUBLE_EQ(d.omega, c.omega);
    EXPECT_DOUBLE_EQ(d.T, c.T);
  }
}

// lipm_continuous is eq. (1): its Euler derivative matches the RK4 derivative field.
TEST(prediction, ContinuousLipmIsEquationOne) {
  Mat2 Ac;
  Vec2 Bc;
  const double w = 4.3;
  cpwalk::lipm_continuous(w, Ac, Bc);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    const Vec2 x(u(rng), u(rng));
    const double p = u(rng);
    const Vec2 dx = Ac * x + Bc * p;
    // ċ = ω(ξ − c) (definition of ξ), ξ̇ = ω(ξ − p)
    EXPECT_NEAR(dx(0), w * (x(1) - x(0)), 1e-14);
    EXPECT_NEAR(dx(1), w * (x(1) - p), 1e-14);
  }
}

// lipm_propagate(dt) is the exact solution: equal to A(dt) x + B(dt) p and to RK4.
TEST(prediction, PropagateMatchesDiscreteModel) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const auto& c : kCases) {
    for (int k = 0; k < 10; ++k) {
      const Vec2 x(u(rng), u(rng));
      const double p = u(rng);
      const double dt = c.T * (0.1 + 3.0 * std::abs(u(rng)));
      const cpwalk::LipmDiscrete d = cpwalk::discretize_lipm(c.omega, dt);
      const Vec2 y = cpwalk::lipm_propagate(c.omega, x, p, dt);
      EXPECT_NEAR((y - (d.A * x + d.B * p)).norm(), 0.0, 1e-13);
      EXPECT_NEAR((y - rk4_lipm(c.omega, x, p, dt, 4000)).norm(), 0.0, 1e-11);
    }
  }
}

// eq. (2): S and U against simulating x_{k+1} = A x_k + B p_k with random p.
TEST(prediction, PredictionMatricesMatchSimulation) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (const auto& c : kCases) {
    const int N = 40;
    const cpwalk::CpPrediction pred(c.omega, c.T, N);
    const cpwalk::LipmDiscrete d = cpwalk::discretize_lipm(c.omega, c.T);
    EXPECT_EQ(pred.max_samples(), N);
    for (int trial = 0; trial < 5; ++trial) {
      Vec2 x(u(rng), u(rng));
      VecX p(N);
      for (int i = 0; i < N; ++i) p(i) = u(rng);
      const VecX cpred = pred.S_c() * x + pred.U_c() * p;
      const VecX xpred = pred.S_xi() * x + pred.U_xi() * p;
      Vec2 s = x;
      for (int i = 0; i < N; ++i) {
        s = d.A * s + d.B * p(i);
        // relative tolerance: ξ grows like e^{ωt}
        const double scale = 1.0 + s.cwiseAbs().maxCoeff();
        EXPECT_NEAR(cpred(i), s(0), 1e-12 * scale) << i;
        EXPECT_NEAR(xpred(i), s(1), 1e-12 * scale) << i;
      }
    }
    // U is lower triangular (causality)
    for (int i = 0; i < N; ++i)
      for (int k = i + 1; k < N; ++k) {
        EXPECT_EQ(pred.U_c()(i, k), 0.0);
        EXPECT_EQ(pred.U_xi()(i, k), 0.0);
      }
  }
}

// P_ξ is the numerical inverse of U_ξ; a, b as documented; G_c = U_c P_ξ.
TEST(prediction, CpChangeOfVariables) {
  for (const auto& c : kCases) {
    const int N = 30;
    const cpwalk::CpPrediction pred(c.omega, c.T, N);
    const MatX inv = pred.U_xi().triangularView<Eigen::Lower>().solve(MatX::Identity(N, N));
    // The numerical inverse of a triangular matrix whose entries grow like e^{ωt} is accurate to
    // ~N·eps·‖U_ξ‖·‖U_ξ⁻¹‖ (relative): scale the tolerance by that condition estimate.
    const double cond = pred.U_xi().cwiseAbs().maxCoeff() * inv.cwiseAbs().maxCoeff();
    const double tol = 100 * N * 2.2e-16 * cond * inv.cwiseAbs().maxCoeff();
    EXPECT_LT((pred.P_xi() - inv).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT((pred.P_xi() * pred.U_xi() - MatX::Identity(N, N)).cwiseAbs().maxCoeff(),
              100 * N * 2.2e-16 * cond);
    // P_ξ is bidiagonal
    for (int i = 0; i < N; ++i)
      for (int k = 0; k < N; ++k)
        if (k != i && k != i - 1) EXPECT_EQ(pred.P_xi()(i, k), 0.0);
    const double e = std::exp(c.omega * c.T);
    EXPECT_NEAR(pred.a(), 1.0 / (1.0 - e), 1e-12 * std::abs(pred.a()));
    EXPECT_NEAR(pred.b(), -e / (1.0 - e), 1e-12 * std::abs(pred.b()));
    // G_c is built by eq. (3)'s CoM recursion; the product U_c P_ξ is accurate to about
    // N·eps·‖U_c‖·|a| (cancellation of entries growing like e^{ωt}).
    const double gtol =
        100 * N * 2.2e-16 * pred.U_c().cwiseAbs().maxCoeff() * std::abs(pred.a()) + 1e-15;
    EXPECT_LT((pred.G_c() - pred.U_c() * pred.P_xi()).cwiseAbs().maxCoeff(), gtol);
    // p = P_ξ ξ + b ξ_k e_1 recovers the ZMPs from a simulated ξ trajectory
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    const Vec2 x(u(rng), u(rng));
    VecX p(N);
    for (int i = 0; i < N; ++i) p(i) = u(rng);
    const VecX xi = pred.S_xi() * x + pred.U_xi() * p;
    VecX prec = pred.P_xi() * xi;
    prec(0) += pred.b() * x(1);
    EXPECT_LT((prec - p).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// G_c ξ and G_cᵀ y by the O(N) recursions (CpPrediction::G_c_times, G_c_transpose_times) equal
// the dense products with G_c = U_c P_ξ, for every horizon length up to N_max.
TEST(prediction, GcRecursionsEqualDenseProducts) {
  for (const auto& c : kCases) {
    const int Nmax = 160;
    const cpwalk::CpPrediction pred(c.omega, c.T, Nmax);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int N : {1, 2, 17, 64, 128, 160}) {
      // G_c (built row by row from eq. 3) and the recursions are accurate to O(N·eps).
      const double tol = 100 * N * 2.2e-16;
      VecX v(N), out(N);
      for (int i = 0; i < N; ++i) v(i) = u(rng);
      const auto G = pred.G_c().topLeftCorner(N, N);
      const VecX dense = G * v, dense_t = G.transpose() * v;
      pred.G_c_times(v.data(), N, out.data());
      EXPECT_LT((out - dense).cwiseAbs().maxCoeff(), tol) << N;
      EXPECT_GT((out - G * (v + VecX::Constant(N, 1e-6))).cwiseAbs().maxCoeff(), tol) << N;
      pred.G_c_transpose_times(v.data(), N, out.data());
      EXPECT_LT((out - dense_t).cwiseAbs().maxCoeff(), tol) << N;
    }
  }
}

// The matrices of a horizon of N ≤ N_max samples are the leading blocks of the N_max ones.
TEST(prediction, PrefixProperty) {
  const double w = std::sqrt(9.81 / 0.53), T = 0.04;
  const cpwalk::CpPrediction big(w, T, 64);
  const cpwalk::YawPrediction ybig(T, 64);
  for (int N : {1, 7, 49, 63}) {
    const cpwalk::CpPrediction small(w, T, N);
    EXPECT_EQ(small.S_c(), big.S_c().topRows(N));
    EXPECT_EQ(small.S_xi(), big.S_xi().topRows(N));
    EXPECT_EQ(small.U_c(), big.U_c().topLeftCorner(N, N));
    EXPECT_EQ(small.U_xi(), big.U_xi().topLeftCorner(N, N));
    EXPECT_EQ(small.P_xi(), big.P_xi().topLeftCorner(N, N));
    EXPECT_EQ(small.G_c(), big.G_c().topLeftCorner(N, N));
    const cpwalk::YawPrediction ys(T, N);
    EXPECT_EQ(ys.S_theta(), ybig.S_theta().topRows(N));
    EXPECT_EQ(ys.S_dtheta(), ybig.S_dtheta().topRows(N));
    EXPECT_EQ(ys.U_theta(), ybig.U_theta().topLeftCorner(N, N));
    EXPECT_EQ(ys.U_dtheta(), ybig.U_dtheta().topLeftCorner(N, N));
  }
}

// eq. (4) as meant: row r of E applied to [c_1..c_N] gives (c_{r+2n} − c_r)/(2T_sp) once the
// measured c_0 term −c_0/(2T_sp) is added to row 0.
TEST(prediction, StrideAverageRows) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {3, 16}) {
    for (int N : {2 * n - 1, 2 * n, 3 * n + 1, 4 * n}) {
      const double Tsp = 0.04 * n;
      const MatX E = cpwalk::stride_average_matrix(N, n, Tsp);
      const int rows = std::max(N - 2 * n + 1, 0);
      ASSERT_EQ(E.rows(), rows);
      ASSERT_EQ(E.cols(), N);
      VecX c(N + 1);  // c(0) measured, c(k) sample k
      for (int k = 0; k <= N; ++k) c(k) = u(rng);
      VecX v = E * c.tail(N);
      if (rows > 0) v(0) -= c(0) / (2 * Tsp);
      for (int r = 0; r < rows; ++r) EXPECT_NEAR(v(r), (c(r + 2 * n) - c(r)) / (2 * Tsp), 1e-12);
    }
  }
}

// eqs. (5)-(6) against integrating a triple integrator under piecewise-constant jerk
// (closed form on each interval), and S, U against simulating eq. (5).
TEST(prediction, YawModelMatchesTripleIntegrator) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double T : {0.01, 0.04, 0.1}) {
    const int N = 30;
    const cpwalk::YawPrediction yp(T, N);
    EXPECT_EQ(yp.max_samples(), N);
    for (int trial = 0; trial < 5; ++trial) {
      Vec3 s(u(rng), u(rng), u(rng));
      const Vec3 s0 = s;
      VecX jerk(N);
      for (int i = 0; i < N; ++i) jerk(i) = 10 * u(rng);
      const VecX th = yp.S_theta() * s0 + yp.U_theta() * jerk;
      const VecX dth = yp.S_dtheta() * s0 + yp.U_dtheta() * jerk;
      Vec3 sim = s0;
      for (int i = 0; i < N; ++i) {
        // exact integration over [0, T] with constant jerk, via fine RK4-free Euler-free sums:
        // sub-step the closed form to also exercise composition.
        const int sub = 8;
        const double h = T / sub;
        for (int q = 0; q < sub; ++q) {
          const double j = jerk(i);
          s = Vec3(s(0) + h * s(1) + h * h / 2 * s(2) + h * h * h / 6 * j,
                   s(1) + h * s(2) + h * h / 2 * j, s(2) + h * j);
        }
        sim = yp.A() * sim + yp.B() * jerk(i);
        EXPECT_NEAR(th(i), s(0), 1e-10) << i;
        EXPECT_NEAR(dth(i), s(1), 1e-10) << i;
        EXPECT_NEAR((sim - s).norm(), 0.0, 1e-10) << i;
      }
    }
  }
}

TEST(prediction, RejectsNonPositiveParameters) {
  EXPECT_ANY_THROW(cpwalk::CpPrediction(0.0, 0.04, 10));
  EXPECT_ANY_THROW(cpwalk::CpPrediction(4.0, -0.04, 10));
  EXPECT_ANY_THROW(cpwalk::CpPrediction(4.0, 0.04, 0));
  EXPECT_ANY_THROW(cpwalk::YawPrediction(0.0, 10));
  EXPECT_ANY_THROW(cpwalk::YawPrediction(0.04, 0));
}
