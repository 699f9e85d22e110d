// Property tests of cpwalk::qp::DenseQpSolver: KKT residuals on thousands of seeded random
// problems, infeasibility, statuses, warm start, inverse-factor mode.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "../oracle/qp_random.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace {

using cpwalk::kInf;
using cpwalk::kNaN;
using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
using cpwalk::qp::testing::Kkt;
using cpwalk::qp::testing::kkt_residuals;
using cpwalk::qp::testing::random_qp;
using cpwalk::qp::testing::RandomQp;
using cpwalk::qp::testing::RandomQpOptions;
using cpwalk::qp::testing::rel_diff;

constexpr double kKktTol = 1e-8;

// Runs `count` random problems drawn by `make`, checks optimality + KKT at `tol`; returns the
// worst residual seen.
template <class Make>
double run_family(const char* name, int count, uint64_t seed, Make make, double tol = kKktTol) {
  std::mt19937_64 rng(seed);
  double worst = 0.0;
  int max_it = 0;
  for (int k = 0; k < count; ++k) {
    const RandomQp q = make(rng);
    DenseQpSolver solver(std::max(1, q.n()), std::max(1, q.m()));
    const QpResult& r = solver.solve(q.problem());
    EXPECT_EQ(r.status, QpStatus::kOptimal)
        << name << " problem " << k << " n=" << q.n() << " m=" << q.m();
    if (r.status != QpStatus::kOptimal) continue;
    const Kkt e = kkt_residuals(q.problem(), r);
    EXPECT_LE(e.max(), tol) << name << " problem " << k << ": stat " << e.stationarity << " primal "
                            << e.primal << " dual " << e.dual << " compl " << e.complementarity;
    // The solver's own report agrees (same order of magnitude; its scaling differs slightly).
    EXPECT_LE(r.stationarity_residual, 10 * tol) << name << " " << k;
    EXPECT_LE(r.primal_residual, 10 * tol) << name << " " << k;
    EXPECT_LE(r.dual_residual, 10 * tol) << name << " " << k;
    EXPECT_LE(r.complementarity_residual, 10 * tol) << name << " " << k;
    EXPECT_TRUE(r.x.head(q.n()).allFinite());
    EXPECT_EQ(r.active_count, static_cast<int>(r.active_set.size()));
    worst = std::max(worst, e.max());
    max_it = std::max(max_it, r.iterations);
  }
  std::printf("[ qp ] %-28s %5d problems, worst KKT residual %.2e, max iterations %d\n", name,
              count, worst, max_it);
  return worst;
}

int rand_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

TEST(qp_kkt, RandomWellConditioned) {
  run_family("well-conditioned", 2000, 1, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 40);
    o.m = rand_int(rng, 0, 60);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 3)(rng));
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, RandomIllConditioned) {
  // cond(H) from 1e6 to 1e10, with H scaled by up to 1e±3.
  run_family("ill-conditioned", 600, 2, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 2, 40);
    o.m = rand_int(rng, 0, 60);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(6, 10)(rng));
    o.hessian_scale = std::pow(10.0, std::uniform_real_distribution<double>(-3, 3)(rng));
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, Degenerate) {
  // Duplicate, parallel and linear-combination rows: redundant active constraints.
  run_family("degenerate", 1000, 3, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 2, 30);
    o.m = rand_int(rng, 2, 60);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 6)(rng));
    o.frac_duplicate_rows = 0.15;
    o.frac_parallel_rows = 0.15;
    o.frac_combination_rows = 0.15;
    o.width = 0.2 * std::uniform_real_distribution<double>(0, 1)(rng);  // many active
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, TightAtOnePoint) {
  // Many constraints pass exactly through the feasible point (width 0): heavy degeneracy.
  run_family("tight", 500, 4, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 2, 25);
    o.m = rand_int(rng, 1, 50);
    o.width = std::uniform_real_distribution<double>(0, 1)(rng) < 0.5 ? 0.0 : 1e-9;
    o.frac_duplicate_rows = 0.1;
    o.frac_combination_rows = 0.1;
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, EqualitiesRowsAndBounds) {
  run_family("equalities", 500, 5, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 2, 30);
    o.m = rand_int(rng, 1, 30);
    o.frac_eq_rows = 0.5;
    o.frac_fixed_vars = 0.3;
    o.max_equalities = o.n - 1;
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, BoundsOnly) {
  run_family("bounds only (m=0)", 500, 6, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 50);
    o.m = 0;
    o.frac_bounded_vars = 0.6;
    o.frac_lower_vars = 0.15;
    o.frac_upper_vars = 0.15;
    o.frac_fixed_vars = 0.05;
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 8)(rng));
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, RowsOnly) {
  run_family("rows only", 500, 7, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 40);
    o.m = rand_int(rng, 1, 80);
    o.frac_bounded_vars = o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, OneSidedRows) {
  run_family("one-sided rows", 500, 8, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 40);
    o.m = rand_int(rng, 1, 80);
    o.frac_eq_rows = 0.0;
    o.frac_lower_rows = 0.5;
    o.frac_upper_rows = 0.5;
    o.frac_free_rows = 0.0;
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, Unconstrained) {
  run_family("unconstrained", 200, 9, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 60);
    o.m = 0;
    o.frac_bounded_vars = o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 10)(rng));
    return random_qp(o, rng);
  });
}

TEST(qp_kkt, ControllerSize) {
  // n = 136, m = 256 two-sided rows, a few bounds; the unconstrained minimiser close to the
  // feasible set so that ~10–30 rows end up active.
  run_family("controller size 136x256", 40, 10, [](std::mt19937_64& rng) {
    RandomQpOptions o;
    o.n = 136;
    o.m = 256;
    o.cond = 1e4;
    o.frac_eq_rows = 0.0;
    o.frac_lower_rows = o.frac_upper_rows = o.frac_free_rows = 0.0;
    o.frac_bounded_vars = 0.05;
    o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
    o.width = 5.0;
    o.pull = 1.0;
    return random_qp(o, rng);
  });
}

// Rows with few non-zeros (as in the controller's QP), mixed with dense rows: the solver's
// compressed-row paths (L⁻¹aᵢ from the columns of Linv, the compressed scan A x after a few
// iterations) must give the same KKT points in both modes, cold and warm.
RandomQp sparsified(RandomQp q, double density, double dense_rows, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < q.m(); ++i) {
    const double before = q.A.row(i).dot(q.x_feasible);
    if (U(rng) >= dense_rows) {
      for (int j = 0; j < q.n(); ++j)
        if (U(rng) >= density) q.A(i, j) = 0.0;
      q.A(i, rand_int(rng, 0, q.n() - 1)) = 1.0 + U(rng);  // at least one non-zero
    }
    const double shift = q.A.row(i).dot(q.x_feasible) - before;
    if (q.lbA[i] == q.ubA[i]) {
      q.lbA[i] = q.ubA[i] = q.lbA[i] + shift;
    } else {
      q.lbA[i] += shift;  // ±inf stays ±inf
      q.ubA[i] += shift;
    }
  }
  return q;
}

TEST(qp_kkt, SparseRows) {
  std::mt19937_64 rng(17);
  double worst = 0.0, worst_d = 0.0;
  int max_it = 0;
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o;
    const bool big = k % 3 == 0;
    o.n = big ? rand_int(rng, 60, 136) : rand_int(rng, 2, 40);
    o.m = big ? rand_int(rng, 60, 256) : rand_int(rng, 0, 80);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 6)(rng));
    o.pull = std::uniform_real_distribution<double>(0.5, 6.0)(rng);
    o.width = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    if (k % 4 == 1) o.frac_duplicate_rows = o.frac_parallel_rows = 0.05;
    const double density = std::uniform_real_distribution<double>(0.02, 0.3)(rng);
    const double dense_rows = k % 2 == 0 ? 0.0 : 0.2;
    const RandomQp q = sparsified(random_qp(o, rng), density, dense_rows, rng);
    const MatX L = Eigen::LLT<MatX>(q.H).matrixL();
    const MatX Linv = L.triangularView<Eigen::Lower>().solve(MatX::Identity(o.n, o.n));
    QpSettings st;
    st.max_iterations = 100000;  // a nonsense guess may take more than the default 500
    DenseQpSolver a(o.n, std::max(1, o.m), st), b(o.n, std::max(1, o.m), st);
    const QpResult& ra = a.solve(q.problem());
    ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
    const VecX xa = ra.x.head(o.n);
    const std::vector<ActiveConstraint> exact(ra.active_set.begin(), ra.active_set.end());
    EXPECT_LE(kkt_residuals(q.problem(), ra).max(), kKktTol) << k;
    worst = std::max(worst, kkt_residuals(q.problem(), ra).max());
    max_it = std::max(max_it, ra.iterations);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<ActiveConstraint> guess;
      if (trial == 1) guess = exact;
      if (trial == 2)
        for (int i = 0; i < o.n / 2 + o.m / 2; ++i)
          guess.push_back({rand_int(rng, 0, o.n + o.m - 1), rand_int(rng, 0, 1) == 1});
      b.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
      const QpResult& rb = b.solve_with_inverse_factor(q.problem(), Linv);
      ASSERT_EQ(rb.status, QpStatus::kOptimal) << k << " trial " << trial;
      const Kkt e = kkt_residuals(q.problem(), rb);
      EXPECT_LE(e.max(), kKktTol) << k << " trial " << trial << ": stat " << e.stationarity
                                  << " primal " << e.primal << " dual " << e.dual;
      const double d = rel_diff(rb.x.head(o.n), xa);
      EXPECT_LE(d, 1e-8) << k << " trial " << trial;
      worst = std::max(worst, e.max());
      worst_d = std::max(worst_d, d);
    }
  }
  std::printf(
      "[ qp ] sparse rows: worst KKT residual %.2e, worst difference between modes %.2e, "
      "max iterations %d\n",
      worst, worst_d, max_it);
}

