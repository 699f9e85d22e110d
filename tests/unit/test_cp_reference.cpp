// The self-generated CP reference, eqs. (8)-(14), and the horizon layout (horizon.hpp).
// The reference is checked against a direct implementation of the backward recursion (9)-(10)
// and of eq. (8), and for the properties the horizon layout promises: continuity across step
// boundaries, and the same function of absolute time from one cycle to the next.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/reference/cp_reference.hpp"
#include "cpwalk/reference/horizon.hpp"
#include "cpwalk/settings/mpc_settings.hpp"

using cpwalk::HorizonLayout;
using cpwalk::MatX;
using cpwalk::VecX;

namespace {

const double kOmega = std::sqrt(9.81 / 0.53);

// ξ_ini,s of eqs. (9)-(10), s = 0..m−1, by the scalar recursion from ξ_eos,m−1 = ξ_N.
std::vector<double> xi_ini_direct(double omega, double Tsp, const std::vector<double>& f,
                                  double xi_N) {
  const int m = static_cast<int>(f.size());
  std::vector<double> ini(m);
  double eos = xi_N;
  for (int s = m - 1; s >= 0; --s) {
    ini[s] = eos * std::exp(-omega * Tsp) + (1.0 - std::exp(-omega * Tsp)) * f[s];  // (9)
    eos = ini[s];                                                                   // (10)
  }
  return ini;
}

// The reference at samples 1..N of the layout, ξ*_{i+1} = Ξ_f f + Ξ_ξN ξ_N.
VecX reference(const HorizonLayout& L, double Tsp, const std::vector<double>& f, double xi_N) {
  MatX Xi_f = MatX::Constant(80, 12, 1e300);  // larger than needed: only the leading block used
  VecX Xi_N = VecX::Constant(80, 1e300);
  cpwalk::cp_reference_matrices(kOmega, Tsp, L, Xi_f, Xi_N);
  const int N = L.samples();
  VecX r(N);
  for (int i = 0; i < N; ++i) {
    r(i) = Xi_N(i) * xi_N;
    for (int s = 0; s < L.steps; ++s) r(i) += Xi_f(i, s) * f[s];
  }
  return r;
}

std::vector<double> random_steps(std::mt19937_64& rng, int m) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<double> f(m);
  f[0] = u(rng);
  for (int s = 1; s < m; ++s) f[s] = f[s - 1] + u(rng);
  return f;
}

}  // namespace

TEST(cp_reference, BackwardRecursionMatchesEquations9And10) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int m : {1, 2, 4, 7}) {
    for (double Tsp : {0.3, 0.64, 1.0}) {
      VecX Ne;
      MatX Me;
      cpwalk::cp_backward_recursion(kOmega, Tsp, m, Ne, Me);
      ASSERT_EQ(Ne.size(), m);
      ASSERT_EQ(Me.rows(), m);
      ASSERT_EQ(Me.cols(), m);
      for (int trial = 0; trial < 5; ++trial) {
        const std::vector<double> f = random_steps(rng, m);
        const double xN = u(rng);
        const std::vector<double> ini = xi_ini_direct(kOmega, Tsp, f, xN);
        const VecX fv = Eigen::Map<const VecX>(f.data(), m);
        const VecX got = Ne * xN + Me * fv;  // eq. (11)
        for (int s = 0; s < m; ++s) EXPECT_NEAR(got(s), ini[s], 1e-13);
      }
      // M_e is upper triangular (a step's initial CP depends only on the steps after it)
      for (int r = 0; r < m; ++r)
        for (int c = 0; c < r; ++c) EXPECT_EQ(Me(r, c), 0.0);
    }
  }
}

