// Both plants behind LiveSimulation through ClosedLoop: a command walks the robot, a hand pull
// in the admittance mode moves it where it is pulled, finish() returns the whole log (what `save`
// writes), and the full robot's geoms are described and posed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "cpwalk/serve/live_adapters.hpp"
#include "cpwalk/serve/sim_loop.hpp"

using namespace cpwalk;
using namespace cpwalk::serve;

namespace {

Scenario live_scenario() {
  Scenario sc;
  sc.duration = 60;
  sc.admittance.enabled = true;  // as `cpwalk serve` without --scenario
  return sc;
}

std::unique_ptr<LiveSimulation> make_live(const std::string& sim, const Scenario& sc) {
#ifdef CPWALK_SERVE_HAVE_MUJOCO
  if (sim == "mujoco") return make_mujoco_live(sc);
#endif
  return make_lipm_live(sc);
}

std::vector<std::string> sims() {
#ifdef CPWALK_SERVE_HAVE_MUJOCO
  return {"lipm", "mujoco"};
#else
  return {"lipm"};
#endif
}

LiveFrame run_cycles(LiveSimulation& live, int n) {
  for (int k = 0; k < n; ++k) EXPECT_TRUE(live.step());
  LiveFrame f;
  f.geom_poses.assign(7 * live.scene().geoms.size(), 0.0);
  live.frame(f);
  return f;
}

}  // namespace

class serve_live : public ::testing::TestWithParam<std::string> {};

TEST_P(serve_live, HandPullWalksTheRobotWhereItIsPulled) {
  auto live = make_live(GetParam(), live_scenario());
  const LiveFrame f0 = run_cycles(*live, 25);  // standing, stepping in place
  live->pull_hands(Vec2(20.0, 0.0), 3.0);      // forward, on the hands
  const LiveFrame f1 = run_cycles(*live, 75);
  EXPECT_GT(f1.requested.vx, 0.05);  // the admittance's velocity in the controller's command
  EXPECT_NEAR(f1.requested.vy, 0.0, 0.05);
  EXPECT_GT(f1.com.x() - f0.com.x(), 0.1);
  EXPECT_FALSE(f1.fallen);
}

TEST_P(serve_live, FinishReturnsTheWholeLog) {
  auto live = make_live(GetParam(), live_scenario());
  live->set_command(VelocityCommand{0.1, 0.0, 0.0});
  live->push(Vec2(3.0, 0.0), 0.0);
  run_cycles(*live, 40);
  const RunLog log = live->finish();
  EXPECT_EQ(log.sim, GetParam());
  ASSERT_FALSE(log.columns.empty());
  EXPECT_EQ(log.data.size(), 40 * log.columns.size());
  EXPECT_EQ(log.pushes.size(), 1u);
  // The push is caught inside the first cycle (push_check_interval on the ideal robot): that
  // cycle ends early and the next is its rest, so 40 cycles span 39 periods there.
  const auto t_col = std::find(log.columns.begin(), log.columns.end(), "t") - log.columns.begin();
  ASSERT_LT(t_col, static_cast<long>(log.columns.size()));
  const double last_t = log.data[39 * log.columns.size() + t_col];
  EXPECT_NEAR(log.duration_s, last_t + 0.04, 1e-9);
  EXPECT_LE(log.duration_s, 40 * 0.04 + 1e-9);
  EXPECT_GE(log.duration_s, 39 * 0.04 - 1e-9);
}

TEST_P(serve_live, SceneAndGeomPoses) {
  auto live = make_live(GetParam(), live_scenario());
  const Scene& scene = live->scene();
  EXPECT_EQ(scene.sim, GetParam());
  EXPECT_FALSE(scene.sole.empty());
  if (GetParam() == "lipm") {
    EXPECT_TRUE(scene.geoms.empty());  // the page draws the pendulum and the feet
    return;
  }
  ASSERT_GT(scene.geoms.size(), 10u);
  const LiveFrame f = run_cycles(*live, 5);
  ASSERT_EQ(f.geom_poses.size(), 7 * scene.geoms.size());
  double highest = 0.0;
  for (std::size_t g = 0; g < scene.geoms.size(); ++g) {
    const double* p = &f.geom_poses[7 * g];
    for (int i = 0; i < 7; ++i) ASSERT_TRUE(std::isfinite(p[i]));
    EXPECT_NEAR(std::hypot(std::hypot(p[3], p[4]), std::hypot(p[5], p[6])), 1.0, 1e-6);
    highest = std::max(highest, p[2]);
  }
  EXPECT_GT(highest, scene.com_height);  // the trunk and head above the CoM
}

INSTANTIATE_TEST_SUITE_P(plants, serve_live, ::testing::ValuesIn(sims()),
                         [](const auto& info) { return info.param; });

// `save`: the saver is given the run so far, every cycle of it.
TEST(serve_sim_loop, SaveHandsTheWholeRunToTheSaver) {
  std::atomic<long> rows{-1};
  SimLoop loop([] { return make_lipm_live(live_scenario()); },
               [&rows](RunLog log, int index) {
                 rows = static_cast<long>(log.data.size() / log.columns.size());
                 return "run-" + std::to_string(index);
               });
  loop.start();
  const auto t0 = std::chrono::steady_clock::now();
  while (loop.cycles() < 20 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ClientMessage save;
  save.type = MessageType::kSave;
  const long before = loop.cycles();
  ASSERT_TRUE(loop.submit(save));
  std::vector<std::string> events;
  while (events.empty() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    events = loop.take_events();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  loop.stop();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NE(events[0].find("\"saved\""), std::string::npos) << events[0];
  EXPECT_NE(events[0].find("run-1"), std::string::npos) << events[0];
  EXPECT_GE(rows.load(), before);
}
