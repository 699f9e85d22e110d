// The second robot of issue 19: models/h1_2_like, a 67 kg, 1.8 m humanoid with the Unitree H1_2's
// kinematics, masses and torque limits (models/h1_2_like/README.md), imported from its URDF by
// `cpwalk robot import`. A re-import reproduces the committed model and settings; the derived
// controller settings load; with them and the model's two overrides (step_duration, lateral
// speed limit; models/h1_2_like/sweep.yaml) it survives pushes scaled to its free-timing
// capturability bound (README.md, "Measured"); it stands, steps, walks Table I and turns in
// tests/mujoco/test_shipped_robots.cpp, as every shipped robot.

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "../scenario/run_checks.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/robot_import.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;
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

// The shipped walking settings: the sweep file's scenario (controller.yaml + the overrides).
Scenario walking_base() {
  Scenario sc = load_sweep_settings_file(kDir + "sweep.yaml").base;
  sc.mujoco.model = kDir + "h1_2_like.xml";
  return sc;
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

// sweep.yaml's scenario, the one the walking tests use, is controller.yaml with only the
// documented overrides (README.md "Overrides"): step_duration and velocity_limits.vy.
TEST(RobotH12Like, WalkingSettingsAreTheDerivedOnesWithTheTwoOverrides) {
  const WalkingControllerSettings derived = load_scenario_file(kDir + "controller.yaml").controller;
  WalkingControllerSettings walking = walking_base().controller;
  EXPECT_DOUBLE_EQ(walking.step_duration, 0.5);
  EXPECT_DOUBLE_EQ(walking.velocity_limits.vy, 0.09);
  walking.step_duration = derived.step_duration;
  walking.velocity_limits.vy = derived.velocity_limits.vy;
  EXPECT_EQ(walking, derived);
}

// ---------------------------------------------------------------- walking with the derived
// settings

RunLog run(Scenario sc, double duration) {
  sc.duration = duration;
  return mujoco::run_scenario_mujoco(sc);
}

// Standing, stepping in place, Table I scaled and turning in place run for every shipped robot
// (tests/mujoco/test_shipped_robots.cpp, models/robots.yaml).

// The four shipped pushes (8, 6, 3, 3 N·s forward, backward, left, right on icub_like) scaled to
// this robot's free-timing LIPM capturability bound in each direction in the middle of a
// right-foot single support (README.md "Pushes": x2.02 forward and backward, x1.14 left, x2.98
// right): 16.2, 12.1, 3.4 and 8.9 N·s. Each is survived, a planned landing moves toward it (the
// 3.4 N·s one, 0.05 m/s, is absorbed by the CoP), and the robot steps in place again.
TEST(RobotH12Like, SurvivesPushesScaledToItsCapturabilityBound) {
  Scenario calm = walking_base();
  const RunLog ref = run(calm, 8.0);
  ASSERT_FALSE(ref.fallen);
  const double t = 3.225;  // the 0.05 s push centred in step 6's single support (3.0-3.5 s)
  for (const Vec2 j : {Vec2(16.2, 0.0), Vec2(-12.1, 0.0), Vec2(0.0, 3.4), Vec2(0.0, -8.9)}) {
    Scenario sc = calm;
    sc.pushes = {Push{t, {j.x(), j.y(), 0.0}, 0.05}};
    const RunLog log = run(sc, 8.0);
    ASSERT_FALSE(log.fallen) << j.transpose() << " N*s: fell at " << log.fall_time;
    const SegmentError end = tracking_error(log, log.duration_s - 3.0, log.duration_s, 0, 0, 0, 0);
    EXPECT_LT(std::hypot(end.vx, end.vy), 0.03) << j.transpose();
    const std::size_t kp = static_cast<std::size_t>(std::lround(t / log.sampling_time));
    const std::size_t n =
        static_cast<std::size_t>(std::lround(log.step_duration / log.sampling_time));
    double shift = 0.0;
    for (std::size_t k = kp; k < kp + 2 * n && k < log.rows() && k < ref.rows(); ++k)
      shift = std::max(shift,
                       j.normalized().dot(Vec2(value(log, k, "next_x") - value(ref, k, "next_x"),
                                               value(log, k, "next_y") - value(ref, k, "next_y"))));
    std::printf("push %g %g N*s: landing shift %g m\n", j.x(), j.y(), shift);
    EXPECT_GT(shift, j.norm() > 6.0 ? 0.01 : 0.0)
        << j.transpose() << ": no footstep moved toward it";
  }
}

}  // namespace
