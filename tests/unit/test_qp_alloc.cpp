// DenseQpSolver::solve must not touch the heap. Global operator new/delete are replaced by
// counting versions, and so are malloc/calloc/realloc (tests/common/counting_allocator.cpp;
// Eigen allocates with std::malloc); the counters must not move across a solve.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "../oracle/qp_random.hpp"
#include "cpwalk/qp/dense_qp.hpp"

#include "../common/allocation_counter.hpp"

namespace {

using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
using cpwalk::qp::testing::random_qp;
using cpwalk::qp::testing::RandomQp;
using cpwalk::qp::testing::RandomQpOptions;

TEST(qp_alloc, CounterWorks) {
  const long before = allocation_count();
  VecX v(1000);  // Eigen heap allocation through malloc
  auto* p = new int(3);
  EXPECT_GE(allocation_count() - before, 2);
  delete p;
  v.setZero();
}

TEST(qp_alloc, SolveDoesNotAllocate) {
  std::mt19937_64 rng(21);
  DenseQpSolver s(136, 256);
  int solves = 0;
  for (int k = 0; k < 60; ++k) {
    RandomQpOptions o;
    const bool big = k % 4 == 0;
    o.n = big ? 136 : 1 + static_cast<int>(rng() % 100);
    o.m = big ? 256 : static_cast<int>(rng() % 200);
    o.frac_duplicate_rows = o.frac_combination_rows = k % 3 == 0 ? 0.1 : 0.0;
    const RandomQp q = random_qp(o, rng);
    const MatX Linv = MatX(Eigen::LLT<MatX>(q.H).matrixL())
                          .triangularView<Eigen::Lower>()
                          .solve(MatX::Identity(o.n, o.n));
    const QpProblem prob = q.problem();
    std::vector<ActiveConstraint> guess = {{0, false}, {o.n, true}, {-1, false}, {9999, true}};

    long before = allocation_count();
    const QpResult& r1 = s.solve(prob);  // cold (or warm from the previous problem)
    EXPECT_EQ(allocation_count(), before) << "solve, problem " << k;
    ASSERT_EQ(r1.status, QpStatus::kOptimal);
    ++solves;

    s.set_working_set_guess(r1.active_set.data(), r1.active_count);  // may allocate: not timed
    before = allocation_count();
    const QpResult& r2 = s.solve_with_inverse_factor(prob, Linv);  // warm, inverse factor
    EXPECT_EQ(allocation_count(), before) << "solve_with_inverse_factor, problem " << k;
    ASSERT_EQ(r2.status, QpStatus::kOptimal);

    s.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
    before = allocation_count();
    s.solve(prob);  // nonsense guess
    EXPECT_EQ(allocation_count(), before) << "bad guess, problem " << k;
    solves += 2;
  }
  // Infeasible and invalid problems do not allocate either.
  MatX H = MatX::Identity(3, 3);
  VecX g = VecX::Zero(3);
  MatX A(2, 3);
  A << 1, 1, 0, 1, 1, 0;
  VecX lbA(2), ubA(2);
  lbA << 1.0, -cpwalk::kInf;
  ubA << cpwalk::kInf, 0.0;
  VecX lb = VecX::Constant(3, -cpwalk::kInf), ub = VecX::Constant(3, cpwalk::kInf);
  const QpProblem infeasible{H, g, A, lbA, ubA, lb, ub};
  long before = allocation_count();
  EXPECT_EQ(s.solve(infeasible).status, QpStatus::kInfeasible);
  EXPECT_EQ(allocation_count(), before);
  lb[1] = cpwalk::kNaN;
  const QpProblem invalid{H, g, A, lbA, ubA, lb, ub};
  before = allocation_count();
  EXPECT_EQ(s.solve(invalid).status, QpStatus::kInvalidInput);
  EXPECT_EQ(allocation_count(), before);
  EXPECT_GT(solves, 100);
}

}  // namespace
