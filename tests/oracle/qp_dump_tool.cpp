// Writes seeded random QPs together with cpwalk::qp's answers in the plain dump format
// (docs/qp.md), for tests/oracle/check_cvxopt.py.
//
//   qp_dump_tool <output file> [count=200] [seed=1]

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/qp/qp_io.hpp"
#include "qp_random.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <output file> [count=200] [seed=1]\n", argv[0]);
    return 2;
  }
  const int count = argc > 2 ? std::atoi(argv[2]) : 200;
  const unsigned long seed = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 1;
  std::ofstream out(argv[1]);
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", argv[1]);
    return 2;
  }
  out << "# cpwalk QP dump (docs/qp.md), random problems, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  using namespace cpwalk::qp;
  namespace qpt = cpwalk::qp::testing;
  int written = 0;
  for (int k = 0; k < count; ++k) {
    qpt::RandomQpOptions o;
    o.n = 1 + static_cast<int>(rng() % 40);
    o.m = static_cast<int>(rng() % 50);
    o.cond = std::pow(10.0, std::uniform_real_distribution<double>(0.0, 5.0)(rng));
    if (k % 10 == 9) {  // a few controller-sized ones
      o.n = 136;
      o.m = 256;
      o.frac_eq_rows = o.frac_lower_rows = o.frac_upper_rows = o.frac_free_rows = 0.0;
      o.width = 5.0;
      o.pull = 0.05;
    }
    const qpt::RandomQp q = qpt::random_qp(o, rng);
    DenseQpSolver solver(o.n, std::max(1, o.m));
    write_problem(out, q.problem(), solver.solve(q.problem()));
    ++written;
  }
  std::printf("wrote %d problems to %s\n", written, argv[1]);
  return out ? 0 : 1;
}