// QpProblem::rows: the caller's non-zeros of A (here with some explicit zeros listed too).
struct ListedRows {
  std::vector<int> count, col;
  std::vector<double> val;
  SparseRows view;
  ListedRows(const MatX& A, std::mt19937_64& rng) {
    const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
    count.assign(m, 0);
    col.assign(static_cast<size_t>(m) * n, 0);
    val.assign(static_cast<size_t>(m) * n, 0.0);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j)
        if (A(i, j) != 0.0 || rand_int(rng, 0, 9) == 0) {
          col[static_cast<size_t>(i) * n + count[i]] = j;
          val[static_cast<size_t>(i) * n + count[i]++] = A(i, j);
        }
    view = SparseRows{count.data(), col.data(), val.data(), n};
  }
};

TEST(qp_kkt, CallerSparseRowsGiveTheSameSolution) {
  std::mt19937_64 rng(23);
  for (int k = 0; k < 120; ++k) {
    RandomQpOptions o;
    o.n = k % 3 == 0 ? rand_int(rng, 60, 136) : rand_int(rng, 2, 40);
    o.m = k % 3 == 0 ? rand_int(rng, 60, 256) : rand_int(rng, 1, 80);
    o.pull = std::uniform_real_distribution<double>(0.5, 6.0)(rng);
    const double density = std::uniform_real_distribution<double>(0.02, 0.3)(rng);
    const RandomQp q = sparsified(random_qp(o, rng), density, 0.0, rng);
    const MatX L = Eigen::LLT<MatX>(q.H).matrixL();
    const MatX Linv = L.triangularView<Eigen::Lower>().solve(MatX::Identity(o.n, o.n));
    const ListedRows listed(q.A, rng);
    QpProblem with_rows = q.problem();
    with_rows.rows = &listed.view;
    QpSettings st;
    st.max_iterations = 100000;
    DenseQpSolver a(o.n, o.m, st), b(o.n, o.m, st);
    for (int mode = 0; mode < 2; ++mode) {  // H given, then Linv given
      const QpResult& ra =
          mode == 0 ? a.solve(q.problem()) : a.solve_with_inverse_factor(q.problem(), Linv);
      const QpResult& rb =
          mode == 0 ? b.solve(with_rows) : b.solve_with_inverse_factor(with_rows, Linv);
      ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
      ASSERT_EQ(rb.status, QpStatus::kOptimal) << k;
      EXPECT_LE(kkt_residuals(q.problem(), rb).max(), kKktTol) << k;
      EXPECT_LE(rel_diff(rb.x.head(o.n), ra.x.head(o.n)), 1e-9) << k << " mode " << mode;
    }
  }
}

// With QpProblem::rows the compressed rows are all the solver reads of A (the translation MPC
// keeps only those): a dense A of NaN gives the solution of the plain solve with the real A, on
// dense and sparse rows alike (dense rows took the solver's dense paths before).
TEST(qp_kkt, CallerSparseRowsAreAllOfATheSolverReads) {
  std::mt19937_64 rng(31);
  for (int k = 0; k < 90; ++k) {
    RandomQpOptions o;
    o.n = k % 3 == 0 ? rand_int(rng, 40, 100) : rand_int(rng, 2, 30);
    o.m = k % 3 == 0 ? rand_int(rng, 40, 160) : rand_int(rng, 1, 60);
    const double density = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    const RandomQp q = sparsified(random_qp(o, rng), density, 0.0, rng);
    const MatX L = Eigen::LLT<MatX>(q.H).matrixL();
    const MatX Linv = L.triangularView<Eigen::Lower>().solve(MatX::Identity(o.n, o.n));
    const ListedRows listed(q.A, rng);
    const MatX nan_A = MatX::Constant(o.m, o.n, kNaN);
    QpProblem rows_only{q.H, q.g, nan_A, q.lbA, q.ubA, q.lb, q.ub};
    rows_only.rows = &listed.view;
    QpSettings st;
    st.max_iterations = 100000;
    DenseQpSolver a(o.n, o.m, st), b(o.n, o.m, st);
    for (int mode = 0; mode < 2; ++mode) {        // H given, then Linv given
      const QpResult& ra = a.solve(q.problem());  // the oracle: plain dense solve, real A
      const QpResult& rb =
          mode == 0 ? b.solve(rows_only) : b.solve_with_inverse_factor(rows_only, Linv);
      ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
      ASSERT_EQ(rb.status, QpStatus::kOptimal) << k << " mode " << mode;
      EXPECT_LE(kkt_residuals(q.problem(), rb).max(), kKktTol) << k;
      EXPECT_LE(rel_diff(rb.x.head(o.n), ra.x.head(o.n)), 1e-9) << k << " mode " << mode;
    }
  }
}

TEST(qp_status, InvalidCallerSparseRows) {
  std::mt19937_64 rng(29);
  RandomQpOptions o;
  o.n = 6;
  o.m = 4;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver solver(o.n, o.m);
  for (int bad = 0; bad < 4; ++bad) {
    ListedRows listed(q.A, rng);
    if (bad == 0) listed.count[1] = o.n + 1;                       // more entries than columns
    if (bad == 1) listed.col[static_cast<size_t>(2) * o.n] = o.n;  // column out of range
    if (bad == 2) std::swap(listed.col[0], listed.col[1]);         // not increasing
    if (bad == 3) listed.view.count = nullptr;
    QpProblem p = q.problem();
    p.rows = &listed.view;
    EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput) << bad;
  }
}

// The rows' check (columns strictly increasing, in range) wherever a fault is in a long row:
// the check counts the non-increasing steps without a branch (dense_qp.cpp), so the fault is
// put at every position of the row, in the vectorised body and in its tail.
TEST(qp_status, CallerSparseRowsFaultAnywhereIsInvalid) {
  std::mt19937_64 rng(31);
  RandomQpOptions o;
  o.n = 23;
  o.m = 5;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver solver(o.n, o.m);
  std::vector<int> count(o.m, o.n), col(static_cast<size_t>(o.m) * o.n);
  std::vector<double> val(col.size());
  for (int i = 0; i < o.m; ++i)
    for (int j = 0; j < o.n; ++j)
      col[static_cast<size_t>(i) * o.n + j] = j, val[i * o.n + j] = q.A(i, j);
  SparseRows rows{count.data(), col.data(), val.data(), o.n};
  QpProblem p = q.problem();
  p.rows = &rows;
  ASSERT_EQ(solver.solve(p).status, QpStatus::kOptimal);
  for (int i = 0; i < o.m; ++i)
    for (int t = 0; t < o.n; ++t)
      for (int fault = 0; fault < 3; ++fault) {
        int& c = col[static_cast<size_t>(i) * o.n + t];
        const int keep = c;
        if (fault == 0) c = t > 0 ? t - 1 : -1;         // repeats the previous column (or < 0)
        if (fault == 1) c = t + 1 < o.n ? t + 2 : o.n;  // passes the next one (or ≥ n)
        if (fault == 2) c = t == 0 ? o.n - 1 : 0;       // far out of order
        EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput)
            << "row " << i << " position " << t << " fault " << fault;
        c = keep;
      }
  EXPECT_EQ(solver.solve(p).status, QpStatus::kOptimal);
}

// The bounds' check (no NaN, lo ≤ hi, lo < +inf, hi > −inf; one branch-free pass) at every
// position of the bounds and of the rows' sides, each fault alone; the valid extremes stay valid.
TEST(qp_status, InvalidBoundAnywhereIsInvalid) {
  std::mt19937_64 rng(37);
  RandomQpOptions o;
  o.n = 11;
  o.m = 9;
  o.frac_fixed_vars = 0.0;
  o.frac_eq_rows = 0.0;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver solver(o.n, o.m);
  const std::array<std::pair<double, double>, 7> bad = {{{kNaN, 1.0},
                                                         {-1.0, kNaN},
                                                         {kNaN, kNaN},
                                                         {1.0, -1.0},
                                                         {kInf, kInf},
                                                         {-kInf, -kInf},
                                                         {kInf, -kInf}}};
  for (int side = 0; side < 2; ++side) {
    const int count = side == 0 ? o.n : o.m;
    for (int i = 0; i < count; ++i) {
      for (const auto& [lo, hi] : bad) {
        RandomQp c = q;
        (side == 0 ? c.lb : c.lbA)[i] = lo;
        (side == 0 ? c.ub : c.ubA)[i] = hi;
        EXPECT_EQ(solver.solve(c.problem()).status, QpStatus::kInvalidInput)
            << (side == 0 ? "bound " : "row ") << i << ": " << lo << ", " << hi;
      }
      RandomQp c = q;  // free, and fixed at a value: valid
      (side == 0 ? c.lb : c.lbA)[i] = -kInf;
      (side == 0 ? c.ub : c.ubA)[i] = kInf;
      EXPECT_NE(solver.solve(c.problem()).status, QpStatus::kInvalidInput) << side << " " << i;
    }
  }
}