TEST(cp_reference, RowsSumToOneConstantFootprint) {
  for (int j : {0, 1, 7, 15}) {
    const HorizonLayout L{16, 4, j, 0.04};
    MatX Xi_f = MatX::Zero(64, 4);
    VecX Xi_N = VecX::Zero(64);
    cpwalk::cp_reference_matrices(kOmega, 0.64, L, Xi_f, Xi_N);
    for (int i = 0; i < L.samples(); ++i)
      EXPECT_NEAR(Xi_f.row(i).sum() + Xi_N(i), 1.0, 1e-12) << "j=" << j << " i=" << i;
    // a constant footprint (all f = ξ_N = c) gives the constant reference c
    const VecX r = reference(L, 0.64, {0.37, 0.37, 0.37, 0.37}, 0.37);
    for (int i = 0; i < r.size(); ++i) EXPECT_NEAR(r(i), 0.37, 1e-12);
  }
}

// Within each step the reference is eq. (8) from the step's ξ_ini (recursion (9)-(10)); the last
// sample is ξ_N; the end of step s is ξ_ini,s+1 (continuity across step boundaries).
TEST(cp_reference, ReferenceSatisfiesEquation8AndIsContinuous) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int m : {2, 3, 4}) {
    for (int n : {5, 16}) {
      const double T = 0.04, Tsp = n * T;
      for (int j = 0; j < n; ++j) {
        const HorizonLayout L{n, m, j, T};
        const std::vector<double> f = random_steps(rng, m);
        const double xN = u(rng);
        const VecX r = reference(L, Tsp, f, xN);
        const std::vector<double> ini = xi_ini_direct(kOmega, Tsp, f, xN);
        ASSERT_EQ(r.size(), m * n - j);
        for (int i = 0; i < L.samples(); ++i) {
          const int s = L.step_of_interval(i);
          const double tau = (i + 1 + j) * T - s * Tsp;  // independent of tau_of_interval_end
          const double e = std::exp(kOmega * tau);
          EXPECT_NEAR(r(i), e * ini[s] + (1 - e) * f[s], 1e-12);  // eq. (8)
          if (i + 1 < L.samples() && L.step_of_interval(i + 1) == s + 1) {
            EXPECT_NEAR(tau, Tsp, 1e-12);
            EXPECT_NEAR(r(i), ini[s + 1], 1e-12);  // ξ*(T_sp) of step s = ξ*(0) of step s+1
          }
        }
        EXPECT_NEAR(r(L.samples() - 1), xN, 1e-12);  // the horizon ends at ξ_N
      }
    }
  }
}

// Consecutive phases j and j+1 share all samples but the first: for the same footsteps and ξ_N
// the reference of a common sample is the same (horizon continuity).
TEST(cp_reference, SameFunctionOfAbsoluteTimeAcrossPhases) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int n : {4, 16}) {
    for (int j = 0; j + 1 < n; ++j) {
      const std::vector<double> f = random_steps(rng, 4);
      const double xN = u(rng);
      const VecX r0 = reference(HorizonLayout{n, 4, j, 0.04}, n * 0.04, f, xN);
      const VecX r1 = reference(HorizonLayout{n, 4, j + 1, 0.04}, n * 0.04, f, xN);
      ASSERT_EQ(r1.size() + 1, r0.size());
      for (int i = 0; i < r1.size(); ++i) EXPECT_NEAR(r1(i), r0(i + 1), 1e-12) << j << " " << i;
    }
  }
}

// At a step boundary (j = n−1 → j = 0, one step appended) the old reference is reproduced when
// the appended step starts at the old ξ_N: ξ_ini of the new last step = old ξ_N.
TEST(cp_reference, StepBoundaryReproducesOldReference) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const int n = 16, m = 4;
  const double Tsp = 0.64, b = std::exp(-kOmega * Tsp);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<double> f = random_steps(rng, m);
    const double xN = u(rng);
    const VecX old_ref = reference(HorizonLayout{n, m, n - 1, 0.04}, Tsp, f, xN);
    const double f_new = f[m - 1] + u(rng);
    const double xN_new = (xN - (1 - b) * f_new) / b;  // eq. (9) solved for ξ_eos
    const std::vector<double> fn = {f[1], f[2], f[3], f_new};
    const VecX new_ref = reference(HorizonLayout{n, m, 0, 0.04}, Tsp, fn, xN_new);
    ASSERT_EQ(new_ref.size(), m * n);
    for (int i = 0; i + 1 < old_ref.size(); ++i)
      EXPECT_NEAR(new_ref(i), old_ref(i + 1), 1e-9) << i;  // ξ_N_new ~ 1/b = 16×: looser tol
    EXPECT_NEAR(new_ref(old_ref.size() - 2), xN, 1e-9);    // the old ξ_N is now an end-of-step CP
  }
}

