#pragma once
// Test-side helpers for the QP solver: seeded random problem generator and an independent KKT
// checker. Shared by tests/unit/test_qp*.cpp, the oracle tests and the benchmark. Header-only.

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "cpwalk/core/types.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk::qp::testing {

struct RandomQpOptions {
  int n = 10;
  int m = 10;
  double cond = 1e2;           ///< condition number of H (eigenvalues log-spaced in [1, cond])
  double hessian_scale = 1.0;  ///< H is multiplied by this
  // Row kinds (fractions; the rest are two-sided inequalities).
  double frac_eq_rows = 0.1;
  double frac_lower_rows = 0.15;
  double frac_upper_rows = 0.15;
  double frac_free_rows = 0.02;
  // Degenerate rows built from earlier rows (consistent with the feasible point).
  double frac_duplicate_rows = 0.0;
  double frac_parallel_rows = 0.0;
  double frac_combination_rows = 0.0;
  // Variable bounds.
  double frac_bounded_vars = 0.4;  ///< two-sided
  double frac_lower_vars = 0.1;
  double frac_upper_vars = 0.1;
  double frac_fixed_vars = 0.03;
  double width = 1.0;       ///< typical half-width of two-sided ranges around the feasible point
  double pull = 3.0;        ///< distance of the unconstrained minimiser from the feasible point
  int max_equalities = -1;  ///< cap on fixed vars + equality rows (−1: n/2)
};

struct RandomQp {
  MatX H, A;
  VecX g, lbA, ubA, lb, ub;
  VecX x_feasible;
  QpProblem problem() const { return {H, g, A, lbA, ubA, lb, ub}; }
  int n() const { return static_cast<int>(g.size()); }
  int m() const { return static_cast<int>(A.rows()); }
};

/// Symmetric positive definite matrix with eigenvalues log-spaced in [scale, scale·cond].
inline MatX random_spd(int n, double cond, double scale, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatX G(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) G(i, j) = N(rng);
  const MatX U = Eigen::HouseholderQR<MatX>(G).householderQ();
  VecX lam(n);
  for (int i = 0; i < n; ++i)
    lam[i] = scale * std::pow(cond, n == 1 ? 0.0 : static_cast<double>(i) / (n - 1));
  MatX H = U * lam.asDiagonal() * U.transpose();
  return 0.5 * (H + H.transpose());
}

inline RandomQp random_qp(const RandomQpOptions& o, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n = o.n, m = o.m;
  RandomQp q;
  q.H = random_spd(n, o.cond, o.hessian_scale, rng);
  q.x_feasible.resize(n);
  for (int i = 0; i < n; ++i) q.x_feasible[i] = N(rng);
  const VecX& xf = q.x_feasible;
  int eq_left = o.max_equalities >= 0 ? o.max_equalities : n / 2;

  q.lb.resize(n);
  q.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    const double r = U(rng);
    double c = 0.0;
    q.lb[i] = -kInf;
    q.ub[i] = kInf;
    if (r < (c += o.frac_fixed_vars) && eq_left > 0) {
      --eq_left;
      q.lb[i] = q.ub[i] = xf[i];
    } else if (r < (c += o.frac_bounded_vars)) {
      q.lb[i] = xf[i] - o.width * U(rng);
      q.ub[i] = xf[i] + o.width * U(rng);
    } else if (r < (c += o.frac_lower_vars)) {
      q.lb[i] = xf[i] - o.width * U(rng);
    } else if (r < (c += o.frac_upper_vars)) {
      q.ub[i] = xf[i] + o.width * U(rng);
    }
  }

  q.A.resize(m, n);
  q.lbA.resize(m);
  q.ubA.resize(m);
  for (int i = 0; i < m; ++i) {
    double r = U(rng);
    double c = 0.0;
    if (i > 0 && r < (c += o.frac_duplicate_rows)) {
      const int j = static_cast<int>(U(rng) * i);
      if (q.lbA[j] == q.ubA[j] && eq_left <= 0) goto fresh;
      if (q.lbA[j] == q.ubA[j]) --eq_left;
      q.A.row(i) = q.A.row(j);
      q.lbA[i] = q.lbA[j];
      q.ubA[i] = q.ubA[j];
      continue;
    }
    if (i > 0 && r < (c += o.frac_parallel_rows)) {
      const int j = static_cast<int>(U(rng) * i);
      if (q.lbA[j] == q.ubA[j] && eq_left <= 0) goto fresh;
      if (q.lbA[j] == q.ubA[j]) --eq_left;
      double a = 0.5 + 2.0 * U(rng);
      if (U(rng) < 0.5) a = -a;
      q.A.row(i) = a * q.A.row(j);
      q.lbA[i] = a > 0 ? a * q.lbA[j] : a * q.ubA[j];
      q.ubA[i] = a > 0 ? a * q.ubA[j] : a * q.lbA[j];
      if (q.lbA[i] == q.ubA[i]) q.ubA[i] = q.lbA[i];  // keep exact equalities exact
      continue;
    }
    if (i > 1 && r < (c += o.frac_combination_rows)) {
      const int j = static_cast<int>(U(rng) * i), k = static_cast<int>(U(rng) * i);
      q.A.row(i) = q.A.row(j) + q.A.row(k);
      q.lbA[i] = q.lbA[j] + q.lbA[k];  // −inf stays −inf
      q.ubA[i] = q.ubA[j] + q.ubA[k];
      if (std::isnan(q.lbA[i])) q.lbA[i] = -kInf;
      if (std::isnan(q.ubA[i])) q.ubA[i] = kInf;
      if (q.lbA[i] == q.ubA[i]) {
        if (eq_left <= 0) {
          q.lbA[i] -= 1.0;  // relax: keep it consistent but not an equality
        } else {
          --eq_left;
        }
      }
      continue;
    }
  fresh:
    r = U(rng);
    c = 0.0;
    for (int j = 0; j < n; ++j) q.A(i, j) = N(rng);
    const double ax = q.A.row(i).dot(xf);
    q.lbA[i] = -kInf;
    q.ubA[i] = kInf;
    if (r < (c += o.frac_eq_rows) && eq_left > 0) {
      --eq_left;
      q.lbA[i] = q.ubA[i] = ax;
    } else if (r < (c += o.frac_lower_rows)) {
      q.lbA[i] = ax - o.width * U(rng);
    } else if (r < (c += o.frac_upper_rows)) {
      q.ubA[i] = ax + o.width * U(rng);
    } else if (r < (c += o.frac_free_rows)) {
      // free row
    } else {
      q.lbA[i] = ax - o.width * U(rng);
      q.ubA[i] = ax + o.width * U(rng);
    }
  }
  VecX target(n);
  for (int i = 0; i < n; ++i) target[i] = xf[i] + o.pull * N(rng);
  q.g = -q.H * target;
  return q;
}