// The reported primal and complementarity residuals are the plain formula over every bound and
// row (docs/qp.md "Tolerances"), bit for bit: the solver evaluates it only for the violated
// constraints and the working set (dense_qp.cpp, compute_residuals). Rows with one non-zero make
// A x exact, so the test's s is the solver's; iteration caps of 1–3 leave many constraints
// violated, the optimum only rounding-sized violations on the working set.
TEST(qp_kkt, ReportedResidualsAreThePlainFormula) {
  std::mt19937_64 rng(41);
  int violated_seen = 0, active_seen = 0;
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 30);
    o.m = rand_int(rng, 0, 40);
    o.frac_free_rows = 0.1;
    RandomQp q = random_qp(o, rng);
    for (int i = 0; i < o.m; ++i) {  // one non-zero a row, at a random column
      const int j = rand_int(rng, 0, o.n - 1);
      const double a = q.A(i, j) != 0.0 ? q.A(i, j) : 1.0;
      q.A.row(i).setZero();
      q.A(i, j) = a;
    }
    QpSettings st;
    st.max_iterations = k % 2 == 0 ? rand_int(rng, 1, 3) : 100000;
    DenseQpSolver solver(o.n, std::max(1, o.m), st);
    const QpResult& r = solver.solve(q.problem());
    if (r.status == QpStatus::kInvalidInput || r.status == QpStatus::kNumericalFailure) continue;
    const VecX x = r.x.head(o.n), s = q.A * x;
    const double ymax = std::max(r.y_bounds.head(o.n).lpNorm<Eigen::Infinity>(),
                                 o.m > 0 ? r.y_rows.head(o.m).lpNorm<Eigen::Infinity>() : 0.0);
    double pr = 0.0, cp = 0.0;
    const auto plain = [&](double v, double lo, double hi, double y) {
      const double viol = std::max(std::max(0.0, lo - v), v - hi);
      const double bmag =
          std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0);
      pr = std::max(pr, viol / (1.0 + std::abs(v) + bmag));
      if (y != 0.0) {
        const double slack = y > 0.0 ? hi - v : v - lo;
        cp = std::max(cp, std::abs(y) * std::abs(slack) / ((1.0 + ymax) * (1.0 + bmag)));
        ++active_seen;
      }
      violated_seen += viol > 0.0;
    };
    for (int i = 0; i < o.n; ++i) plain(x[i], q.lb[i], q.ub[i], r.y_bounds[i]);
    for (int i = 0; i < o.m; ++i) plain(s[i], q.lbA[i], q.ubA[i], r.y_rows[i]);
    EXPECT_EQ(r.primal_residual, pr) << k << " " << to_string(r.status);
    EXPECT_EQ(r.complementarity_residual, cp) << k << " " << to_string(r.status);
  }
  EXPECT_GT(violated_seen, 100);
  EXPECT_GT(active_seen, 100);
}

// QpProblem::blocks: H = M Mᵀ with M lower triangular by blocks [M00 0 0; 0 M11 0; M20 M21 M22]
// (the translation MPC's structure: H and L⁻¹ = M⁻¹ have zero (1, 0) blocks), sometimes a
// pattern with more blocks or every block marked.
struct BlockedQp {
  RandomQp q;
  MatX Linv;
  BlockPattern pattern;
};

BlockedQp blocked_qp(std::mt19937_64& rng, int k) {
  RandomQpOptions o;
  const bool big = k % 3 == 0;
  o.n = big ? rand_int(rng, 60, 136) : rand_int(rng, 3, 40);
  o.m = big ? rand_int(rng, 60, 256) : rand_int(rng, 0, 80);
  o.pull = std::uniform_real_distribution<double>(0.5, 6.0)(rng);
  BlockedQp b{random_qp(o, rng), MatX(), BlockPattern{}};
  const int n = o.n, a = rand_int(rng, 1, n - 2), c = rand_int(rng, a + 1, n - 1);
  b.pattern.count = 3;
  b.pattern.start = {0, a, c, n};
  b.pattern.set_lower(2, 0);
  b.pattern.set_lower(2, 1);
  if (k % 5 == 1) b.pattern.set_lower(1, 0);  // marked but zero: still correct
  std::normal_distribution<double> nd;
  MatX M = MatX::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    M(j, j) = 1.0 + std::abs(nd(rng));
    for (int i = j + 1; i < n; ++i)
      if (!(i >= a && i < c && j < a)) M(i, j) = 0.3 * nd(rng) / std::sqrt(n);
  }
  b.q.H = M * M.transpose();
  b.q.H = 0.5 * (b.q.H + b.q.H.transpose()).eval();
  b.Linv = M.triangularView<Eigen::Lower>().solve(MatX::Identity(n, n));
  for (int j = 0; j < a; ++j)  // exact zeros where the pattern says so
    for (int i = a; i < c; ++i) b.Linv(i, j) = b.q.H(i, j) = b.q.H(j, i) = 0.0;
  return b;
}

// The blocked solve (the pattern given) against the plain one (no pattern) on 150 problems of
// `make`: H given and Linv given, each cold and from the plain solve's exact working set.
void expect_blocked_solve_agrees(const char* what, BlockedQp (*make)(std::mt19937_64&, int),
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double worst = 0.0, worst_d = 0.0;
  for (int k = 0; k < 150; ++k) {
    const BlockedQp b = make(rng, k);
    const int n = b.q.n(), m = std::max(1, b.q.m());
    QpProblem with = b.q.problem();
    with.blocks = &b.pattern;
    QpSettings st;
    st.max_iterations = 100000;
    DenseQpSolver plain(n, m, st), blocked(n, m, st);
    for (int mode = 0; mode < 2; ++mode) {  // H given, then Linv given
      const QpResult& ra = mode == 0 ? plain.solve(b.q.problem())
                                     : plain.solve_with_inverse_factor(b.q.problem(), b.Linv);
      ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
      const VecX xa = ra.x.head(n);
      const std::vector<ActiveConstraint> exact(ra.active_set.begin(), ra.active_set.end());
      for (int trial = 0; trial < 2; ++trial) {  // cold, then from the exact working set
        std::vector<ActiveConstraint> guess;
        if (trial == 1) guess = exact;
        blocked.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
        const QpResult& rb =
            mode == 0 ? blocked.solve(with) : blocked.solve_with_inverse_factor(with, b.Linv);
        ASSERT_EQ(rb.status, QpStatus::kOptimal) << k << " mode " << mode;
        const Kkt e = kkt_residuals(b.q.problem(), rb);
        EXPECT_LE(e.max(), kKktTol) << k << " mode " << mode << " trial " << trial;
        const double d = rel_diff(rb.x.head(n), xa);
        EXPECT_LE(d, 1e-9) << k << " mode " << mode << " trial " << trial;
        EXPECT_NEAR(rb.objective, ra.objective, 1e-9 * (1.0 + std::abs(ra.objective))) << k;
        worst = std::max(worst, e.max());
        worst_d = std::max(worst_d, d);
      }
    }
  }
  std::printf("[ qp ] %s: worst KKT residual %.2e, worst difference %.2e\n", what, worst, worst_d);
}

TEST(qp_kkt, BlockPatternGivesTheSameSolution) {
  expect_blocked_solve_agrees("block pattern", blocked_qp, 31);
}

// BlockPattern::same_diagonal: 2–5 blocks, the last one coupled to all the others, each of the
// others either new or a copy of an earlier one (the same diagonal block of M, hence of H = M Mᵀ
// and L⁻¹ = M⁻¹; the translation MPC's [ξ_x; ξ_y; w] with one copy). Pairs and a left-over
// single copy, adjacent or not.
BlockedQp repeated_diagonal_qp(std::mt19937_64& rng, int k) {
  const int nb = rand_int(rng, 2, 5);
  std::vector<int> size(nb), copy(nb, -1);
  for (int b = 0; b + 1 < nb; ++b) {
    std::vector<int> originals;
    for (int c = 0; c < b; ++c)
      if (copy[c] < 0) originals.push_back(c);
    if (!originals.empty() && (b == nb - 2 || rand_int(rng, 0, 1) == 1)) {
      copy[b] = originals[static_cast<size_t>(rand_int(rng, 0, int(originals.size()) - 1))];
      size[b] = size[copy[b]];
    } else {
      size[b] = k % 3 == 0 ? rand_int(rng, 20, 64) : rand_int(rng, 1, 12);
    }
  }
  size[nb - 1] = rand_int(rng, 1, 16);
  BlockPattern pattern;
  pattern.count = nb;
  pattern.start[0] = 0;
  for (int b = 0; b < nb; ++b) pattern.start[b + 1] = pattern.start[b] + size[b];
  const int n = pattern.start[nb];
  for (int b = 0; b + 1 < nb; ++b) {
    pattern.set_lower(nb - 1, b);
    if (copy[b] >= 0) pattern.set_same_diagonal(b, copy[b]);
  }
  RandomQpOptions o;
  o.n = n;
  o.m = k % 3 == 0 ? rand_int(rng, 20, 256) : rand_int(rng, 0, 60);
  o.pull = std::uniform_real_distribution<double>(0.5, 6.0)(rng);
  BlockedQp q{random_qp(o, rng), MatX(), pattern};
  std::normal_distribution<double> nd;
  MatX M = MatX::Zero(n, n);
  for (int b = 0; b < nb; ++b) {
    const int s0 = pattern.start[b], len = size[b];
    if (copy[b] >= 0) {
      const int c0 = pattern.start[copy[b]];
      M.block(s0, s0, len, len) = M.block(c0, c0, len, len);
      continue;
    }
    for (int j = 0; j < len; ++j) {
      M(s0 + j, s0 + j) = 1.0 + std::abs(nd(rng));
      for (int i = j + 1; i < len; ++i) M(s0 + i, s0 + j) = 0.3 * nd(rng) / std::sqrt(len);
    }
  }
  const int sl = pattern.start[nb - 1];
  for (int i = sl; i < n; ++i)
    for (int j = 0; j < sl; ++j) M(i, j) = 0.3 * nd(rng) / std::sqrt(n);
  q.q.H = M * M.transpose();
  q.q.H = 0.5 * (q.q.H + q.q.H.transpose()).eval();
  q.Linv = M.triangularView<Eigen::Lower>().solve(MatX::Identity(n, n));
  for (int b = 0; b + 1 < nb; ++b) {  // exact zeros and exact copies where the pattern says so
    const int s0 = pattern.start[b], len = size[b];
    for (int c = 0; c + 1 < nb; ++c)
      if (c != b)
        q.q.H.block(s0, pattern.start[c], len, size[c]).setZero(),
            q.Linv.block(s0, pattern.start[c], len, size[c]).setZero();
    if (copy[b] >= 0) {
      const int c0 = pattern.start[copy[b]];
      q.q.H.block(s0, s0, len, len) = q.q.H.block(c0, c0, len, len).eval();
      q.Linv.block(s0, s0, len, len) = q.Linv.block(c0, c0, len, len).eval();
    }
  }
  return q;
}

