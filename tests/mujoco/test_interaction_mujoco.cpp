// Walking by interaction on the full robot (issue 4): the wrist force/torque sensors measure what
// a partner applies to the hands, and the admittance turns it into velocity commands. The robot
// walks where it is pulled at the speed the gains predict, turns under a torque, comes back to
// stepping in place, follows a partner along a path with a turn (transport.yaml), and does not
// drift without a force.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../scenario/interaction_checks.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/hand_wrench.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

TEST(MujocoInteraction, WristSensorsMeasureTheForceOnTheHandsWhileStepping) {
  Scenario sc;
  sc.name = "hand_wrench";
  sc.duration = 6.0;
  sc.forces = {ExternalForce{2.0, 3.0, "hands", {0.3, 0.1, 0.0}, {0.0, 0.0, 0.2}}};
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen);
  const auto t = log.column("t"), fx = log.column("hand_fx"), fy = log.column("hand_fy"),
             mz = log.column("hand_mz"), yaw = log.column("yaw");
  int on = 0, off = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    // The row's measurement is the mean over the previous cycle (what the admittance used in
    // this one); the force acts over [2, 5).
    const double T = log.sampling_time;
    const bool full = t[k] - T >= 2.0 - 1e-9 && t[k] <= 5.0 + 1e-9;
    const bool none = t[k] <= 2.0 + 1e-9 || t[k] - T >= 5.0 - 1e-9;
    if (full) {
      ++on;
      const Vec2 want = rotation2(yaw[k]).transpose() * Vec2(0.3, 0.1);
      EXPECT_NEAR(fx[k], want.x(), 0.01) << t[k];
      EXPECT_NEAR(fy[k], want.y(), 0.01) << t[k];
      // 0.2 N·m plus the moment of the force about the pelvis' vertical (hands ~0.1-0.2 m ahead)
      EXPECT_NEAR(mz[k], 0.2 + 0.15 * 0.1, 0.03) << t[k];
    } else if (none) {
      ++off;
      EXPECT_LT(std::hypot(fx[k], fy[k]), 0.005) << t[k];
      EXPECT_LT(std::abs(mz[k]), 0.005) << t[k];
    }
  }
  EXPECT_GT(on, 60);
  EXPECT_GT(off, 60);
}

TEST(MujocoInteraction, GuidanceByTheHandsAtThePredictedSpeed) {
  const Scenario sc = shipped("guidance_hands");
  ASSERT_TRUE(sc.admittance.enabled);
  ASSERT_GE(sc.forces.size(), 5u);
  expect_walks_where_the_hands_are_pulled(mujoco::run_scenario_mujoco(sc), sc);
}

TEST(MujocoInteraction, TransportFollowsThePartnerThroughTheTurn) {
  const Scenario sc = shipped("transport");
  ASSERT_TRUE(sc.admittance.enabled);
  expect_follows_the_partner(mujoco::run_scenario_mujoco(sc), sc);
}

TEST(MujocoInteraction, NoForceNoDrift) {
  Scenario sc = shipped("guidance_hands");
  sc.forces.clear();
  sc.duration = 20.0;
  expect_no_drift(mujoco::run_scenario_mujoco(sc), sc);
}

TEST(MujocoInteraction, HandWrenchNamesAMissingSensor) {
  char err[1000] = "";
  mjModel* m =
      mj_loadXML((std::string(CPWALK_SOURCE_DIR) + "/models/icub_like/icub_like.xml").c_str(),
                 nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mujoco::HandWrenchSettings s;
  s.right_torque_sensor = "no_such_sensor";
  try {
    mujoco::HandWrenchEstimator est(m, s);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("right_torque_sensor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_sensor"), std::string::npos) << e.what();
  }
  mj_deleteModel(m);
}

}  // namespace
