// The closed-loop tests shared by both plants (tests/common/closed_loop_cases.hpp) on the ideal
// robot; the full robot runs the same bodies in tests/mujoco/test_closed_loop_mujoco.cpp.

#include "../common/closed_loop_cases.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

PlantCase lipm_case() {
  PlantCase pc;
  pc.name = "lipm";
  pc.make = [](const Scenario& sc) { return make_lipm_plant(sc); };
  pc.tracking = 0.01;
  pc.at_rest = 0.02;
  pc.guidance = "guidance";
  pc.extra_checks = [](const Scenario&, const RunLog& log) {
    EXPECT_LE(worst_outside(log, "zmp_ref"), 1e-6);
    EXPECT_EQ(log.fallback_cycles, 0);
  };
  return pc;
}

INSTANTIATE_TEST_SUITE_P(Ideal, PlantClosedLoop, ::testing::Values(lipm_case()),
                         [](const auto& info) { return info.param.name; });

// run_scenario is the thin wrapper of the same loop.
TEST(ClosedLoopWrapper, RunScenarioIsTheClosedLoopOnLipmPlant) {
  const Scenario sc = shipped_scenario("push_left");
  expect_same_log(run_scenario(sc), ClosedLoop(sc, make_lipm_plant(sc)).run());
}

TEST(ClosedLoopWrapper, SetDurationAndWalkBetweenCycles) {
  Scenario sc;
  sc.duration = 2.0;
  ClosedLoop loop(sc, make_lipm_plant(sc));
  loop.set_walk(false);
  loop.set_duration(1.0);
  const RunLog log = loop.run();
  EXPECT_EQ(log.rows(), 25u);
  for (double m : log.column("mode")) EXPECT_EQ(m, 0.0) << "stepping although not asked to";
}

}  // namespace