TEST(qp_kkt, RepeatedDiagonalBlocksGiveTheSameSolution) {
  expect_blocked_solve_agrees("repeated diagonal blocks", repeated_diagonal_qp, 41);
}

TEST(qp_status, InvalidBlockPattern) {
  std::mt19937_64 rng(37);
  RandomQpOptions o;
  o.n = 6;
  o.m = 4;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver solver(o.n, o.m);
  for (int bad = 0; bad < 9; ++bad) {
    BlockPattern b;
    b.count = 2;
    b.start = {0, 3, 6};
    if (bad == 0) b.count = 0;
    if (bad == 1) b.count = BlockPattern::kMaxBlocks + 1;
    if (bad == 2) b.start = {0, 3, 5};                             // does not end at n
    if (bad == 3) b.start = {0, 0, 6};                             // empty block
    if (bad == 4) b.start = {1, 3, 6};                             // does not start at 0
    if (bad == 5) b.start = {0, 2, 6}, b.set_same_diagonal(1, 0);  // sizes differ
    if (bad == 6) b.set_same_diagonal(0, 0);                       // not an earlier block
    if (bad == 7) b.set_same_diagonal(2, 0);                       // beyond the count
    if (bad == 8)
      b.count = 3, b.start = {0, 2, 4, 6}, b.set_same_diagonal(1, 0),
      b.set_same_diagonal(2, 1);  // a copy of a copy
    QpProblem p = q.problem();
    p.blocks = &b;
    EXPECT_EQ(solver.solve(p).status, QpStatus::kInvalidInput) << bad;
  }
  BlockPattern ok;
  ok.count = 1;
  ok.start = {0, 6};
  QpProblem p = q.problem();
  p.blocks = &ok;
  EXPECT_EQ(solver.solve(p).status, QpStatus::kOptimal);
}

// QpProblem::linv_factored / h_factored: L⁻¹ = [A 0 0; 0 B 0; X Y C] with X = U_x V_xᵀ and
// Y = U_y V_yᵀ of rank r (1..len + 2: also above the block's size), so H = (L⁻ᵀL⁻¹)⁻¹ has
// (2, h) blocks of the same rank, −C⁻¹U_h ((A⁻¹A⁻ᵀ or B⁻¹B⁻ᵀ) V_h)ᵀ (the translation MPC's
// footstep rows). Those blocks of the dense Linv and H passed are NaN: the solver must not read
// them. Against the plain solve (no pattern, the whole Linv and H), cold and from its exact
// working set, with dense rows (the batch of forced adds) and sparse ones (column images).
struct FactoredQp {
  RandomQp q;
  MatX Linv, Ux, Vx, Uy, Vy, HUx, HVx, HUy, HVy;
  BlockPattern pattern;
  int s1 = 0, s2 = 0;
};

MatX random_lower(int len, std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  MatX T = MatX::Zero(len, len);
  for (int j = 0; j < len; ++j) {
    T(j, j) = 1.0 + std::abs(nd(rng));
    for (int i = j + 1; i < len; ++i) T(i, j) = 0.3 * nd(rng) / std::sqrt(len);
  }
  return T;
}

MatX random_dense(int r, int c, double sc, std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  MatX M(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) M(i, j) = sc * nd(rng);
  return M;
}

FactoredQp factored_qp(std::mt19937_64& rng, int k) {
  RandomQpOptions o;
  const bool big = k % 3 == 0;
  const int la = big ? rand_int(rng, 20, 64) : rand_int(rng, 1, 12);
  const int lb = k % 2 == 0 ? la : rand_int(rng, 1, 12), lc = rand_int(rng, 1, 16);
  o.n = la + lb + lc;
  o.m = big ? rand_int(rng, 20, 200) : rand_int(rng, 0, 50);
  o.pull = std::uniform_real_distribution<double>(0.5, 6.0)(rng);
  const double density = k % 4 < 2 ? 1.0 : 0.1;
  FactoredQp f{sparsified(random_qp(o, rng), density, 0.0, rng)};
  const int n = o.n, s1 = la, s2 = la + lb;
  f.s1 = s1, f.s2 = s2;
  const int rx = rand_int(rng, 1, la + 2), ry = rand_int(rng, 1, lb + 2);
  f.Ux = random_dense(lc, rx, 0.3 / std::sqrt(n), rng), f.Vx = random_dense(la, rx, 1.0, rng);
  f.Uy = random_dense(lc, ry, 0.3 / std::sqrt(n), rng), f.Vy = random_dense(lb, ry, 1.0, rng);
  MatX& Linv = f.Linv;
  Linv = MatX::Zero(n, n);
  Linv.block(0, 0, la, la) = random_lower(la, rng);
  Linv.block(s1, s1, lb, lb) = k % 2 == 0 ? MatX(Linv.block(0, 0, la, la)) : random_lower(lb, rng);
  Linv.block(s2, s2, lc, lc) = random_lower(lc, rng);
  Linv.block(s2, 0, lc, la) = f.Ux * f.Vx.transpose();
  Linv.block(s2, s1, lc, lb) = f.Uy * f.Vy.transpose();
  const MatX L = Linv.triangularView<Eigen::Lower>().solve(MatX::Identity(n, n));
  f.q.H = L * L.transpose();
  f.q.H = 0.5 * (f.q.H + f.q.H.transpose()).eval();
  f.q.H.block(s1, 0, lb, la).setZero();
  f.q.H.block(0, s1, la, lb).setZero();
  // H's (2, h) blocks: −C⁻¹ U_h (D_h V_h)ᵀ with D_h = A⁻¹A⁻ᵀ (B⁻¹B⁻ᵀ), C⁻¹ = L's (2, 2).
  const MatX Ci = L.block(s2, s2, lc, lc), Ai = L.block(0, 0, la, la);
  const MatX Bi = L.block(s1, s1, lb, lb);
  f.HUx = -Ci * f.Ux, f.HVx = Ai * Ai.transpose() * f.Vx;
  f.HUy = -Ci * f.Uy, f.HVy = Bi * Bi.transpose() * f.Vy;
  f.pattern.count = 3;
  f.pattern.start = {0, s1, s2, n};
  f.pattern.set_lower(2, 0);
  f.pattern.set_lower(2, 1);
  if (k % 2 == 0) f.pattern.set_same_diagonal(1, 0);
  return f;
}

