// The step timing search (WalkingController::search_timing, docs/formulation.md "Step timing")
// keeps its best candidate's results instead of solving that candidate again (issue 15): the
// chosen timing and the plan must be those of the search that solved it again, on many pushed
// states. And why the orientation QP is still solved for every candidate: its result depends on
// the candidate's horizon layout.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cpwalk/analysis/stress_loop.hpp"
#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"

using namespace cpwalk;

namespace {

double distance(const Vec2& a, const Vec2& b) { return (a - b).norm(); }

struct Agreement {
  long cycles = 0, searched = 0;
  double max_diff = 0.0;
};

// Both controllers step on the same inputs (the ideal robot follows the first one's output); a
// fall restarts the loop and both controllers.
void run_lockstep(std::uint64_t seed, long cycles, Agreement& a, long& kept) {
  WalkingControllerSettings cs;
  cs.step_timing_adaptation = true;
  StressLoopSettings ls;
  ls.seed = seed;
  ls.push_period = 2.0;  // more pushed states than bench --worst's 5 s
  StressLoop loop(cs, RobotDescription{}, ls);
  auto old_search = std::make_unique<WalkingController>(cs, RobotDescription{});
  old_search->set_search_resolves_best(true);
  while (loop.cycles() < cycles) {
    const ControllerInput& in = loop.prepare();
    const ControllerOutput& now = loop.controller().step(in);
    const ControllerOutput& before = old_search->step(in);
    ++a.cycles;
    if (now.push_recovery) ++a.searched;
    ASSERT_EQ(now.status, before.status) << "cycle " << a.cycles;
    ASSERT_EQ(now.step_time_left, before.step_time_left) << "cycle " << a.cycles;
    ASSERT_EQ(now.extended_cycles, before.extended_cycles) << "cycle " << a.cycles;
    ASSERT_EQ(now.touchdown_at_cycle_end, before.touchdown_at_cycle_end) << "cycle " << a.cycles;
    ASSERT_EQ(now.translation_status, before.translation_status) << "cycle " << a.cycles;
    const double d = std::max(
        {distance(now.zmp_ref, before.zmp_ref), distance(now.cp_ref, before.cp_ref),
         (now.com_ref - before.com_ref).norm(),
         distance(now.landing.position(), before.landing.position()),
         std::abs(now.landing.yaw - before.landing.yaw), std::abs(now.yaw_ref - before.yaw_ref),
         (now.swing.position - before.swing.position).norm()});
    a.max_diff = std::max(a.max_diff, d);
    ASSERT_LE(d, 1e-9) << "cycle " << a.cycles;
    if (loop.finish(now)) {
      kept += loop.controller().search_kept_cycles();
      old_search = std::make_unique<WalkingController>(cs, RobotDescription{});
      old_search->set_search_resolves_best(true);
    }
  }
  kept += loop.controller().search_kept_cycles();
}

}  // namespace

// The kept candidate is the same QP's optimum (a strictly convex QP: one solution) as the
// re-solve from its own working set, so the timing decided and every reference agree to rounding.
TEST(TimingSearch, KeepingTheBestCandidateEqualsSolvingItAgain) {
  Agreement a;
  long kept = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) run_lockstep(seed, 6000, a, kept);
  std::printf(
      "timing search: %ld cycles, %ld in push recovery, %ld kept candidates, "
      "largest difference %.3g\n",
      a.cycles, a.searched, kept, a.max_diff);
  EXPECT_GE(a.searched, 1000);  // many pushed states
  EXPECT_GE(kept, 100);         // the kept (not re-solved) path ran
}

// The orientation QP of a candidate is the paper's for that candidate's layout (phase
// j = n − r): the step association of eq. (15) and the horizon's length change with r, so its
// footstep yaws do too while turning. Solving it once for all candidates would not be exact.
TEST(TimingSearch, TheOrientationQpDependsOnTheCandidate) {
  const MpcSettings s;
  OrientationMpc om(s);
  OrientationMpcInput in;
  in.yaw = 0.05;
  in.yaw_rate = 0.2;
  in.yaw_rate_ref = 0.3;
  const int ns = s.samples_per_step();
  double yaw1[2];
  const int r[2] = {ns - 2, ns / 2};
  for (int k = 0; k < 2; ++k) {
    in.layout = HorizonLayout{ns, s.steps_in_horizon, ns - r[k], s.sampling_time};
    const OrientationMpcResult& res = om.solve(in);
    ASSERT_EQ(res.status, qp::QpStatus::kOptimal);
    yaw1[k] = res.foot_yaws[1];
  }
  EXPECT_GT(std::abs(yaw1[0] - yaw1[1]), 1e-4);
  // Without any yaw motion or command the orientation QP's gradient is zero at every phase:
  // the yaws are those of footstep 0 whatever the candidate.
  OrientationMpcInput still;
  for (int k = 0; k < 2; ++k) {
    still.layout = HorizonLayout{ns, s.steps_in_horizon, ns - r[k], s.sampling_time};
    EXPECT_EQ(om.solve(still).foot_yaws[1], 0.0);
  }
}