/// KKT residuals measured independently of the solver. Scaling (documented in docs/qp.md):
///  stationarity  ‖Hx+g+y_b+Aᵀy_r‖∞ / (1 + ‖H‖∞‖x‖∞ + ‖g‖∞ + ‖Aᵀ‖∞‖y_r‖∞ + ‖y_b‖∞)
///  primal        max_i viol_i / (1 + ‖a_i‖₁‖x‖∞ + |bound_i|)            (a_i = e_i for bounds)
///  dual          max |y_i| on a side that is −inf/+inf (wrong sign) / (1 + ‖y‖∞)
///  complementarity max |y_i|·slack_i / ((1 + ‖y‖∞)(1 + ‖a_i‖₁‖x‖∞ + |bound_i|))
struct Kkt {
  double stationarity = 0, primal = 0, dual = 0, complementarity = 0;
  double max() const { return std::max({stationarity, primal, dual, complementarity}); }
};

inline Kkt kkt_residuals(const QpProblem& p, const VecX& x_full, const VecX& yb_full,
                         const VecX& yr_full) {
  const int n = static_cast<int>(p.g.size()), m = static_cast<int>(p.A.rows());
  const VecX x = x_full.head(n), yb = yb_full.head(n);
  const VecX yr = m > 0 ? VecX(yr_full.head(m)) : VecX(0);
  Kkt k;
  VecX st = p.H * x + p.g + yb;
  double aty_norm = 0.0, a_inf = 0.0;
  if (m > 0) {
    st += p.A.transpose() * yr;
    a_inf = p.A.cwiseAbs().colwise().sum().maxCoeff();
    aty_norm = a_inf * yr.lpNorm<Eigen::Infinity>();
  }
  const double xn = x.lpNorm<Eigen::Infinity>();
  const double h_inf = p.H.cwiseAbs().rowwise().sum().maxCoeff();
  k.stationarity =
      st.lpNorm<Eigen::Infinity>() /
      (1.0 + h_inf * xn + p.g.lpNorm<Eigen::Infinity>() + aty_norm + yb.lpNorm<Eigen::Infinity>());
  const double ymax =
      std::max(yb.lpNorm<Eigen::Infinity>(), m > 0 ? yr.lpNorm<Eigen::Infinity>() : 0.0);
  auto one = [&](double v, double lo, double hi, double y, double a1) {
    const double bmag =
        std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0);
    const double sc = 1.0 + a1 * xn + bmag;
    double viol = 0.0;
    if (std::isfinite(lo)) viol = std::max(viol, lo - v);
    if (std::isfinite(hi)) viol = std::max(viol, v - hi);
    k.primal = std::max(k.primal, viol / sc);
    if (y > 0.0) {
      if (!std::isfinite(hi)) {
        k.dual = std::max(k.dual, y / (1.0 + ymax));
      } else {
        k.complementarity = std::max(k.complementarity, y * std::abs(hi - v) / ((1 + ymax) * sc));
      }
    } else if (y < 0.0) {
      if (!std::isfinite(lo)) {
        k.dual = std::max(k.dual, -y / (1.0 + ymax));
      } else {
        k.complementarity = std::max(k.complementarity, -y * std::abs(v - lo) / ((1 + ymax) * sc));
      }
    }
  };
  for (int i = 0; i < n; ++i) one(x[i], p.lb[i], p.ub[i], yb[i], 1.0);
  if (m > 0) {
    const VecX ax = p.A * x;
    for (int i = 0; i < m; ++i) one(ax[i], p.lbA[i], p.ubA[i], yr[i], p.A.row(i).lpNorm<1>());
  }
  return k;
}

inline Kkt kkt_residuals(const QpProblem& p, const QpResult& r) {
  return kkt_residuals(p, r.x, r.y_bounds, r.y_rows);
}

/// Relative distance between two solutions: ‖a−b‖∞ / (1 + ‖b‖∞).
inline double rel_diff(const VecX& a, const VecX& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
}

}  // namespace cpwalk::qp::testing