TEST(qp_kkt, FactoredBlocksGiveTheSameSolution) {
  std::mt19937_64 rng(43);
  double worst = 0.0;
  for (int k = 0; k < 120; ++k) {
    const FactoredQp f = factored_qp(rng, k);
    const int n = f.q.n(), s2 = f.s2, lc = n - s2, la = f.s1, lb = s2 - f.s1;
    FactoredBlocks lf, hf;
    lf.count = hf.count = 2;
    lf.block[0] = FactoredBlock{2, 0, int(f.Vx.cols()), f.Ux.data(), lc, f.Vx.data(), la};
    lf.block[1] = FactoredBlock{2, 1, int(f.Vy.cols()), f.Uy.data(), lc, f.Vy.data(), lb};
    hf.block[0] = FactoredBlock{2, 0, int(f.Vx.cols()), f.HUx.data(), lc, f.HVx.data(), la};
    hf.block[1] = FactoredBlock{2, 1, int(f.Vy.cols()), f.HUy.data(), lc, f.HVy.data(), lb};
    MatX Lnan = f.Linv, Hnan = f.q.H;
    Lnan.block(s2, 0, lc, s2).setConstant(kNaN);
    Hnan.block(s2, 0, lc, s2).setConstant(kNaN);  // the lower triangle's blocks and their mirror
    Hnan.block(0, s2, s2, lc).setConstant(kNaN);
    QpProblem with{Hnan, f.q.g, f.q.A, f.q.lbA, f.q.ubA, f.q.lb, f.q.ub};
    with.blocks = &f.pattern;
    with.linv_factored = &lf;
    with.h_factored = &hf;
    QpSettings st;
    st.max_iterations = 100000;
    DenseQpSolver plain(n, std::max(1, f.q.m()), st), factored(n, std::max(1, f.q.m()), st);
    const QpResult& ra = plain.solve_with_inverse_factor(f.q.problem(), f.Linv);
    ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
    const VecX xa = ra.x.head(n);
    const std::vector<ActiveConstraint> exact(ra.active_set.begin(), ra.active_set.end());
    for (int trial = 0; trial < 2; ++trial) {  // cold, then from the exact working set
      std::vector<ActiveConstraint> guess;
      if (trial == 1) guess = exact;
      factored.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
      const QpResult& rb = factored.solve_with_inverse_factor(with, Lnan);
      ASSERT_EQ(rb.status, QpStatus::kOptimal) << k << " trial " << trial;
      EXPECT_LE(kkt_residuals(f.q.problem(), rb).max(), kKktTol) << k << " trial " << trial;
      EXPECT_LE(rel_diff(rb.x.head(n), xa), 1e-9) << k << " trial " << trial;
      EXPECT_NEAR(rb.objective, ra.objective, 1e-9 * (1.0 + std::abs(ra.objective))) << k;
      EXPECT_TRUE(std::isfinite(rb.stationarity_residual)) << k;
      worst = std::max(worst, rel_diff(rb.x.head(n), xa));
    }
  }
  std::printf("[ qp ] factored blocks: worst difference %.2e\n", worst);
}

TEST(qp_status, InvalidFactoredBlocks) {
  std::mt19937_64 rng(47);
  RandomQpOptions o;
  o.n = 6;
  o.m = 4;
  const RandomQp q = random_qp(o, rng);
  const MatX L = Eigen::LLT<MatX>(q.H).matrixL();
  const MatX Linv = L.triangularView<Eigen::Lower>().solve(MatX::Identity(o.n, o.n));
  const MatX U = MatX::Zero(3, 2), V = MatX::Zero(3, 2);
  BlockPattern b;
  b.count = 2;
  b.start = {0, 3, 6};
  b.set_lower(1, 0);
  DenseQpSolver solver(o.n, o.m);
  for (int bad = 0; bad < 8; ++bad) {
    FactoredBlocks f;
    f.count = 1;
    f.block[0] = FactoredBlock{1, 0, 2, U.data(), 3, V.data(), 3};
    QpProblem p = q.problem();
    p.blocks = &b;
    p.linv_factored = &f;
    if (bad == 0) f.block[0].I = 0;                              // not below the diagonal
    if (bad == 1) f.block[0].rank = 0;                           // no rank
    if (bad == 2) f.block[0].ldv = 2;                            // leading dimension too small
    if (bad == 3) f.block[0].U = nullptr;                        // no U
    if (bad == 4) f.count = 2, f.block[1] = f.block[0];          // named twice
    if (bad == 5) p.blocks = nullptr;                            // no pattern
    if (bad == 6) f.count = FactoredBlocks::kMax + 1;            // too many
    if (bad == 7) p.linv_factored = nullptr, p.h_factored = &f;  // H factored, solver factors H
    const QpStatus s =
        bad == 7 ? solver.solve(p).status : solver.solve_with_inverse_factor(p, Linv).status;
    EXPECT_EQ(s, QpStatus::kInvalidInput) << bad;
  }
  BlockPattern unmarked = b;
  unmarked.nonzero.fill(false);
  FactoredBlocks f;
  f.count = 1;
  f.block[0] = FactoredBlock{1, 0, 2, U.data(), 3, V.data(), 3};
  QpProblem p = q.problem();
  p.blocks = &unmarked;  // the block is not marked non-zero
  p.linv_factored = &f;
  EXPECT_EQ(solver.solve_with_inverse_factor(p, Linv).status, QpStatus::kInvalidInput);
}

TEST(qp_kkt, FixedVariablesAndEqualityRowsMixed) {
  // lb = ub on variables and lbA = ubA on rows describing the same constraint (dependent
  // equalities, consistent): the duplicate must be skipped, not reported infeasible.
  const int n = 4;
  MatX H = MatX::Identity(n, n);
  VecX g = VecX::Constant(n, -1.0);
  MatX A(2, n);
  A << 1, 0, 0, 0,  // x0 = 0.5 again, as a row
      1, 1, 0, 0;
  VecX lbA(2), ubA(2);
  lbA << 0.5, 1.0;
  ubA << 0.5, 1.0;
  VecX lb = VecX::Constant(n, -kInf), ub = VecX::Constant(n, kInf);
  lb[0] = ub[0] = 0.5;
  DenseQpSolver s(n, 2);
  const QpResult& r = s.solve({H, g, A, lbA, ubA, lb, ub});
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-12);
  EXPECT_NEAR(r.x[1], 0.5, 1e-12);
  EXPECT_NEAR(r.x[2], 1.0, 1e-12);
  EXPECT_LE(kkt_residuals({H, g, A, lbA, ubA, lb, ub}, r).max(), 1e-12);
}

TEST(qp_kkt, KnownSmallProblem) {
  // min ½‖x‖² − x0 − x1 s.t. x0 + x1 ≤ 1 → x = (½, ½), y_row = ½ (upper side).
  MatX H = MatX::Identity(2, 2);
  VecX g(2);
  g << -1, -1;
  MatX A(1, 2);
  A << 1, 1;
  VecX lbA(1), ubA(1);
  lbA << -kInf;
  ubA << 1.0;
  VecX lb = VecX::Constant(2, -kInf), ub = VecX::Constant(2, kInf);
  DenseQpSolver s(2, 1);
  const QpResult& r = s.solve({H, g, A, lbA, ubA, lb, ub});
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-14);
  EXPECT_NEAR(r.x[1], 0.5, 1e-14);
  EXPECT_NEAR(r.y_rows[0], 0.5, 1e-14);
  EXPECT_NEAR(r.objective, -0.75, 1e-14);
  ASSERT_EQ(r.active_count, 1);
  EXPECT_EQ(r.active_set[0].index, 2);
  EXPECT_TRUE(r.active_set[0].upper);
}

// ---- infeasibility ----

TEST(qp_status, ContradictoryRows) {
  MatX H = MatX::Identity(3, 3);
  VecX g = VecX::Zero(3);
  MatX A(2, 3);
  A << 1, 1, 0, 1, 1, 0;
  VecX lbA(2), ubA(2);
  lbA << 1.0, -kInf;
  ubA << kInf, 0.0;
  VecX lb = VecX::Constant(3, -kInf), ub = VecX::Constant(3, kInf);
  DenseQpSolver s(3, 2);
  EXPECT_EQ(s.solve({H, g, A, lbA, ubA, lb, ub}).status, QpStatus::kInfeasible);
}

TEST(qp_status, ContradictoryEqualities) {
  MatX H = MatX::Identity(3, 3);
  VecX g = VecX::Zero(3);
  MatX A(2, 3);
  A << 1, 2, 3, 2, 4, 6;
  VecX lbA(2), ubA(2);
  lbA << 1.0, 3.0;
  ubA = lbA;
  VecX lb = VecX::Constant(3, -kInf), ub = VecX::Constant(3, kInf);
  DenseQpSolver s(3, 2);
  EXPECT_EQ(s.solve({H, g, A, lbA, ubA, lb, ub}).status, QpStatus::kInfeasible);
}

TEST(qp_status, BoundsAgainstRow) {
  // x ≥ 1 componentwise and Σx ≤ n − 1.
  const int n = 5;
  MatX H = MatX::Identity(n, n);
  VecX g = VecX::Zero(n);
  MatX A = MatX::Ones(1, n);
  VecX lbA(1), ubA(1);
  lbA << -kInf;
  ubA << n - 1.0;
  VecX lb = VecX::Ones(n), ub = VecX::Constant(n, kInf);
  DenseQpSolver s(n, 1);
  EXPECT_EQ(s.solve({H, g, A, lbA, ubA, lb, ub}).status, QpStatus::kInfeasible);
}

TEST(qp_status, RandomInfeasible) {
  // Random feasible problems plus one row that cuts the feasible set of two others away:
  // a_1ᵀx ≥ 1, a_2ᵀx ≥ 1 and (a_1 + a_2)ᵀx ≤ 1.
  std::mt19937_64 rng(11);
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o;
    o.n = rand_int(rng, 2, 20);
    o.m = rand_int(rng, 2, 30);
    RandomQp q = random_qp(o, rng);
    const int m = q.m() + 3;
    q.A.conservativeResize(m, Eigen::NoChange);
    q.lbA.conservativeResize(m);
    q.ubA.conservativeResize(m);
    VecX a1 = VecX::Random(q.n()), a2 = VecX::Random(q.n());
    q.A.row(m - 3) = a1.transpose();
    q.A.row(m - 2) = a2.transpose();
    q.A.row(m - 1) = (a1 + a2).transpose();
    q.lbA.tail(3) << 1.0, 1.0, -kInf;
    q.ubA.tail(3) << kInf, kInf, 1.0;
    DenseQpSolver s(q.n(), m);
    EXPECT_EQ(s.solve(q.problem()).status, QpStatus::kInfeasible) << k;
  }
}

