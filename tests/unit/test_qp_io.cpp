// Round trip of the plain-text QP dump (cpwalk::qp::write_problem / read_problem).

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "../oracle/qp_random.hpp"
#include "cpwalk/qp/qp_io.hpp"

namespace {

using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
namespace qpt = cpwalk::qp::testing;

TEST(qp_io, RoundTripIsExact) {
  std::mt19937_64 rng(31);
  std::stringstream ss;
  std::vector<qpt::RandomQp> problems;
  std::vector<QpResult> results;
  for (int k = 0; k < 20; ++k) {
    qpt::RandomQpOptions o;
    o.n = 1 + k;
    o.m = k % 4 == 0 ? 0 : 2 * k;
    problems.push_back(qpt::random_qp(o, rng));
    DenseQpSolver s(o.n, std::max(1, o.m));
    results.push_back(s.solve(problems.back().problem()));
    write_problem(ss, problems.back().problem(), results.back());
  }
  ss << "\n# trailing comment\n\n";
  QpRecord rec;
  for (size_t k = 0; k < problems.size(); ++k) {
    ASSERT_TRUE(read_problem(ss, rec)) << k;
    const auto& p = problems[k];
    const auto& r = results[k];
    const int n = p.n(), m = p.m();
    EXPECT_EQ(rec.H, p.H);
    EXPECT_EQ(rec.g, p.g);
    EXPECT_EQ(rec.A, p.A);
    EXPECT_EQ(rec.lbA, p.lbA);  // includes ±inf
    EXPECT_EQ(rec.ubA, p.ubA);
    EXPECT_EQ(rec.lb, p.lb);
    EXPECT_EQ(rec.ub, p.ub);
    EXPECT_EQ(rec.status, r.status);
    EXPECT_EQ(rec.iterations, r.iterations);
    EXPECT_EQ(rec.objective, r.objective);
    EXPECT_EQ(rec.x, r.x.head(n));
    EXPECT_EQ(rec.y_bounds, r.y_bounds.head(n));
    EXPECT_EQ(rec.y_rows, r.y_rows.head(m));
    ASSERT_EQ(static_cast<int>(rec.active_set.size()), r.active_count);
    for (int j = 0; j < r.active_count; ++j) {
      EXPECT_EQ(rec.active_set[j].index, r.active_set[j].index);
      EXPECT_EQ(rec.active_set[j].upper, r.active_set[j].upper);
    }
    // The record re-solves to the same answer.
    DenseQpSolver s(n, std::max(1, m));
    EXPECT_EQ(s.solve(rec.problem()).x.head(n), r.x.head(n));
  }
  EXPECT_FALSE(read_problem(ss, rec));
}

TEST(qp_io, MalformedInputThrows) {
  std::istringstream bad("qp 2 0\nH\n1 0\n0 one\n");
  QpRecord rec;
  EXPECT_THROW(read_problem(bad, rec), std::runtime_error);
  std::istringstream truncated("qp 1 0\nH\n1\ng 1\n");
  EXPECT_THROW(read_problem(truncated, rec), std::runtime_error);
}

}  // namespace
