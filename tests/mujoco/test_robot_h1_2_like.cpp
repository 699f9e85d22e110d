// The second robot of issue 19: models/h1_2_like, a 67 kg, 1.8 m humanoid with the Unitree H1_2's
// kinematics, masses and torque limits (models/h1_2_like/README.md), imported from its URDF by
// `cpwalk robot import`. A re-import reproduces the committed model and settings; the derived
// controller settings load; the walking settings are them with the model's override
// (overrides.yaml: step_duration). It stands, steps, walks Table I, turns in place and survives
// the shipped pushes scaled to its capturability bound in tests/mujoco/test_shipped_robots.cpp,
// as every shipped robot.

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/robot_import.hpp"

using namespace cpwalk;
namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(CPWALK_SOURCE_DIR) + "/models/h1_2_like/";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The import of h1_2_like.urdf into a fresh directory (removed at the end of the program).
const mujoco::ImportResult& reimported() {
  static const fs::path dir =
      fs::temp_directory_path() / ("cpwalk_h1_2_like_" + std::to_string(::getpid()));
  static const mujoco::ImportResult r = [] {
    fs::remove_all(dir);
    return mujoco::import_robot(kDir + "h1_2_like.urdf",
                                load_robot_import_file(kDir + "import.yaml"), dir.string());
  }();
  static const struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup;
  return r;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr load_model(const std::string& path) {
  char err[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  EXPECT_NE(m, nullptr) << path << ": " << err;
  return m;
}

// The walking settings: the push sweep's scenario made for the robot, as `cpwalk sweep --robot
// h1_2_like` does (controller.yaml, then overrides.yaml).
Scenario walking_base() {
  const std::string sweep = std::string(CPWALK_SOURCE_DIR) + "/scenarios/sweep/default.yaml";
  return for_robot(load_sweep_settings_file(sweep).base, kDir + "h1_2_like.xml");
}

TEST(RobotH12Like, ReimportReproducesTheCommittedModelAndSettings) {
  const mujoco::ImportResult& r = reimported();
  EXPECT_EQ(read_text(r.robot_path), read_text(kDir + "robot.yaml"));
  EXPECT_EQ(read_text(r.controller_path), read_text(kDir + "controller.yaml"));
  const ModelPtr a = load_model(r.model_path), b = load_model(kDir + "h1_2_like.xml");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->nq, b->nq);
  ASSERT_EQ(a->nbody, b->nbody);
  ASSERT_EQ(a->ngeom, b->ngeom);
  ASSERT_EQ(a->nu, b->nu);
  ASSERT_EQ(a->nsensor, b->nsensor);
  ASSERT_EQ(a->nkey, b->nkey);
  EXPECT_EQ(a->opt.integrator, b->opt.integrator);
  for (int v = 0; v < a->nv; ++v) EXPECT_DOUBLE_EQ(a->dof_armature[v], b->dof_armature[v]) << v;
  for (int i = 0; i < a->nbody; ++i) EXPECT_DOUBLE_EQ(a->body_mass[i], b->body_mass[i]) << i;
  for (int i = 0; i < 3 * a->ngeom; ++i) EXPECT_DOUBLE_EQ(a->geom_size[i], b->geom_size[i]) << i;
  for (int i = 0; i < a->nq; ++i) EXPECT_DOUBLE_EQ(a->key_qpos[i], b->key_qpos[i]) << i;
  for (int u = 0; u < a->nu; ++u) {
    EXPECT_DOUBLE_EQ(a->actuator_gainprm[u * mjNGAIN], b->actuator_gainprm[u * mjNGAIN]) << u;
    EXPECT_DOUBLE_EQ(a->actuator_forcerange[2 * u + 1], b->actuator_forcerange[2 * u + 1]) << u;
  }
}

TEST(RobotH12Like, IsARobotOfAnotherSizeWithTheUrdfsTorqueLimits) {
  const RobotDescription d = load_robot_description_file(kDir + "robot.yaml");
  EXPECT_GT(d.mass, 40.0);
  EXPECT_LT(d.mass, 70.0);
  EXPECT_NEAR(d.mass, 66.984, 1e-3);  // the sum of the source's link masses
  EXPECT_GT(d.com_height, 1.5 * 0.56);
  const ModelPtr m = load_model(kDir + "h1_2_like.xml");
  ASSERT_TRUE(m);
  // torque_limit 0 in import.yaml: each leg servo takes its URDF joint's effort.
  const auto limit = [&](const char* a) {
    return m->actuator_forcerange[2 * mj_name2id(m.get(), mjOBJ_ACTUATOR, a) + 1];
  };
  EXPECT_DOUBLE_EQ(limit("l_knee"), 300.0);
  EXPECT_DOUBLE_EQ(limit("r_hip_pitch"), 200.0);
  EXPECT_DOUBLE_EQ(limit("l_ankle_pitch"), 60.0);
  EXPECT_DOUBLE_EQ(limit("r_ankle_roll"), 40.0);
  // `cpwalk robot check` of the import (the committed model is the same): nothing looks wrong.
  const mujoco::RobotCheck c =
      mujoco::check_robot(fs::path(reimported().model_path).parent_path().string());
  EXPECT_TRUE(c.warnings.empty()) << mujoco::format_check(c);
}

// The derived controller settings load as a scenario: the default yaw-rate limit, which 0.8 s
// steps of at most 0.17 rad cannot reach, is lowered to max_turn / step_duration.
TEST(RobotH12Like, DerivedControllerYamlLoadsWithReachableVelocityLimits) {
  const Scenario sc = load_scenario_file(reimported().controller_path);
  const WalkingControllerSettings& c = sc.controller;
  const VelocityLimits def;
  EXPECT_LT(c.velocity_limits.wz, def.wz);
  EXPECT_LE(c.velocity_limits.wz * c.step_duration, c.step_bounds.max_turn + 1e-12);
  EXPECT_GT((c.velocity_limits.wz + 0.01) * c.step_duration, c.step_bounds.max_turn);
  EXPECT_DOUBLE_EQ(c.velocity_limits.vx, def.vx);  // reachable: kept
  EXPECT_DOUBLE_EQ(c.velocity_limits.vy, def.vy);
  EXPECT_EQ(reimported().derived.velocity_limits.wz, c.velocity_limits.wz);
}

// The walking settings are controller.yaml with only the documented overrides (README.md
// "Overrides", overrides.yaml): step_duration, step_bounds.sole_clearance and
// velocity_limits.vx.
TEST(RobotH12Like, WalkingSettingsAreTheDerivedOnesWithTheOverride) {
  const WalkingControllerSettings derived = load_scenario_file(kDir + "controller.yaml").controller;
  WalkingControllerSettings walking = walking_base().controller;
  EXPECT_DOUBLE_EQ(walking.step_duration, 0.5);
  EXPECT_DOUBLE_EQ(walking.step_bounds.sole_clearance, 0.03);
  EXPECT_DOUBLE_EQ(walking.velocity_limits.vx, 0.5);
  walking.step_duration = derived.step_duration;
  walking.step_bounds.sole_clearance = derived.step_bounds.sole_clearance;
  walking.velocity_limits.vx = derived.velocity_limits.vx;
  EXPECT_EQ(walking, derived);
}

// Standing, stepping in place, Table I scaled, turning in place and the four shipped pushes
// scaled to its capturability bound run for every shipped robot
// (tests/mujoco/test_shipped_robots.cpp, models/robots.yaml).

}  // namespace