TEST(qp_status, ZeroRowViolated) {
  MatX H = MatX::Identity(2, 2);
  VecX g = VecX::Zero(2);
  MatX A = MatX::Zero(1, 2);
  VecX lbA(1), ubA(1);
  lbA << 1.0;
  ubA << 2.0;
  VecX lb = VecX::Constant(2, -kInf), ub = VecX::Constant(2, kInf);
  DenseQpSolver s(2, 1);
  EXPECT_EQ(s.solve({H, g, A, lbA, ubA, lb, ub}).status, QpStatus::kInfeasible);
  lbA[0] = -1.0;  // satisfied by every x
  EXPECT_EQ(s.solve({H, g, A, lbA, ubA, lb, ub}).status, QpStatus::kOptimal);
}

// ---- invalid input ----

struct SmallProblem {
  MatX H = MatX::Identity(3, 3);
  VecX g = VecX::Ones(3);
  MatX A = MatX::Ones(2, 3);
  VecX lbA = VecX::Constant(2, -1.0);
  VecX ubA = VecX::Constant(2, 1.0);
  VecX lb = VecX::Constant(3, -2.0);
  VecX ub = VecX::Constant(3, 2.0);
  QpProblem problem() const { return {H, g, A, lbA, ubA, lb, ub}; }
};

// One invalid-input case: a name and how it spoils a valid SmallProblem.
struct InvalidCase {
  const char* what;
  void (*spoil)(SmallProblem&);
};

void expect_all_invalid(std::initializer_list<InvalidCase> cases) {
  DenseQpSolver s(3, 2);
  EXPECT_EQ(s.solve(SmallProblem{}.problem()).status, QpStatus::kOptimal);
  for (const InvalidCase& c : cases) {
    SmallProblem p;
    c.spoil(p);
    const QpResult& r = s.solve(p.problem());
    EXPECT_EQ(r.status, QpStatus::kInvalidInput) << c.what;
    EXPECT_NE(r.status, QpStatus::kOptimal) << c.what;
  }
}

TEST(qp_status, InvalidInputValues) {
  expect_all_invalid({
      {"NaN in H", [](SmallProblem& p) { p.H(1, 2) = kNaN; }},
      {"inf in H", [](SmallProblem& p) { p.H(0, 0) = kInf; }},
      {"NaN in g", [](SmallProblem& p) { p.g[1] = kNaN; }},
      {"inf in g", [](SmallProblem& p) { p.g[1] = -kInf; }},
      {"NaN in A", [](SmallProblem& p) { p.A(1, 1) = kNaN; }},
      {"inf in A", [](SmallProblem& p) { p.A(0, 1) = kInf; }},
      {"NaN lb", [](SmallProblem& p) { p.lb[0] = kNaN; }},
      {"NaN ubA", [](SmallProblem& p) { p.ubA[1] = kNaN; }},
      {"lb > ub", [](SmallProblem& p) { p.lb[2] = 3.0; }},
      {"lbA > ubA", [](SmallProblem& p) { p.lbA[0] = 1.5; }},
      {"lb = +inf", [](SmallProblem& p) { p.lb[0] = p.ub[0] = kInf; }},
      {"H indefinite", [](SmallProblem& p) { p.H(2, 2) = -1.0; }},
      {"H singular", [](SmallProblem& p) { p.H(2, 2) = 0.0; }},
  });
}

TEST(qp_status, InvalidInputSizes) {
  expect_all_invalid({
      {"lb wrong size", [](SmallProblem& p) { p.lb = VecX::Zero(2); }},
      {"A wrong cols", [](SmallProblem& p) { p.A = MatX::Ones(2, 2); }},
      {"H wrong size", [](SmallProblem& p) { p.H = MatX::Identity(2, 2); }},
      {"m > max_rows",
       [](SmallProblem& p) {
         p.A = MatX::Ones(3, 3);
         p.lbA = VecX::Zero(3);
         p.ubA = VecX::Zero(3);
       }},
      {"n > max_variables",
       [](SmallProblem& p) {
         p.H = MatX::Identity(4, 4);
         p.g = p.lb = p.ub = VecX::Zero(4);
         p.A = MatX::Zero(2, 4);
       }},
      {"n = 0",
       [](SmallProblem& p) {
         p.g = p.lb = p.ub = VecX(0);
         p.H = MatX(0, 0);
         p.A = MatX(2, 0);
       }},
  });
}

TEST(qp_status, InvalidInverseFactor) {
  DenseQpSolver s(3, 2);
  SmallProblem p;
  MatX Linv = MatX::Identity(3, 3);
  Linv(1, 1) = 0.0;
  EXPECT_EQ(s.solve_with_inverse_factor(p.problem(), Linv).status, QpStatus::kInvalidInput);
  Linv(1, 1) = kNaN;
  EXPECT_EQ(s.solve_with_inverse_factor(p.problem(), Linv).status, QpStatus::kInvalidInput);
  MatX L2 = MatX::Identity(2, 2);
  EXPECT_EQ(s.solve_with_inverse_factor(p.problem(), L2).status, QpStatus::kInvalidInput);
}

TEST(qp_status, MaxIterationsAndTimeLimit) {
  std::mt19937_64 rng(12);
  RandomQpOptions o;
  o.n = 30;
  o.m = 60;
  o.width = 0.1;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver s(o.n, o.m);
  const QpResult& ref = s.solve(q.problem());
  ASSERT_EQ(ref.status, QpStatus::kOptimal);
  ASSERT_GT(ref.iterations, 3);
  QpSettings st;
  st.max_iterations = 2;
  s.set_settings(st);
  const QpResult& r = s.solve(q.problem());
  EXPECT_EQ(r.status, QpStatus::kMaxIterations);
  EXPECT_LE(r.iterations, 2);
  EXPECT_TRUE(r.x.head(o.n).allFinite());
  st.max_iterations = 500;
  st.time_limit = 1e-12;
  s.set_settings(st);
  EXPECT_EQ(s.solve(q.problem()).status, QpStatus::kTimeLimit);
  st.time_limit = 10.0;
  s.set_settings(st);
  EXPECT_EQ(s.solve(q.problem()).status, QpStatus::kOptimal);
}

// QpProblem::objective_limit: every GI iterate's objective is a lower bound of the optimum, so a
// solve stops with kObjectiveLimit exactly when the optimum is above the limit (beyond the 1e-9
// relative margin), and with a limit above the optimum it is the same solve as without one.
TEST(qp_status, ObjectiveLimit) {
  std::mt19937_64 rng(515);
  int limited = 0, cold_limited = 0;
  for (int k = 0; k < 200; ++k) {
    RandomQpOptions o;
    o.n = 2 + static_cast<int>(rng() % 60);
    o.m = static_cast<int>(rng() % 80);
    o.cond = k % 2 ? 1e2 : 1e5;
    const RandomQp q = random_qp(o, rng);
    DenseQpSolver s(o.n, std::max(1, o.m));
    const QpResult& free = s.solve(q.problem());
    ASSERT_EQ(free.status, QpStatus::kOptimal) << k;
    const VecX x = free.x.head(o.n);
    const double f = free.objective, it = free.iterations;
    std::vector<ActiveConstraint> exact(free.active_set.begin(), free.active_set.end());
    const double scale = 1.0 + std::abs(f);
    for (int warm = 0; warm < 2; ++warm) {
      s.set_working_set_guess(exact.data(), warm ? static_cast<int>(exact.size()) : 0);
      QpProblem above = q.problem();
      above.objective_limit = f + 1e-6 * scale;
      const QpResult& ra = s.solve(above);
      ASSERT_EQ(ra.status, QpStatus::kOptimal) << k << " warm " << warm;
      EXPECT_LE((ra.x.head(o.n) - x).lpNorm<Eigen::Infinity>(),
                1e-8 * (1 + x.lpNorm<Eigen::Infinity>()));
      if (!warm) EXPECT_EQ(ra.iterations, it) << k;  // the same path
      QpProblem below = q.problem();
      below.objective_limit = f - 1e-6 * scale;
      const QpResult& rb = s.solve(below);
      EXPECT_EQ(rb.status, QpStatus::kObjectiveLimit) << k << " warm " << warm;
      EXPECT_LE(rb.iterations, it + (warm ? static_cast<int>(exact.size()) : 0));
      EXPECT_TRUE(rb.x.head(o.n).allFinite());
      // Halfway down from the optimum to the unconstrained minimum: stops no later than the
      // optimum, and its iterate's objective is still a lower bound of the optimum.
      const double f0 = -0.5 * q.g.dot(q.H.llt().solve(q.g));
      QpProblem mid = q.problem();
      mid.objective_limit = 0.5 * (f0 + f);
      const QpResult& rm = s.solve(mid);
      if (f - f0 > 1e-6 * scale) {
        EXPECT_EQ(rm.status, QpStatus::kObjectiveLimit) << k;
        const double fm = 0.5 * rm.x.head(o.n).dot(q.H * rm.x.head(o.n)) + q.g.dot(rm.x.head(o.n));
        EXPECT_LE(fm, f + 1e-9 * scale) << k;
        if (rm.iterations < it && !warm) ++cold_limited;
      }
      limited += rb.status == QpStatus::kObjectiveLimit;
    }
  }
  std::printf(
      "[ qp ] objective limit: %d of 400 solves stopped below the optimum, %d cold ones "
      "before its iteration count\n",
      limited, cold_limited);
  EXPECT_GT(cold_limited, 20);  // the bound does stop solves early
}

