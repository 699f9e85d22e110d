// Times cpwalk::qp::DenseQpSolver against ALGLIB minqp (dense IPM and BLEIC) on random QPs of the
// controller's size: n = 136 variables, m = 256 two-sided rows, a few bounds, ~10–30 active rows.
// Prints medians side by side and the ratio. A program, not a test: it asserts nothing.
//
//   bench_qp_alglib [problems=50] [repeats=20] [pull=0.08] [bleic=0]
// `pull` sets how far the unconstrained minimiser lies from the feasible set (more active rows);
// bleic=1 also times ALGLIB's active-set BLEIC solver (slow).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#include "../tests/oracle/alglib_qp.hpp"
#include "../tests/oracle/qp_random.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace {

using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
namespace qpt = cpwalk::qp::testing;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Thread CPU time (µs): insensitive to other processes competing for the cores.
double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

template <class F>
double time_min_of(int repeats, F&& f) {  // best of `repeats` runs, thread CPU µs
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpu_us();
    f();
    best = std::min(best, cpu_us() - t0);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int problems = argc > 1 ? std::atoi(argv[1]) : 50;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 20;
  const double pull = argc > 3 ? std::atof(argv[3]) : 0.08;
  const bool with_bleic = argc > 4 && std::atoi(argv[4]) != 0;
  std::mt19937_64 rng(2024);
  qpt::RandomQpOptions o;
  o.n = 136;
  o.m = 256;
  o.cond = 1e4;
  o.frac_eq_rows = o.frac_lower_rows = o.frac_upper_rows = o.frac_free_rows = 0.0;
  o.frac_bounded_vars = 0.05;
  o.frac_lower_vars = o.frac_upper_vars = o.frac_fixed_vars = 0.0;
  o.width = 5.0;
  o.pull = pull;

  DenseQpSolver solver(o.n, o.m);
  std::vector<double> t_h, t_linv, t_warm, t_shift, t_ipm, t_bleic, active, it_cold, it_shift,
      diff_ipm, diff_bleic;
  for (int k = 0; k < problems; ++k) {
    const qpt::RandomQp q = qpt::random_qp(o, rng);
    const QpProblem p = q.problem();
    const MatX Linv = MatX(Eigen::LLT<MatX>(q.H).matrixL())
                          .triangularView<Eigen::Lower>()
                          .solve(MatX::Identity(o.n, o.n));
    solver.set_working_set_guess(nullptr, 0);
    const QpResult& r = solver.solve(p);
    if (r.status != QpStatus::kOptimal) {
      std::printf("problem %d: status %s\n", k, std::string(to_string(r.status)).c_str());
      continue;
    }
    const VecX x = r.x.head(o.n);
    const std::vector<ActiveConstraint> ws(r.active_set.begin(), r.active_set.end());
    active.push_back(r.active_count);
    it_cold.push_back(r.iterations);
    t_h.push_back(time_min_of(repeats, [&] { solver.solve(p); }));
    t_linv.push_back(time_min_of(repeats, [&] { solver.solve_with_inverse_factor(p, Linv); }));
    // Warm start from the exact optimal working set (Linv given).
    solver.set_working_set_guess(ws.data(), static_cast<int>(ws.size()));
    t_warm.push_back(time_min_of(repeats, [&] { solver.solve_with_inverse_factor(p, Linv); }));
    // Warm start from a neighbouring problem's working set (the unconstrained minimiser moved
    // by 1 % of the problem's scale), as in the controller where the previous cycle's set is
    // shifted and reused.
    VecX g2 = q.g - q.H * (0.01 * o.pull * VecX::Random(o.n));
    const QpProblem p2{q.H, g2, q.A, q.lbA, q.ubA, q.lb, q.ub};
    t_shift.push_back(time_min_of(repeats, [&] { solver.solve_with_inverse_factor(p2, Linv); }));
    it_shift.push_back(solver.result().iterations);
    solver.set_working_set_guess(nullptr, 0);

    qpt::AlglibQp ipm, bleic;
    ipm.setup(p, qpt::AlglibAlgo::kDenseIpm, 1e-9);
    const int ar = std::max(1, repeats / 5);
    t_ipm.push_back(time_min_of(ar, [&] { ipm.optimize(); }));
    if (ipm.report.terminationtype > 0) diff_ipm.push_back(qpt::rel_diff(ipm.solution(), x));
    if (with_bleic) {
      bleic.setup(p, qpt::AlglibAlgo::kBleic, 1e-10);
      t_bleic.push_back(time_min_of(1, [&] { bleic.optimize(); }));
      if (bleic.report.terminationtype > 0)
        diff_bleic.push_back(qpt::rel_diff(bleic.solution(), x));
    }
  }
  std::printf("cpwalk::qp vs ALGLIB minqp, n=%d, m=%d two-sided rows, %zu problems\n", o.n, o.m,
              active.size());
  std::printf("median active constraints %.0f (min %.0f, max %.0f), median cold iterations %.0f\n",
              median(active), *std::min_element(active.begin(), active.end()),
              *std::max_element(active.begin(), active.end()), median(it_cold));
  std::printf("median iterations warm from the neighbour's set: %.0f\n", median(it_shift));
  std::printf("times: thread CPU time, best of %d runs per problem, median over problems\n",
              repeats);
  std::printf("%-48s %12s %10s\n", "solver", "median µs", "ALGLIB/us");
  const double ipm = median(t_ipm), bleic = median(t_bleic);
  auto row = [&](const char* name, double t) {
    std::printf("%-48s %12.1f %10.1f\n", name, t, ipm / t);
  };
  row("cpwalk cold, H given (includes Cholesky)", median(t_h));
  row("cpwalk cold, Linv given", median(t_linv));
  row("cpwalk warm (exact working set), Linv given", median(t_warm));
  row("cpwalk warm (neighbour's working set), Linv", median(t_shift));
  std::printf("%-48s %12.1f %10s\n", "ALGLIB minqp dense IPM (eps 1e-9)", ipm, "1.0");
  if (with_bleic)
    std::printf("%-48s %12.1f %10.1f\n", "ALGLIB minqp BLEIC (epsx 1e-10)", bleic, ipm / bleic);
  std::printf("ratio ALGLIB-IPM / cpwalk cold H: %.1f, / cpwalk cold Linv: %.1f\n",
              ipm / median(t_h), ipm / median(t_linv));
  std::printf("median ‖x_alglib − x‖∞/(1+‖x‖∞): IPM %.1e", median(diff_ipm));
  if (with_bleic) std::printf(", BLEIC %.1e", median(diff_bleic));
  std::printf("\n");
  return 0;
}
