// Model errors of the full robot (settings ModelErrors and mujoco.friction, docs/faults.md): the
// simulated robot is made to differ from the model file and the controller's description, and a
// bad value is a ConfigError naming the field.

#include <gtest/gtest.h>

#include <string>

#include "../scenario/run_checks.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario stepping_in_place(double duration) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/push_forward.yaml");
  sc.duration = duration;
  sc.pushes.clear();
  return sc;
}

// Mean total normal force of the soles over the run (N): the weight, on average.
double mean_load(const RunLog& log) {
  double sum = 0.0;
  for (std::size_t k = 0; k < log.rows(); ++k)
    sum += value(log, k, "lfoot_fz") + value(log, k, "rfoot_fz");
  return sum / static_cast<double>(log.rows());
}

TEST(MujocoModelErrors, MassScaleScalesTheWeightOnTheSoles) {
  Scenario sc = stepping_in_place(3.0);
  const RunLog nominal = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.mass_scale = 1.2;
  const RunLog heavy = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(nominal.fallen);
  ASSERT_FALSE(heavy.fallen);
  EXPECT_NEAR(mean_load(heavy) / mean_load(nominal), 1.2, 0.02);
}

TEST(MujocoModelErrors, ComHeightScaleMovesTheRealCom) {
  Scenario sc = stepping_in_place(2.0);
  const RunLog nominal = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.com_height_scale = 0.95;
  const RunLog low = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(low.fallen);
  const std::size_t k = nominal.rows() - 1;
  EXPECT_NEAR(value(low, k, "com_z") / value(nominal, k, "com_z"), 0.95, 0.01);
}

TEST(MujocoModelErrors, FrictionReachesTheContacts) {
  // Table I's first 3 s: on ice (0.03) the stance foot slips and the robot falls (measured at
  // 2.2 s on both integrators; at 0.05 at 2.5 s on the implicit one, not within 3 s on Euler:
  // docs/mujoco.md, "The physics decision"); at 0.4 it walks.
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/table1.yaml");
  sc.duration = 3.0;
  sc.mujoco.friction = 0.4;
  EXPECT_FALSE(mujoco::run_scenario_mujoco(sc).fallen);
  sc.mujoco.friction = 0.03;
  EXPECT_TRUE(mujoco::run_scenario_mujoco(sc).fallen);
}

TEST(MujocoModelErrors, BadValuesNameTheField) {
  Scenario sc = stepping_in_place(0.2);
  sc.mujoco.sole_width_error = 0.08;  // the sole box is 0.072 m wide
  try {
    mujoco::run_scenario_mujoco(sc);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mujoco.sole_width_error"), std::string::npos) << e.what();
  }
  sc.mujoco.sole_width_error = 0.0;
  sc.mujoco.friction = -1.0;
  EXPECT_THROW(mujoco::run_scenario_mujoco(sc), ConfigError);
}

}  // namespace