TEST(qp_status, ToString) {
  EXPECT_EQ(to_string(QpStatus::kOptimal), "optimal");
  EXPECT_EQ(to_string(QpStatus::kInfeasible), "infeasible");
  EXPECT_EQ(to_string(QpStatus::kMaxIterations), "max_iterations");
  EXPECT_EQ(to_string(QpStatus::kTimeLimit), "time_limit");
  EXPECT_EQ(to_string(QpStatus::kNumericalFailure), "numerical_failure");
  EXPECT_EQ(to_string(QpStatus::kInvalidInput), "invalid_input");
  EXPECT_EQ(to_string(QpStatus::kObjectiveLimit), "objective_limit");
}

TEST(qp_config, BadSizesAndSettingsThrow) {
  auto expect_throw_naming = [](auto&& f, const std::string& field) {
    try {
      f();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const cpwalk::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_throw_naming([] { DenseQpSolver s(0, 3); }, "max_variables");
  expect_throw_naming([] { DenseQpSolver s(3, -1); }, "max_rows");
  QpSettings bad;
  bad.max_iterations = -1;
  expect_throw_naming([&] { DenseQpSolver s(3, 3, bad); }, "max_iterations");
  bad.max_iterations = kMaxIterationCap + 1;
  expect_throw_naming([&] { DenseQpSolver s(3, 3, bad); }, "max_iterations");
  bad = {};
  bad.time_limit = -1.0;
  expect_throw_naming([&] { DenseQpSolver s(3, 3, bad); }, "time_limit");
  bad = {};
  bad.feasibility_tolerance = kNaN;
  DenseQpSolver ok(3, 3);
  expect_throw_naming([&] { ok.set_settings(bad); }, "feasibility_tolerance");
  bad = {};
  bad.dependency_tolerance = -1.0;
  expect_throw_naming([&] { ok.set_settings(bad); }, "dependency_tolerance");
  EXPECT_NO_THROW(DenseQpSolver(3, 0));
}

// ---- iteration cap: 0 (the default) = automatic, kAutoIterationsPerConstraint · (n + m) ----

// qp::validate_settings is the one check of QpSettings:
// messages without prefix, 0 accepted as "automatic".
TEST(qp_config, ValidateSettingsMessagesAndAutomaticCap) {
  auto message = [](const QpSettings& s) {
    try {
      validate_settings(s);
    } catch (const cpwalk::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(QpSettings{}), "");
  QpSettings s;
  s.max_iterations = 0;
  EXPECT_EQ(message(s), "");
  EXPECT_NO_THROW(DenseQpSolver(3, 3, s));
  s.max_iterations = kMaxIterationCap;
  EXPECT_EQ(message(s), "");
  s.max_iterations = -1;
  EXPECT_EQ(message(s),
            "max_iterations = -1: expected an integer >= 0 and <= 100000000 (0: automatic)");
  s = {};
  s.time_limit = -1.0;
  EXPECT_EQ(message(s), "time_limit = -1: expected a finite number >= 0");
  s = {};
  s.feasibility_tolerance = 0.0;
  EXPECT_EQ(message(s), "feasibility_tolerance = 0: expected a number in (0, 1]");
  s = {};
  s.dependency_tolerance = 0.02;
  EXPECT_EQ(message(s).rfind("dependency_tolerance = 0.02: expected", 0), 0u) << message(s);

  EXPECT_EQ(QpSettings{}.max_iterations, 0);
  EXPECT_EQ(iteration_cap(QpSettings{}, 120, 140), kAutoIterationsPerConstraint * 260);
  EXPECT_EQ(iteration_cap(QpSettings{}, 1, 0), kAutoIterationsPerConstraint);
  s = {};
  s.max_iterations = 77;
  EXPECT_EQ(iteration_cap(s, 120, 140), 77);
}

// Random well-conditioned QPs (cond(H) = 100) of 120 variables, all with two-sided bounds, and 140
// rows, whose boxes are tight and whose unconstrained minimum is far away: GI needs 500-800
// active-set changes (more than the old default cap of 500, fewer than 6 (n + m) in
// docs/qp.md's measurement).
RandomQp large_tight_qp(uint64_t seed) {
  std::mt19937_64 rng(seed);
  RandomQpOptions o;
  o.n = 120;
  o.m = 140;
  o.cond = 1e2;
  o.width = 0.05;
  o.pull = 3.0;
  o.frac_bounded_vars = 1.0;
  o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
  return random_qp(o, rng);
}

TEST(qp_iteration_cap, DefaultSettingsSolveLargeProblemsToOptimality) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const RandomQp q = large_tight_qp(seed);
    DenseQpSolver s(q.n(), q.m());  // default settings: automatic cap, 20 · 260 = 5200
    const QpResult& r = s.solve(q.problem());
    ASSERT_EQ(r.status, QpStatus::kOptimal) << "seed " << seed << ": " << r.iterations;
    EXPECT_GT(r.iterations, 500) << "seed " << seed << ": not a problem beyond the old cap";
    // Independent KKT check (tests/oracle/qp_random.hpp): strictly convex, so the KKT point is
    // the unique minimiser.
    const Kkt e = kkt_residuals(q.problem(), r);
    EXPECT_LE(e.max(), kKktTol) << "seed " << seed << ": stat " << e.stationarity << " primal "
                                << e.primal << " dual " << e.dual << " compl " << e.complementarity;
    const VecX x = r.x.head(q.n());
    const double obj = r.objective;
    const int needed = r.iterations;
    std::printf("[ qp ] seed %d: n + m = %d, %d iterations (%.2f (n + m))\n",
                static_cast<int>(seed), q.n() + q.m(), needed,
                static_cast<double>(needed) / (q.n() + q.m()));

    // Explicit caps still stop: the controller's 500, and one below what the solve needs.
    QpSettings st;
    st.max_iterations = 500;
    s.set_settings(st);
    const QpResult& r500 = s.solve(q.problem());
    EXPECT_EQ(r500.status, QpStatus::kMaxIterations) << "seed " << seed;
    EXPECT_TRUE(r500.x.head(q.n()).allFinite());
    st.max_iterations = needed - 1;
    s.set_settings(st);
    EXPECT_EQ(s.solve(q.problem()).status, QpStatus::kMaxIterations) << "seed " << seed;
    // ... and a cap of exactly what it needs gives the same solution, bit for bit.
    st.max_iterations = needed;
    s.set_settings(st);
    const QpResult& exact = s.solve(q.problem());
    ASSERT_EQ(exact.status, QpStatus::kOptimal) << "seed " << seed;
    EXPECT_EQ(exact.iterations, needed);
    EXPECT_EQ(exact.objective, obj);
    EXPECT_TRUE(exact.x.head(q.n()) == x);
  }
}

// ---- warm start ----

TEST(qp_warm_start, AnyGuessGivesTheColdSolution) {
  std::mt19937_64 rng(13);
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 30);
    o.m = rand_int(rng, 0, 50);
    o.width = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    if (k % 3 == 0) {
      o.frac_duplicate_rows = o.frac_parallel_rows = o.frac_combination_rows = 0.1;
    }
    const RandomQp q = random_qp(o, rng);
    DenseQpSolver cold(o.n, std::max(1, o.m)), warm(o.n, std::max(1, o.m));
    const QpResult& rc = cold.solve(q.problem());
    ASSERT_EQ(rc.status, QpStatus::kOptimal) << k;
    const VecX xc = rc.x.head(o.n);
    const std::vector<ActiveConstraint> exact(rc.active_set.begin(), rc.active_set.end());
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<ActiveConstraint> guess;
      if (trial == 0) {
        guess = exact;  // the optimal working set
      } else if (trial == 1) {
        guess = exact;  // optimal set with sides flipped
        for (auto& c : guess) c.upper = !c.upper;
      } else {
        const int len = rand_int(rng, 0, 2 * (o.n + o.m));
        for (int i = 0; i < len; ++i)  // nonsense: out of range, duplicates, both sides
          guess.push_back({rand_int(rng, -3, o.n + o.m + 3), rand_int(rng, 0, 1) == 1});
      }
      warm.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
      const QpResult& rw = warm.solve(q.problem());
      ASSERT_EQ(rw.status, QpStatus::kOptimal) << k << " trial " << trial;
      const double d = rel_diff(rw.x.head(o.n), xc);
      EXPECT_LE(d, 1e-8) << k << " trial " << trial;
      EXPECT_LE(kkt_residuals(q.problem(), rw).max(), kKktTol) << k << " trial " << trial;
      worst = std::max(worst, d);
      if (trial == 0) {
        EXPECT_LE(rw.iterations, rc.iterations) << k;
      }
    }
  }
  std::printf("[ qp ] warm vs cold: worst relative difference in x %.2e\n", worst);
}

