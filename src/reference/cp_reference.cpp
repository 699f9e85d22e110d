#include "cpwalk/reference/cp_reference.hpp"

#include <cmath>

namespace cpwalk {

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
