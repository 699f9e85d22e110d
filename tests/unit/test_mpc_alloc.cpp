// OrientationMpc::solve and TranslationMpc::solve allocate no heap memory after the first call.
// The counter is tests/common/counting_allocator.cpp's (allocation_counter.hpp).

#include <gtest/gtest.h>

#include <cmath>

#include "../common/allocation_counter.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"

using namespace cpwalk;

TEST(mpc_alloc, CounterIsAvailable) {
  const long before = allocation_count();
  VecX v(1000);
  v.setZero();
  EXPECT_GT(allocation_count(), before);
}

TEST(mpc_alloc, SolvesDoNotAllocate) {
  const MpcSettings s;
  const RobotDescription rb;
  OrientationMpc om(s);
  TranslationMpc tm(s, rb);
  const int n = s.samples_per_step(), m = s.steps_in_horizon;
  const SupportRegion sole = tm.sole_region();
  OrientationMpcInput oin;
  TranslationMpcInput tin;
  auto prepare = [&](int k) {
    const int j = k % n;
    oin.layout = tin.layout = HorizonLayout{n, m, j, s.sampling_time};
    oin.yaw_rate_ref = 0.2;
    oin.yaw = 0.01 * k;
    oin.foot_yaw0 = 0.01 * k;
    tin.cycle = k;
    tin.step_id = k / n;
    tin.feet[0] = (k / n) % 2 ? Support::kRight : Support::kLeft;
    for (int q = 1; q < m; ++q) tin.feet[q] = other_foot(tin.feet[q - 1]);
    tin.f0 = Vec2(0.1 * (k / n), tin.feet[0] == Support::kLeft ? 0.075 : -0.075);
    tin.com = tin.f0 + Vec2(0.0, tin.feet[0] == Support::kLeft ? -0.04 : 0.04);
    tin.cp = tin.com + Vec2(0.03 * std::sin(k), 0.02 * std::cos(k));  // CoP rows active
    tin.previous_zmp = tin.f0;
    tin.region0 = rotated(sole, oin.foot_yaw0);
    tin.velocity_ref = Vec2(0.15, 0.0);
  };
  // first calls: anything may be set up
  prepare(0);
  const OrientationMpcResult& r0 = om.solve(oin);
  ASSERT_EQ(r0.status, qp::QpStatus::kOptimal);
  for (int q = 0; q < m; ++q) tin.yaws[q] = r0.foot_yaws[q];
  tin.trunk_yaw = r0.trunk_yaw.data();
  ASSERT_EQ(tm.solve(tin).status, qp::QpStatus::kOptimal);
  for (int k = 1; k < 3 * n; ++k) {
    prepare(k);
    const long before = allocation_count();
    const OrientationMpcResult& r = om.solve(oin);
    const long mid = allocation_count();
    for (int q = 0; q < m; ++q) tin.yaws[q] = r.foot_yaws[q];
    tin.trunk_yaw = r.trunk_yaw.data();
    const TranslationMpcResult& t = tm.solve(tin);
    const long after = allocation_count();
    EXPECT_EQ(r.status, qp::QpStatus::kOptimal) << k;
    EXPECT_EQ(t.status, qp::QpStatus::kOptimal) << k;
    EXPECT_EQ(mid - before, 0) << "OrientationMpc::solve allocated, cycle " << k;
    EXPECT_EQ(after - mid, 0) << "TranslationMpc::solve allocated, cycle " << k;
  }
}