TEST(qp_warm_start, ExactGuessIsCheapOnControllerSize) {
  std::mt19937_64 rng(14);
  RandomQpOptions o;
  o.n = 136;
  o.m = 256;
  o.cond = 1e4;
  o.frac_eq_rows = o.frac_lower_rows = o.frac_upper_rows = o.frac_free_rows = 0.0;
  o.frac_bounded_vars = 0.05;
  o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
  o.width = 5.0;
  o.pull = 1.0;
  const RandomQp q = random_qp(o, rng);
  DenseQpSolver s(o.n, o.m);
  const QpResult& rc = s.solve(q.problem());
  ASSERT_EQ(rc.status, QpStatus::kOptimal);
  const VecX xc = rc.x.head(o.n);
  const int cold_it = rc.iterations;
  const std::vector<ActiveConstraint> exact(rc.active_set.begin(), rc.active_set.end());
  s.set_working_set_guess(exact.data(), static_cast<int>(exact.size()));
  const QpResult& rw = s.solve(q.problem());
  ASSERT_EQ(rw.status, QpStatus::kOptimal);
  EXPECT_LE(rel_diff(rw.x.head(o.n), xc), 1e-9);
  EXPECT_EQ(rw.iterations, static_cast<int>(exact.size()));  // forced adds only, no drops
  EXPECT_LE(rw.iterations, cold_it);
  // warm_start = false ignores the guess.
  QpSettings st;
  st.warm_start = false;
  s.set_settings(st);
  EXPECT_EQ(s.solve(q.problem()).iterations, cold_it);
}

// ---- inverse factor ----

TEST(qp_inverse_factor, SameAsSolve) {
  std::mt19937_64 rng(15);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 40);
    o.m = rand_int(rng, 0, 60);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0, 6)(rng));
    const RandomQp q = random_qp(o, rng);
    const MatX L = Eigen::LLT<MatX>(q.H).matrixL();
    const MatX Linv = L.triangularView<Eigen::Lower>().solve(MatX::Identity(o.n, o.n));
    DenseQpSolver a(o.n, std::max(1, o.m)), b(o.n, std::max(1, o.m));
    const QpResult& ra = a.solve(q.problem());
    const QpResult& rb = b.solve_with_inverse_factor(q.problem(), Linv);
    ASSERT_EQ(ra.status, QpStatus::kOptimal);
    ASSERT_EQ(rb.status, QpStatus::kOptimal);
    const double d = rel_diff(rb.x.head(o.n), ra.x.head(o.n));
    EXPECT_LE(d, 1e-8) << k;
    EXPECT_LE(kkt_residuals(q.problem(), rb).max(), kKktTol) << k;
    EXPECT_NEAR(ra.objective, rb.objective, 1e-8 * (1 + std::abs(ra.objective))) << k;
    worst = std::max(worst, d);
    // Without H: same x, objective from the multipliers, no stationarity report.
    QpProblem no_h{MatX(0, 0), q.g, q.A, q.lbA, q.ubA, q.lb, q.ub};
    const QpResult& rc = b.solve_with_inverse_factor(no_h, Linv);
    ASSERT_EQ(rc.status, QpStatus::kOptimal);
    EXPECT_LE(rel_diff(rc.x.head(o.n), ra.x.head(o.n)), 1e-8) << k;
    EXPECT_NEAR(rc.objective, ra.objective, 1e-7 * (1 + std::abs(ra.objective))) << k;
    EXPECT_TRUE(std::isnan(rc.stationarity_residual));
  }
  std::printf("[ qp ] inverse factor vs H: worst relative difference in x %.2e\n", worst);
}

// Entries uniform in [−1, 1], from the test's generator (deterministic).
MatX random_matrix(std::mt19937_64& rng, int rows, int cols) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatX M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = u(rng);
  return M;
}

// QpProblem::linv_g and unconstrained_x (the caller's L⁻¹g and −H⁻¹g, computed here from a basis
// as a caller would: g = G v, L⁻¹g = (L⁻¹G) v, −H⁻¹g = (−L⁻ᵀL⁻¹G) v) against the plain
// inverse-factor solve on 300 random problems: with and without H, some with equalities (forced
// adds), cold and from the exact working set; the same solution within 1e-9.
TEST(qp_inverse_factor, CallersUnconstrainedStartGivesTheSameSolution) {
  std::mt19937_64 rng(1515);
  double worst = 0.0;
  const MatX empty(0, 0);
  for (int k = 0; k < 300; ++k) {
    RandomQpOptions o;
    o.n = k % 4 == 0 ? rand_int(rng, 40, 136) : rand_int(rng, 1, 40);
    o.m = k % 5 == 0 ? 0 : rand_int(rng, 0, 60);
    o.frac_fixed_vars = k % 3 == 0 ? 0.1 : 0.0;
    o.pull = std::uniform_real_distribution<double>(0.0, 4.0)(rng);
    RandomQp q = random_qp(o, rng);
    const int n = o.n, dim = rand_int(rng, 1, 4);
    const MatX G = random_matrix(rng, n, dim),
               Linv = Eigen::LLT<MatX>(q.H).matrixL().solve(MatX::Identity(n, n));
    const MatX LG = Linv.triangularView<Eigen::Lower>() * G;
    const MatX XG = -(Linv.transpose().triangularView<Eigen::Upper>() * LG);
    const VecX v = random_matrix(rng, dim, 1);
    q.g = G * v;
    const VecX lg = LG * v, xu = XG * v;
    DenseQpSolver plain(n, std::max(1, o.m)), given(n, std::max(1, o.m));
    const QpResult& ra = plain.solve_with_inverse_factor(q.problem(), Linv);
    ASSERT_EQ(ra.status, QpStatus::kOptimal) << k;
    const VecX xa = ra.x.head(n);
    const std::vector<ActiveConstraint> exact(ra.active_set.begin(), ra.active_set.end());
    for (int variant = 0; variant < 6; ++variant) {  // H or not × ĝ / ĝ and x / both, guessed
      QpProblem p{variant % 2 == 1 ? cpwalk::CRefMatX(empty) : cpwalk::CRefMatX(q.H),
                  q.g,
                  q.A,
                  q.lbA,
                  q.ubA,
                  q.lb,
                  q.ub};
      p.linv_g = lg.data();
      if (variant >= 2) p.unconstrained_x = xu.data();
      std::vector<ActiveConstraint> guess;
      if (variant >= 4) guess = exact;
      given.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
      const QpResult& rb = given.solve_with_inverse_factor(p, Linv);
      ASSERT_EQ(rb.status, QpStatus::kOptimal) << k << " variant " << variant;
      const double d = rel_diff(rb.x.head(n), xa);
      EXPECT_LE(d, 1e-9) << k << " variant " << variant;
      EXPECT_LE(kkt_residuals(q.problem(), rb).max(), kKktTol) << k << " variant " << variant;
      EXPECT_NEAR(rb.objective, ra.objective, 1e-8 * (1 + std::abs(ra.objective))) << k;
      worst = std::max(worst, d);
    }
  }
  std::printf("[ qp ] caller's unconstrained start: worst relative difference in x %.2e\n", worst);
}

TEST(qp_status, CallersUnconstrainedStartMisused) {
  // linv_g without an inverse factor, x without linv_g, a non-finite ĝ or x: invalid input.
  std::mt19937_64 rng(7);
  RandomQpOptions o;
  o.n = 6;
  o.m = 4;
  const RandomQp q = random_qp(o, rng);
  const MatX Linv = Eigen::LLT<MatX>(q.H).matrixL().solve(MatX::Identity(6, 6));
  VecX lg = Linv * q.g, xu = -(Linv.transpose() * lg), bad = lg;
  bad(2) = kNaN;
  DenseQpSolver s(6, 4);
  QpProblem p = q.problem();
  p.linv_g = lg.data();
  EXPECT_EQ(s.solve(p).status, QpStatus::kInvalidInput);  // H factored by the solver
  p.linv_g = nullptr;
  p.unconstrained_x = xu.data();
  EXPECT_EQ(s.solve_with_inverse_factor(p, Linv).status, QpStatus::kInvalidInput);
  p.linv_g = bad.data();
  EXPECT_EQ(s.solve_with_inverse_factor(p, Linv).status, QpStatus::kInvalidInput);
  p.linv_g = lg.data();
  p.unconstrained_x = bad.data();
  EXPECT_EQ(s.solve_with_inverse_factor(p, Linv).status, QpStatus::kInvalidInput);
  EXPECT_TRUE(s.result().x.head(6).array().isNaN().all());
  p.unconstrained_x = xu.data();
  EXPECT_EQ(s.solve_with_inverse_factor(p, Linv).status, QpStatus::kOptimal);
}

TEST(qp_inverse_factor, VariableSizesInOneSolver) {
  // One solver, problem sizes changing from call to call below the maxima.
  std::mt19937_64 rng(16);
  DenseQpSolver s(50, 80);
  for (int k = 0; k < 200; ++k) {
    RandomQpOptions o;
    o.n = rand_int(rng, 1, 50);
    o.m = rand_int(rng, 0, 80);
    const RandomQp q = random_qp(o, rng);
    const QpResult& r = s.solve(q.problem());
    ASSERT_EQ(r.status, QpStatus::kOptimal) << k;
    EXPECT_LE(kkt_residuals(q.problem(), r).max(), kKktTol) << k;
    // The previous solution's working set is a guess for a different problem: still correct.
    s.set_working_set_guess(r.active_set.data(), r.active_count);
  }
}

}  // namespace
