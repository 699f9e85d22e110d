// Oracle test: cpwalk::qp::DenseQpSolver against ALGLIB minqp (dense IPM) on random problems.
// ALGLIB is GPL: this executable links it, the library never does.

#include <gtest/gtest.h>

#include <random>

#include "alglib_qp.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "qp_random.hpp"

namespace {

using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
namespace qpt = cpwalk::qp::testing;

double objective(const QpProblem& p, const VecX& x) { return 0.5 * x.dot(p.H * x) + p.g.dot(x); }

double max_violation(const QpProblem& p, const VecX& x) {
  double v = 0.0;
  for (int i = 0; i < x.size(); ++i) v = std::max({v, p.lb[i] - x[i], x[i] - p.ub[i]});
  if (p.A.rows() > 0) {
    const VecX ax = p.A * x;
    for (int i = 0; i < ax.size(); ++i) v = std::max({v, p.lbA[i] - ax[i], ax[i] - p.ubA[i]});
  }
  return v;
}

TEST(AlglibOracle, SameSolutionOnRandomProblems) {
  std::mt19937_64 rng(41);
  std::uniform_int_distribution<int> N(1, 30), M(0, 40);
  std::uniform_real_distribution<double> C(0.0, 4.0);
  double worst_x = 0.0, worst_f = 0.0;
  int compared = 0;
  for (int k = 0; k < 300; ++k) {
    qpt::RandomQpOptions o;
    o.n = N(rng);
    o.m = M(rng);
    o.cond = std::pow(10.0, C(rng));
    const qpt::RandomQp q = qpt::random_qp(o, rng);
    const QpProblem p = q.problem();
    DenseQpSolver solver(o.n, std::max(1, o.m));
    const QpResult& r = solver.solve(p);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << k;
    const VecX x = r.x.head(o.n);

    qpt::AlglibQp ref;
    ref.setup(p, qpt::AlglibAlgo::kDenseIpm, 1e-11);
    const int term = ref.optimize();
    ASSERT_GT(term, 0) << "ALGLIB failed on problem " << k << " (termination " << term << ")";
    const VecX xa = ref.solution();
    // ALGLIB's IPM stops at ~1e-9..1e-7 relative accuracy; the unique minimiser of a strictly
    // convex QP is well determined when H is moderately conditioned.
    const double dx = qpt::rel_diff(xa, x);
    EXPECT_LE(dx, 1e-5 * std::max(1.0, o.cond / 1e3)) << "problem " << k << " cond " << o.cond;
    // Our x is optimal: ALGLIB cannot do better by more than its own infeasibility allows.
    const double fo = objective(p, x), fa = objective(p, xa);
    const double scale = 1.0 + std::abs(fo);
    if (max_violation(p, xa) < 1e-9) {
      EXPECT_LE(fo, fa + 1e-9 * scale) << k;
    }
    worst_x = std::max(worst_x, dx);
    worst_f = std::max(worst_f, std::abs(fo - fa) / scale);
    ++compared;
  }
  std::printf(
      "[ qp oracle ] ALGLIB dense IPM: %d problems, worst ‖Δx‖∞/(1+‖x‖∞) %.2e, "
      "worst |Δf|/(1+|f|) %.2e\n",
      compared, worst_x, worst_f);
}

TEST(AlglibOracle, InfeasibleProblemsAgree) {
  std::mt19937_64 rng(42);
  for (int k = 0; k < 50; ++k) {
    qpt::RandomQpOptions o;
    o.n = 2 + static_cast<int>(rng() % 15);
    o.m = 2 + static_cast<int>(rng() % 20);
    qpt::RandomQp q = qpt::random_qp(o, rng);
    const int m = q.m() + 3;
    q.A.conservativeResize(m, Eigen::NoChange);
    q.lbA.conservativeResize(m);
    q.ubA.conservativeResize(m);
    const VecX a1 = VecX::Random(q.n()), a2 = VecX::Random(q.n());
    q.A.row(m - 3) = a1.transpose();
    q.A.row(m - 2) = a2.transpose();
    q.A.row(m - 1) = (a1 + a2).transpose();
    q.lbA.tail(3) << 1.0, 1.0, -cpwalk::kInf;
    q.ubA.tail(3) << cpwalk::kInf, cpwalk::kInf, 1.0;
    DenseQpSolver s(q.n(), m);
    EXPECT_EQ(s.solve(q.problem()).status, QpStatus::kInfeasible) << k;
    qpt::AlglibQp ref;
    ref.setup(q.problem(), qpt::AlglibAlgo::kDenseIpm, 1e-10);
    const int term = ref.optimize();
    // ALGLIB either reports infeasibility or returns a point that violates the constraints.
    EXPECT_TRUE(term <= 0 || max_violation(q.problem(), ref.solution()) > 1e-6)
        << k << " termination " << term;
  }
}

}  // namespace
