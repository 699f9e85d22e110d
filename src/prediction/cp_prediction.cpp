#include "cpwalk/prediction/cp_prediction.hpp"

#include <cmath>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

CpPrediction::CpPrediction(double omega, double T, int max_samples)
    : lipm_(discretize_lipm(omega, T)), n_max_(max_samples) {
  require_positive("omega", omega);
  require_positive("sampling_time", T);
  require_int_range("max_samples", max_samples, 1, 100000);
  const int N = n_max_;
  S_c_.setZero(N, 2);
  S_xi_.setZero(N, 2);
  U_c_.setZero(N, N);
  U_xi_.setZero(N, N);
  // eq. (2): S = [A; A²; …; A^N], U = lower-triangular Toeplitz of A^{i−j} B.
  Mat2 Ak = lipm_.A;   // A^{i+1}
  Vec2 AkB = lipm_.B;  // A^i B
  for (int i = 0; i < N; ++i) {
    S_c_.row(i) = Ak.row(0);
    S_xi_.row(i) = Ak.row(1);
    for (int j = 0; j + i < N; ++j) {
      U_c_(i + j, j) = AkB(0);
      U_xi_(i + j, j) = AkB(1);
    }
    Ak = lipm_.A * Ak;
    AkB = lipm_.A * AkB;
  }
  const double e = std::exp(omega * T);
  a_ = 1.0 / (1.0 - e);
  b_ = -e / (1.0 - e);
  P_xi_.setZero(N, N);
  for (int i = 0; i < N; ++i) {
    P_xi_(i, i) = a_;
    if (i > 0) P_xi_(i, i - 1) = b_;
  }
  // c_{i+1} = A₀₀ c_i + A₀₁ ξ_i + B₀ p_i (eq. 3) with p_i = a ξ_{i+1} + b ξ_i.
  decay_ = lipm_.A(0, 0);
  alpha_ = lipm_.A(0, 1) + lipm_.B(0) * b_;
  beta_ = lipm_.B(0) * a_;
  // G_c = U_c P_ξ row by row from that recursion: row i = A₀₀ row (i−1) + α e_{i−1} + β e_i.
  // The product U_c P_ξ itself cancels entries of U_c growing like e^{ωt}: its error is about
  // eps e^{ωT N} (5e-12 at 64 samples of Table I, 2e-7 at 128 on entries ≤ 0.15;
  // docs/performance.md, eighth round). The recursion is accurate to O(N eps).
  G_c_.setZero(N, N);
  for (int i = 0; i < N; ++i) {
    if (i > 0) {
      G_c_.row(i).head(i) = decay_ * G_c_.row(i - 1).head(i);
      G_c_(i, i - 1) += alpha_;
    }
    G_c_(i, i) = beta_;
  }
}

void CpPrediction::G_c_times(const double* xi, int N, double* out) const {
  double c = 0.0, prev = 0.0;
  for (int i = 0; i < N; ++i) {
    c = decay_ * c + alpha_ * prev + beta_ * xi[i];
    out[i] = c;
    prev = xi[i];
  }
}

void CpPrediction::G_c_transpose_times(const double* y, int N, double* out) const {
  double next = 0.0;  // λ_{j+1}
  for (int j = N - 1; j >= 0; --j) {
    const double lambda = y[j] + decay_ * next;
    out[j] = beta_ * lambda + alpha_ * next;
    next = lambda;
  }
}

MatX stride_average_matrix(int N, int n, double step_duration) {
  const int rows = N - 2 * n + 1;
  MatX E = MatX::Zero(rows > 0 ? rows : 0, N);
  const double s = 1.0 / (2.0 * step_duration);
  for (int r = 0; r < rows; ++r) {
    E(r, r + 2 * n - 1) += s;  // c_{r+2n} is sample index r+2n−1
    if (r >= 1) E(r, r - 1) -= s;
  }
  return E;
}

}  // namespace cpwalk
