// The control cycle allocates no heap memory (issue 2 §7, style practice 2). malloc and operator
// new are replaced by counting versions (tests/common/counting_allocator.cpp); the counters must
// not move across WalkingController::step() once it has run its first cycle, through standing, gait
// initiation, walking and turning, a push, invalid input and QP failures (fallback paths), the
// footstep keep-out and the swing detour (issue 17 §3), off the cycle grid (issue 17 §2), and over
// 10^6 cycles of varied walking with pushes (issue 6 §3).

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>

#include "cpwalk/analysis/stress_loop.hpp"
#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

#include "../common/allocation_counter.hpp"

using namespace cpwalk;

namespace {

struct LoopStats {
  long allocations = 0;
  long cycles = 0;
  int fallbacks = 0, invalid = 0, extended = 0, recovering = 0;
  int shortest = 1000, longest = 0;  // cycles of the single-support steps after the first
};

LoopStats closed_loop(const WalkingControllerSettings& cs, int cycles, bool hostile,
                      double push_t = 5.0, Vec2 push = Vec2(6.0, 2.0)) {
  const RobotDescription robot;
  WalkingController ctrl(cs, robot);
  LipmSimulator sim(robot, LipmSimSettings{});
  sim.add_impulse(push_t, push);
  LoopStats st;
  int step_cycles = 0, touchdowns = 0;
  for (int k = 0; k < cycles; ++k) {
    const double t = k * cs.sampling_time;
    ControllerInput in = sim.measure();
    in.time = t;
    in.walk = t >= 0.4;
    in.command = t < 6    ? VelocityCommand{0.06, 0.03, 0.0}
                 : t < 12 ? VelocityCommand{0.0, 0.0, -0.1}
                          : VelocityCommand{0.5, 0.0, 0.05};  // saturated
    if (hostile && k % 97 == 50) in.com_velocity.x() = std::numeric_limits<double>::quiet_NaN();
    if (hostile && k % 131 == 70) in.command.wz = std::numeric_limits<double>::infinity();
    const long before = allocation_count();
    const ControllerOutput& out = ctrl.step(in);
    const long after = allocation_count();
    if (k > 0) st.allocations += after - before;  // the first cycle may touch lazy statics
    if (out.status == CycleStatus::kFallbackPreviousPlan ||
        out.status == CycleStatus::kFallbackCapture)
      ++st.fallbacks;
    if (out.status == CycleStatus::kInvalidInput) ++st.invalid;
    if (out.extended_cycles > 0) ++st.extended;
    if (out.push_recovery) ++st.recovering;
    if (out.support != Support::kDouble) ++step_cycles;
    if (out.touchdown_at_cycle_end) {
      if (++touchdowns > 1) {
        st.shortest = std::min(st.shortest, step_cycles);
        st.longest = std::max(st.longest, step_cycles);
      }
      step_cycles = 0;
    }
    sim.advance(out, cs.sampling_time);
    ++st.cycles;
    if (sim.state().fallen) break;
  }
  return st;
}

TEST(ControllerAllocation, CounterWorks) {
  const long before = allocation_count();
  VecX v(1000);
  v.setZero();
  EXPECT_GT(allocation_count(), before);
}

TEST(ControllerAllocation, NoHeapInTheCycle) {
  const LoopStats st = closed_loop(WalkingControllerSettings{}, 500, false);
  EXPECT_EQ(st.cycles, 500);
  EXPECT_EQ(st.allocations, 0);
}

TEST(ControllerAllocation, NoHeapOnInvalidInputAndFallbacks) {
  const LoopStats st = closed_loop(WalkingControllerSettings{}, 500, true);
  EXPECT_GT(st.invalid, 0);
  EXPECT_EQ(st.allocations, 0);
  // A QP iteration budget too small to converge: the fallback ladder acts, still without heap.
  WalkingControllerSettings tight;
  tight.qp.max_iterations = 1;
  tight.qp.warm_start = false;
  const LoopStats st2 = closed_loop(tight, 300, false);
  EXPECT_GT(st2.fallbacks, 0);
  EXPECT_EQ(st2.allocations, 0);
}

TEST(ControllerAllocation, NoHeapInPushRecoveryAndStepExtension) {
  // A forward push just before the last cycle of a single-support step (steps start at
  // 1.04 + 0.64 k s): push recovery and the step's extension (push_recovery_* settings).
  const LoopStats st =
      closed_loop(WalkingControllerSettings{}, 300, false, 1.04 + 6 * 0.64 - 0.05, Vec2(10.0, 0.0));
  EXPECT_EQ(st.cycles, 300);
  EXPECT_GT(st.recovering, 0);
  EXPECT_GT(st.extended, 0);
  EXPECT_EQ(st.allocations, 0);
}

TEST(ControllerAllocation, NoHeapInStepTimingAdaptation) {
  // Step timing adaptation (docs/formulation.md, "Step timing"): the candidate timings' QPs,
  // the swing foot's retiming; a forward push early in a step (an earlier touch-down) and a push
  // towards the stance side late in a step (a later one).
  WalkingControllerSettings cs;
  cs.step_timing_adaptation = true;
  cs.step_timing_weight = 0.0;
  const double step6 = 1.04 + 6 * 0.64;
  const int ns = cs.samples_per_step();
  const LoopStats fwd = closed_loop(cs, 300, false, step6 + 0.1, Vec2(10.0, 0.0));
  EXPECT_EQ(fwd.cycles, 300);
  EXPECT_LT(fwd.shortest, ns);
  EXPECT_EQ(fwd.allocations, 0);
  const LoopStats side = closed_loop(cs, 300, false, step6 + 0.45, Vec2(0.0, 4.0));
  const LoopStats other = closed_loop(cs, 300, false, step6 + 0.45, Vec2(0.0, -4.0));
  EXPECT_EQ(side.cycles + other.cycles, 600);
  EXPECT_GT(std::max(side.longest, other.longest), ns);
  EXPECT_EQ(side.allocations + other.allocations, 0);
  std::printf("[ alloc ] step cycles %d-%d, %d-%d, %d-%d\n", fwd.shortest, fwd.longest,
              side.shortest, side.longest, other.shortest, other.longest);
  const LoopStats hostile = closed_loop(cs, 400, true);
  EXPECT_EQ(hostile.allocations, 0);
}

// Touch-down off the cycle grid and sub-cycle re-planning (docs/formulation.md, "Step timing off
// the cycle grid"): the refinement's extra candidates, the shortened cycles and the checks
// inside a cycle (replan_due), with a forward push late in a step, without heap.
TEST(ControllerAllocation, NoHeapOffTheCycleGrid) {
  WalkingControllerSettings cs;
  cs.continuous_touchdown = true;
  cs.push_check_interval = 0.01;
  const RobotDescription robot;
  WalkingController ctrl(cs, robot);
  ctrl.set_variable_period(true);
  LipmSimulator sim(robot, LipmSimSettings{});
  sim.add_impulse(1.04 + 6 * 0.64 + 0.493, Vec2(24.0, 0.0));
  long allocations = 0;
  int shortened = 0, ended_early = 0;
  double t = 0.0;
  for (int k = 0; k < 300 && !sim.state().fallen; ++k) {
    ControllerInput in = sim.measure();
    in.time = t;
    in.walk = t >= 0.4;
    long before = allocation_count();
    const ControllerOutput& out = ctrl.step(in);
    if (k > 0) allocations += allocation_count() - before;
    if (out.cycle_period < cs.sampling_time) ++shortened;
    sim.begin_cycle(out, out.cycle_period);
    double elapsed = 0.0;
    bool early = false;
    while (!early) {
      elapsed = sim.advance_within(cs.push_check_interval);
      if (sim.cycle_complete()) break;
      ControllerInput probe = sim.true_input();
      probe.time = t + elapsed;
      before = allocation_count();
      early = ctrl.replan_due(probe);
      allocations += allocation_count() - before;
    }
    if (early) ++ended_early;
    sim.end_cycle(out, !early);
    t += elapsed;
  }
  std::printf("[ alloc ] off the grid: %d shortened cycles, %d ended early\n", shortened,
              ended_early);
  EXPECT_FALSE(sim.state().fallen);
  EXPECT_GT(ended_early, 0);
  EXPECT_GT(shortened, 0);
  EXPECT_EQ(allocations, 0);
}

// Double support with a continuous ZMP transfer (docs/formulation.md, eqs. D1–D7): walking,
// turning, a push, invalid input and step timing adaptation with the transfer, without heap.
TEST(ControllerAllocation, NoHeapInTheDoubleSupportTransfer) {
  WalkingControllerSettings cs;
  cs.double_support_share = 0.25;
  const LoopStats st = closed_loop(cs, 500, false, 1.04 + 6 * 0.64 - 0.05, Vec2(10.0, 0.0));
  EXPECT_EQ(st.cycles, 500);
  EXPECT_GT(st.recovering, 0);
  EXPECT_EQ(st.allocations, 0);
  EXPECT_EQ(closed_loop(cs, 400, true).allocations, 0);
  cs.step_timing_adaptation = true;
  const LoopStats timed = closed_loop(cs, 400, false, 1.04 + 6 * 0.64 + 0.1, Vec2(10.0, 0.0));
  EXPECT_EQ(timed.cycles, 400);
  EXPECT_EQ(timed.allocations, 0);
}

// The keep-out of eq. (27a) binding (a stance narrower than two soles when turning,
// min_width 0.09 m) and the swing detour of eq. (S2): the stance sole is measured 3 cm closer to
// the swing foot than it is in the middle third of each swing (a slipping stance foot), so the
// re-planned path passes within the margin and detours. No heap either way.
TEST(ControllerAllocation, NoHeapInTheKeepOutAndTheSwingDetour) {
  WalkingControllerSettings cs;
  cs.step_bounds.min_width = 0.09;
  const RobotDescription robot;
  WalkingController ctrl(cs, robot);
  LipmSimulator sim(robot, LipmSimSettings{});
  long allocations = 0;
  int detoured = 0, cycles = 0;
  Support support = Support::kDouble;
  double phase = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * cs.sampling_time;
    ControllerInput in = sim.measure();
    in.time = t;
    in.walk = t >= 0.4;
    in.command = VelocityCommand{0.0, t < 6 ? 0.03 : -0.03, t < 3 || t > 9 ? 0.3 : -0.3};
    if (support != Support::kDouble && phase > 0.3 && phase < 0.6) {
      const bool left = support == Support::kLeft;
      Pose2& st = left ? in.left_foot : in.right_foot;
      const Vec2 n = rotation2(st.yaw).col(1) * (left ? -0.03 : 0.03);
      st.x += n.x();
      st.y += n.y();
    }
    const long before = allocation_count();
    const ControllerOutput& out = ctrl.step(in);
    if (k > 0) allocations += allocation_count() - before;
    if (out.swing_trajectory.detour() > 0.0) ++detoured;
    support = out.support;
    phase = out.phase;
    sim.advance(out, cs.sampling_time);
    ++cycles;
    if (sim.state().fallen) break;
  }
  EXPECT_GT(cycles, 150);
  EXPECT_GT(detoured, 0) << "no swing detoured: the test does not cover the path";
  EXPECT_EQ(allocations, 0);
}