TEST(horizon, LayoutConsistency) {
  for (int n : {1, 3, 16}) {
    for (int m : {1, 2, 4}) {
      for (int j = 0; j < n; ++j) {
        const HorizonLayout L{n, m, j, 0.04};
        const int N = L.samples();
        EXPECT_EQ(N, m * n - j);
        int total = 0;
        for (int s = 0; s < m; ++s) {
          const int first = L.first_interval(s), cnt = L.intervals_in_step(s);
          EXPECT_EQ(first, total);
          EXPECT_EQ(cnt, s == 0 ? n - j : n);
          for (int i = first; i < first + cnt; ++i) EXPECT_EQ(L.step_of_interval(i), s);
          if (first > 0) EXPECT_EQ(L.step_of_interval(first - 1), s - 1);
          total += cnt;
        }
        EXPECT_EQ(total, N);
        for (int i = 0; i < N; ++i) {
          const double tau = L.tau_of_interval_end(i);
          EXPECT_GT(tau, 0.0);
          EXPECT_LE(tau, n * 0.04 + 1e-12);
          // absolute time of sample i+1 = start of its step + τ
          EXPECT_NEAR((i + 1 + j) * 0.04, L.step_of_interval(i) * n * 0.04 + tau, 1e-12);
        }
        EXPECT_NEAR(L.tau_of_interval_end(N - 1), n * 0.04, 1e-12);  // ends at a step boundary
      }
    }
  }
}

// --- Double support with a continuous ZMP transfer (docs/formulation.md, eqs. D1–D6) ---

namespace {

// The reference ZMP at time t of the horizon (t = 0 at the current step's start): f_s during the
// single support of step s, then linear from f_s to f_{s+1} over its last d samples (not in the
// last step of the horizon).
double reference_zmp(const HorizonLayout& L, const std::vector<double>& f, double t) {
  const double Tsp = L.samples_per_step * L.T, Tss = (L.samples_per_step - L.transfer) * L.T;
  const int s = std::min(static_cast<int>(std::floor(t / Tsp + 1e-9)), L.steps - 1);
  const double tau = t - s * Tsp;
  if (L.transfer == 0 || s == L.steps - 1 || tau <= Tss + 1e-12) return f[s];
  return f[s] + (tau - Tss) / (Tsp - Tss) * (f[s + 1] - f[s]);
}

// ξ over one interval of length T under a ZMP moving linearly from p0 to p1:
// ξ(T) = p1 + ṗ/ω + e^{ωT} (ξ(0) − p0 − ṗ/ω).
double propagate_linear(double xi0, double p0, double p1, double T) {
  const double v = (p1 - p0) / T;
  return p1 + v / kOmega + std::exp(kOmega * T) * (xi0 - p0 - v / kOmega);
}

}  // namespace

// Share 0 is the paper's gait: the layout of MpcSettings{} has no transfer and its reference is
// eq. (8) from the recursion (9)–(10), the instantaneous switch (bit for bit the same matrices as
// a layout that never heard of the transfer).
TEST(cp_reference, ShareZeroIsTheInstantaneousSwitchReference) {
  cpwalk::MpcSettings s;
  ASSERT_EQ(s.double_support_share, 0.0);
  ASSERT_EQ(s.transfer_samples(), 0);
  const int n = s.samples_per_step(), m = s.steps_in_horizon;
  std::mt19937_64 rng(21);
  for (int j : {0, 5, n - 1}) {
    HorizonLayout L{n, m, j, s.sampling_time};
    L.transfer = s.transfer_samples();
    const std::vector<double> f = random_steps(rng, m);
    const VecX r = reference(L, s.step_duration, f, 0.1);
    const std::vector<double> ini = xi_ini_direct(kOmega, s.step_duration, f, 0.1);
    for (int i = 0; i < L.samples(); ++i) {
      const int st = L.step_of_interval(i);
      const double e = std::exp(kOmega * ((i + 1 + j) * s.sampling_time - st * s.step_duration));
      EXPECT_NEAR(r(i), e * ini[st] + (1 - e) * f[st], 1e-12);
      EXPECT_FALSE(L.in_transfer(i));
    }
  }
}

