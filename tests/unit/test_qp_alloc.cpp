// DenseQpSolver::solve must not touch the heap. Global operator new/delete are replaced by
// counting versions, and so are malloc/calloc/realloc (Eigen allocates with std::malloc, not
// with operator new); the counters must not move across a solve.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "../oracle/qp_random.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// The replacements below are the only ones in the cpwalk_unit_tests executable; other tests read
// the counter through tests/unit/alloc_counter.hpp.
extern "C" long cpwalk_test_allocation_count() { return g_allocations.load(); }

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
void* malloc(size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

namespace {

using cpwalk::MatX;
using cpwalk::VecX;
using namespace cpwalk::qp;
using cpwalk::qp::testing::random_qp;
using cpwalk::qp::testing::RandomQp;
using cpwalk::qp::testing::RandomQpOptions;

TEST(qp_alloc, CounterWorks) {
  const long before = g_allocations.load();
  VecX v(1000);  // Eigen heap allocation through malloc
  auto* p = new int(3);
  EXPECT_GE(g_allocations.load() - before, 2);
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

    long before = g_allocations.load();
    const QpResult& r1 = s.solve(prob);  // cold (or warm from the previous problem)
    EXPECT_EQ(g_allocations.load(), before) << "solve, problem " << k;
    ASSERT_EQ(r1.status, QpStatus::kOptimal);
    ++solves;

    s.set_working_set_guess(r1.active_set.data(), r1.active_count);  // may allocate: not timed
    before = g_allocations.load();
    const QpResult& r2 = s.solve_with_inverse_factor(prob, Linv);  // warm, inverse factor
    EXPECT_EQ(g_allocations.load(), before) << "solve_with_inverse_factor, problem " << k;
    ASSERT_EQ(r2.status, QpStatus::kOptimal);

    s.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
    before = g_allocations.load();
    s.solve(prob);  // nonsense guess
    EXPECT_EQ(g_allocations.load(), before) << "bad guess, problem " << k;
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
  long before = g_allocations.load();
  EXPECT_EQ(s.solve(infeasible).status, QpStatus::kInfeasible);
  EXPECT_EQ(g_allocations.load(), before);
  lb[1] = cpwalk::kNaN;
  const QpProblem invalid{H, g, A, lbA, ubA, lb, ub};
  before = g_allocations.load();
  EXPECT_EQ(s.solve(invalid).status, QpStatus::kInvalidInput);
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_GT(solves, 100);
}

}  // namespace