TEST(ControllerAllocation, OtherHorizons) {
  for (int m : {3, 5, 8}) {
    WalkingControllerSettings cs;
    cs.steps_in_horizon = m;
    const LoopStats st = closed_loop(cs, 200, false);
    EXPECT_EQ(st.allocations, 0) << m << " steps";
  }
}

// 10^6 control cycles (about 11 h of simulated time, 1-2 min in Release) of the stress loop
// (analysis/stress_loop.hpp: a command that changes every 4 s, forward, backward, sideways,
// turning, standing still, saturated; a push of 1-4 N·s in a random direction every 5 s; an
// invalid input every 1009 cycles). A fall restarts robot and controller outside the measured
// calls; the heap counter must not move inside any step() after each controller's first cycle.
// CPWALK_ALLOC_CYCLES overrides the count (the sanitizer build sets 5·10^4: tests/CMakeLists.txt).
TEST(ControllerAllocation, MillionCyclesWithoutHeap) {
  long cycles = 1000000;
  if (const char* env = std::getenv("CPWALK_ALLOC_CYCLES"); env != nullptr && env[0] != '\0')
    cycles = std::stol(env);
  ASSERT_GT(cycles, 0);
  StressLoop loop(WalkingControllerSettings{}, RobotDescription{});
  long allocations = 0, measured = 0, invalid = 0;
  while (loop.cycles() < cycles) {
    const ControllerInput& in = loop.prepare();
    const bool first = loop.first_cycle();
    const long before = allocation_count();
    const ControllerOutput& out = loop.controller().step(in);
    const long after = allocation_count();
    if (!first) {  // the first cycle of a controller may touch lazy statics
      allocations += after - before;
      ++measured;
    }
    if (out.status == CycleStatus::kInvalidInput) ++invalid;
    loop.finish(out);
  }
  EXPECT_EQ(allocations, 0) << "over " << measured << " measured cycles";
  EXPECT_GT(invalid, 0);
  // The loop mostly walks (a fall is not the point here, but restarting every few seconds would
  // measure standing up instead of walking): at least 25 s between falls on average.
  EXPECT_GT(measured / (loop.restarts() + 1), 625) << loop.restarts() << " falls";
  std::printf(
      "[ alloc ] %ld cycles measured, %ld allocations, %ld restarts after falls, %ld "
      "invalid inputs\n",
      measured, allocations, loop.restarts(), invalid);
}

}  // namespace