// With d > 0 the reference is the exact CP of the ZMP that stays on f_s, then moves linearly to
// f_{s+1} over the last d samples (eq. D1): each sample follows from the previous one by the
// closed form of ξ̇ = ω(ξ − p) over the interval; the horizon ends at ξ_N; the reference of a
// sample does not change from phase j to j + 1 (the same function of absolute time).
TEST(cp_reference, TransferReferenceIsTheCpOfTheLinearZmp) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int m : {3, 4}) {
    for (const auto& nd : {std::pair{16, 2}, std::pair{16, 4}, std::pair{16, 8}, std::pair{5, 1}}) {
      const int n = nd.first, d = nd.second;
      const double T = 0.04, Tsp = n * T;
      for (int j = 0; j < n; ++j) {
        HorizonLayout L{n, m, j, T};
        L.transfer = d;
        const std::vector<double> f = random_steps(rng, m);
        const double xN = u(rng);
        const VecX r = reference(L, Tsp, f, xN);
        for (int i = 1; i < L.samples(); ++i) {
          const double t0 = (i + j) * T;
          const double p0 = reference_zmp(L, f, t0 + 1e-12), p1 = reference_zmp(L, f, t0 + T);
          EXPECT_NEAR(r(i), propagate_linear(r(i - 1), p0, p1, T), 1e-11)
              << "n " << n << " d " << d << " j " << j << " i " << i;
        }
        EXPECT_NEAR(r(L.samples() - 1), xN, 1e-12);
        if (j + 1 < n) {
          HorizonLayout L1 = L;
          L1.elapsed = j + 1;
          const VecX r1 = reference(L1, Tsp, f, xN);
          for (int i = 0; i < r1.size(); ++i) EXPECT_NEAR(r1(i), r(i + 1), 1e-12);
        }
      }
    }
  }
}

// The transfer's intervals: the last d of every step but the last, with λ the mean progress.
TEST(horizon, TransferIntervals) {
  HorizonLayout L{16, 4, 3, 0.04};
  L.transfer = 4;
  int count = 0;
  for (int i = 0; i < L.samples(); ++i) {
    const int s = L.step_of_interval(i);
    const int k = i + L.elapsed - s * 16;
    EXPECT_EQ(L.in_transfer(i), s < 3 && k >= 12) << i;
    if (L.in_transfer(i)) {
      ++count;
      EXPECT_NEAR(L.transfer_progress(i), (k - 12 + 0.5) / 4.0, 1e-15);
    }
  }
  EXPECT_EQ(count, 3 * 4);
}

// The setting is checked: a share in [0, 0.5] (rounded to whole samples), the message naming the
// field and the value.
TEST(cp_reference, DoubleSupportShareIsValidated) {
  cpwalk::MpcSettings s;
  s.double_support_share = 0.25;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.transfer_samples(), 4);
  s.double_support_share = 0.3;  // 4.8 samples: 5
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.transfer_samples(), 5);
  for (double bad : {0.75, -0.125, std::nan("")}) {
    s.double_support_share = bad;
    try {
      s.validate();
      ADD_FAILURE() << bad << " accepted";
    } catch (const cpwalk::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("double_support_share"), std::string::npos) << what;
      if (!std::isnan(bad)) EXPECT_NE(what.find(cpwalk::format_number(bad)), std::string::npos);
    }
  }
}
