#pragma once
/// @file
/// @brief Prediction of the CoM and CP over the horizon, paper eq. (2), the stride-averaged CoM
/// velocity, eq. (4), and the change of variables cpwalk uses to keep the translation QP well
/// conditioned.
///
/// @code{.unparsed}
///   c = S_c x_k + U_c p,   ξ = S_ξ x_k + U_ξ p                                   (2)
/// @endcode
///
/// where c, ξ stack the N predicted samples k+1..k+N and p stacks p_k..p_{k+N−1}. U_ξ is lower
/// triangular with entries growing like e^{ω·t}: over the 2.56 s horizon the Hessian of a QP in
/// p has a condition number of 1e10–1e11 (notes §6). U_ξ is invertible and its inverse is
/// bidiagonal (from eq. (3): ξ_{k+1} = e^{ωT} ξ_k + (1 − e^{ωT}) p_k), so cpwalk takes the
/// predicted CP ξ as decision variable instead of p — the same problem, the same optimum:
///
/// @code{.unparsed}
///   p = P_ξ ξ + p₀ e₁,   P_ξ = U_ξ⁻¹  (a on the diagonal, b below),   p₀ = b ξ_k
///   a = 1/(1 − e^{ωT}),  b = −e^{ωT}/(1 − e^{ωT})
///   c = S_c x_k + U_c p = G_c ξ + (S_c x_k + U_c e₁ b ξ_k),   G_c = U_c P_ξ
/// @endcode
///
/// Stride-averaged velocity (eq. 4 as meant, notes §1.3): v_r = (c_{r+2n} − c_r)/(2 T_sp) for
/// r = 0..N−2n, n = T_sp/T samples per step, c_0 the measured CoM.
///
/// All matrices are lower-triangular Toeplitz (or products of such), so the matrices of a
/// horizon of N ≤ N_max samples are the leading N×N blocks of the N_max ones: they are built
/// once.

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/lipm.hpp"

namespace cpwalk {

/// @brief The prediction matrices of eq. (2) and of the change of variables p = P_ξ ξ + p₀ e₁,
/// built once for the maximal horizon N_max.
class CpPrediction {
 public:
  /// @brief omega (1/s), T (s), N_max samples. Throws ConfigError on non-positive values.
  CpPrediction(double omega, double T, int max_samples);

  /// @brief N_max, samples of the matrices.
  int max_samples() const { return n_max_; }
  /// @brief The discrete LIPM of eq. (3) the matrices are built from.
  const LipmDiscrete& lipm() const { return lipm_; }

  const MatX& S_c() const { return S_c_; }    ///< N_max×2, eq. (2)
  const MatX& S_xi() const { return S_xi_; }  ///< N_max×2, eq. (2)
  const MatX& U_c() const { return U_c_; }    ///< N_max×N_max, eq. (2)
  const MatX& U_xi() const { return U_xi_; }  ///< N_max×N_max, eq. (2)
  const MatX& P_xi() const { return P_xi_; }  ///< N_max×N_max, = U_ξ⁻¹ (bidiagonal)
  const MatX& G_c() const { return G_c_; }    ///< N_max×N_max, = U_c P_ξ
  double a() const { return a_; }             ///< diagonal of P_ξ
  double b() const { return b_; }             ///< sub-diagonal of P_ξ
  /// @brief out = G_c(0:N, 0:N) ξ in O(N), by the CoM row of eq. (3) with p = P_ξ ξ:
  /// (G_c ξ)_i = e^{−ωT} (G_c ξ)_{i−1} + α ξ_{i−1} + β ξ_i, α = A₀₁ + B₀ b, β = B₀ a (ξ_{−1}'s
  /// term, the measured ξ_k, is in S_c x_k + U_c e₁ b ξ_k). The dense product's value up to
  /// rounding. `xi`, `out`: N entries, distinct; N ≤ max_samples().
  void G_c_times(const double* xi, int N, double* out) const;
  /// @brief out = G_c(0:N, 0:N)ᵀ y in O(N), the adjoint of G_c_times: with
  /// λ_i = y_i + e^{−ωT} λ_{i+1} (λ_N = 0), (G_cᵀ y)_j = β λ_j + α λ_{j+1}. `y`, `out`: N
  /// entries, distinct.
  void G_c_transpose_times(const double* y, int N, double* out) const;

 private:
  LipmDiscrete lipm_;
  int n_max_;
  double a_, b_;
  double decay_, alpha_, beta_;  // e^{−ωT}, α, β of G_c_times
  MatX S_c_, S_xi_, U_c_, U_xi_, P_xi_, G_c_;
};

/// @brief Stride-averaging matrix E of eq. (4) for a horizon of N samples and n samples per step:
/// (N − 2n + 1) × N acting on the predicted c (samples 1..N); row 0 also needs −c_0/(2T_sp).
/// Returned dense for construction-time use and tests.
MatX stride_average_matrix(int N, int samples_per_step, double step_duration);

}  // namespace cpwalk
