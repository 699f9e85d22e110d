#pragma once
// Test-side wrapper around ALGLIB minqp (GPL; only tests/ and bench/ programs link it).

#include <libalglib/optimization.h>

#include <cmath>

#include "cpwalk/core/types.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk::qp::testing {

enum class AlglibAlgo { kDenseIpm, kBleic, kDenseAul };

struct AlglibQp {
  alglib::minqpstate state;
  alglib::real_2d_array h, c;
  alglib::real_1d_array g, lb, ub, al, au, x;
  alglib::minqpreport report;
  int n = 0, m = 0;

  static double conv(double v) {
    if (v == kInf) return alglib::fp_posinf;
    if (v == -kInf) return alglib::fp_neginf;
    return v;
  }

  /// Copies the problem into ALGLIB's structures (not timed by the benchmark).
  void setup(const QpProblem& p, AlglibAlgo algo, double eps) {
    n = static_cast<int>(p.g.size());
    m = static_cast<int>(p.A.rows());
    h.setlength(n, n);
    g.setlength(n);
    lb.setlength(n);
    ub.setlength(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) h[i][j] = p.H(i, j);
      g[i] = p.g[i];
      lb[i] = conv(p.lb[i]);
      ub[i] = conv(p.ub[i]);
    }
    alglib::minqpcreate(n, state);
    alglib::minqpsetquadraticterm(state, h, false);  // ½xᵀHx
    alglib::minqpsetlinearterm(state, g);
    alglib::minqpsetbc(state, lb, ub);
    if (m > 0) {
      c.setlength(m, n);
      al.setlength(m);
      au.setlength(m);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) c[i][j] = p.A(i, j);
        al[i] = conv(p.lbA[i]);
        au[i] = conv(p.ubA[i]);
      }
      alglib::minqpsetlc2dense(state, c, al, au, m);
    }
    alglib::minqpsetscaleautodiag(state);
    switch (algo) {
      case AlglibAlgo::kDenseIpm:
        alglib::minqpsetalgodenseipm(state, eps);
        break;
      case AlglibAlgo::kBleic:
        alglib::minqpsetalgobleic(state, 0.0, 0.0, eps, 0);
        break;
      case AlglibAlgo::kDenseAul:
        alglib::minqpsetalgodenseaul(state, eps, 1e4, 0);
        break;
    }
  }

  /// Runs the optimiser; returns ALGLIB's termination type (> 0: success).
  int optimize() {
    alglib::minqpoptimize(state);
    alglib::minqpresults(state, x, report);
    return static_cast<int>(report.terminationtype);
  }

  VecX solution() const {
    VecX v(n);
    for (int i = 0; i < n; ++i) v[i] = x[i];
    return v;
  }
};

}  // namespace cpwalk::qp::testing
