#include "cpwalk/reference/footsteps.hpp"

#include <cmath>

namespace cpwalk {

void footstep_matrices(const double* yaws, int m, MatX& F_x, MatX& F_y) {
  const int nw = 2 * m;
  F_x.topLeftCorner(m + 1, nw).setZero();
  F_y.topLeftCorner(m + 1, nw).setZero();
  // eq. (22): row s holds R(θ_0) … R(θ_{s−1}) in the columns of Δf_1 … Δf_s.
  for (int q = 1; q < m; ++q) {
    const double c = std::cos(yaws[q - 1]), s = std::sin(yaws[q - 1]);
    for (int r = q; r <= m; ++r) {
      F_x(r, 2 * (q - 1)) = c;
      F_x(r, 2 * (q - 1) + 1) = -s;
      F_y(r, 2 * (q - 1)) = s;
      F_y(r, 2 * (q - 1) + 1) = c;
    }
  }
  // eq. (19): ξ_N^w = f_{m−1}^w + R(θ_{m−1}) ξ_N^rel.
  const double c = std::cos(yaws[m - 1]), s = std::sin(yaws[m - 1]);
  F_x(m, nw - 2) = c;
  F_x(m, nw - 1) = -s;
  F_y(m, nw - 2) = s;
  F_y(m, nw - 1) = c;
}

}  // namespace cpwalk
