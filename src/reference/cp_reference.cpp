#include "cpwalk/reference/cp_reference.hpp"

#include <array>
#include <cmath>

namespace cpwalk {

namespace {

// A CP as a linear function of the footsteps and ξ_N: ξ = Σ_r c[r] f_r + c[m] ξ_N.
using Coef = std::array<double, kMaxSteps + 1>;

// The transfer's start ξ_ds,s from the step's end ξ_eos,s for the ZMP moving linearly from f_s
// to f_{s+1} over T_ds (eq. D2 of docs/formulation.md), then ξ_ini,s (eq. D3).
void transfer_backward(double omega, double Tss, double Tds, int m, int s, const Coef& eos,
                       Coef& ds0, Coef& ini) {
  const double e = std::exp(-omega * Tds), k = 1.0 / (omega * Tds);
  const double ess = std::exp(-omega * Tss);
  for (int r = 0; r <= m; ++r) ds0[r] = e * eos[r];
  ds0[s] += 1.0 - k + e * k;
  ds0[s + 1] += k - e - e * k;
  for (int r = 0; r <= m; ++r) ini[r] = ess * ds0[r];
  ini[s] += 1.0 - ess;
}

// Eqs. (D1)–(D4) (docs/formulation.md, "Double support with a continuous ZMP transfer"): the last
// d samples of every step s < m − 1 move the reference ZMP linearly from f_s to f_{s+1}.
void transfer_reference_matrices(double omega, const HorizonLayout& L, MatX& Xi_f, VecX& Xi_N) {
  const int m = L.steps, n = L.samples_per_step, d = L.transfer;
  const double Tss = (n - d) * L.T, Tds = d * L.T, Tsp = n * L.T;
  std::array<Coef, kMaxSteps> ini{}, ds0{};
  Coef eos{};
  eos[m] = 1.0;  // ξ_eos,m−1 = ξ_N
  for (int s = m - 1; s >= 0; --s) {
    if (s == m - 1) {  // eq. (9): the last step keeps its ZMP on f_{m−1}
      const double e = std::exp(-omega * Tsp);
      for (int r = 0; r <= m; ++r) ini[s][r] = e * eos[r];
      ini[s][s] += 1.0 - e;
    } else {
      transfer_backward(omega, Tss, Tds, m, s, eos, ds0[s], ini[s]);
    }
    eos = ini[s];  // eq. (10): ξ_eos,s−1 = ξ_ini,s
  }
  const double k = 1.0 / (omega * Tds);
  for (int i = 0; i < L.samples(); ++i) {
    const int s = L.step_of_interval(i);
    const double tau = L.tau_of_interval_end(i);
    Coef c{};
    if (!L.in_transfer(i)) {  // eq. (8)
      const double et = std::exp(omega * tau);
      for (int r = 0; r <= m; ++r) c[r] = et * ini[s][r];
      c[s] += 1.0 - et;
    } else {  // eq. (D1): ξ = p(u) + ṗ/ω + e^{ωu} (ξ_ds,s − f_s − ṗ/ω), u = τ − T_ss
      const double u = tau - Tss, q = u / Tds, eu = std::exp(omega * u);
      for (int r = 0; r <= m; ++r) c[r] = eu * ds0[s][r];
      c[s] += (1.0 - q - k) - eu * (1.0 - k);
      c[s + 1] += (q + k) - eu * k;
    }
    for (int r = 0; r < m; ++r) Xi_f(i, r) = c[r];
    Xi_N(i) = c[m];
  }
}

}  // namespace

void cp_backward_recursion(double omega, double Tsp, int m, VecX& Ne, MatX& Me) {
  const double b = std::exp(-omega * Tsp);
  Ne.resize(m);
  Me.setZero(m, m);
  for (int s = 0; s < m; ++s) {
    Ne(s) = std::pow(b, m - s);  // eq. (11): [e^{−mωT_sp} … e^{−ωT_sp}]
    for (int r = s; r < m; ++r) Me(s, r) = (1.0 - b) * std::pow(b, r - s);
  }
}

void cp_reference_matrices(double omega, double Tsp, const HorizonLayout& L, MatX& Xi_f,
                           VecX& Xi_N) {
  if (L.transfer > 0) return transfer_reference_matrices(omega, L, Xi_f, Xi_N);
  const int N = L.samples(), m = L.steps;
  const double b = std::exp(-omega * Tsp);
  for (int i = 0; i < N; ++i) {
    const int s = L.step_of_interval(i);
    const double et = std::exp(omega * L.tau_of_interval_end(i));
    // eq. (12): row of e^{ωτ} M_e + (1 − e^{ωτ}) I for step s, and e^{ωτ} N_e.
    double bp = 1.0;  // b^{r−s}
    for (int r = 0; r < m; ++r) {
      double v = 0.0;
      if (r >= s) {
        v = et * (1.0 - b) * bp;
        bp *= b;
      }
      if (r == s) v += 1.0 - et;
      Xi_f(i, r) = v;
    }
    Xi_N(i) = et * bp;  // bp = b^{m−s} here
  }
}

}  // namespace cpwalk
