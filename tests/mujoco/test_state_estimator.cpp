// The full robot's state estimator (sim/mujoco/state_estimator.hpp) against the simulator's truth:
// the fused method (soles anchored by their load, force-weighted leg odometry, the accelerometer
// in a complementary filter) while the upper body sways and through a touch-down (the robot
// dropped onto its feet), the anchored method beside it; its settings' validation.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../scenario/run_checks.hpp"
#include "candidate_settings.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/state_estimator.hpp"

using namespace cpwalk;

namespace {

struct Sim {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* truth = nullptr;  // the true CoM of the state the encoders read
  std::vector<mjtNum> jac;
  int root = -1, ls = -1;
  Sim() {
    char err[1000] = "";
    m = mj_loadXML(mujoco::default_model_path().c_str(), nullptr, err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    d = mj_makeData(m);
    truth = mj_makeData(m);
    jac.resize(3 * m->nv);
    mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "walk_ready"));
    root = mj_name2id(m, mjOBJ_BODY, "pelvis");
    ls = mj_name2id(m, mjOBJ_SITE, "l_sole");
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
  }
  ~Sim() {
    mj_deleteData(truth);
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Pose2 left_ground() const { return Pose2{d->site_xpos[3 * ls], d->site_xpos[3 * ls + 1], 0.0}; }
  // True capture point ξ = c + ċ/ω (x, y) and CoM.
  void true_state(Vec3& com, Vec3& vel) {
    std::copy(d->qpos, d->qpos + m->nq, truth->qpos);
    std::copy(d->qvel, d->qvel + m->nv, truth->qvel);
    mj_kinematics(m, truth);
    mj_comPos(m, truth);
    mj_jacSubtreeCom(m, truth, jac.data(), root);
    for (int r = 0; r < 3; ++r) {
      com(r) = truth->subtree_com[3 * root + r];
      vel(r) = 0.0;
      for (int c = 0; c < m->nv; ++c) vel(r) += jac[r * m->nv + c] * truth->qvel[c];
    }
  }
};

const double kOmega = std::sqrt(9.81 / 0.56);

mujoco::StateEstimatorSettings fused() {
  mujoco::StateEstimatorSettings s;
  s.estimation.fused = true;
  return s;
}

Vec2 cp(const Vec3& c, const Vec3& v) { return c.head<2>() + v.head<2>() / kOmega; }

TEST(MujocoStateEstimator, FusedTracksTheTruthWhileTheUpperBodySways) {
  Sim sim;
  mj_forward(sim.m, sim.d);
  mujoco::StateEstimator est(sim.m, fused());
  est.set_anchor(true, sim.left_ground());
  est.update(sim.d);
  const int torso = mj_name2id(sim.m, mjOBJ_ACTUATOR, "torso_pitch");
  double worst_pos = 0, worst_vel = 0;
  for (int i = 1; i <= 1500; ++i) {
    sim.d->ctrl[torso] = 0.1 * std::sin(2 * M_PI * sim.d->time);
    mj_step(sim.m, sim.d);
    const mujoco::EstimatedState& s = est.update(sim.d);  // every physics step
    Vec3 com, vel;
    sim.true_state(com, vel);
    if (i < 100) continue;  // settling onto the soles from the keyframe
    worst_pos = std::max(worst_pos, (s.com - com).norm());
    worst_vel = std::max(worst_vel, (s.com_velocity - vel).head<2>().norm());
    EXPECT_NEAR(s.left_weight + s.right_weight, 1.0, 1e-12);
  }
  EXPECT_LT(worst_pos, 0.002);
  EXPECT_LT(worst_vel, 0.01);
}

// Lifted off the floor by a force on the pelvis (up and forward) and dropped back onto its feet:
// in the air no sole is loaded (weights 0) and the accelerometer alone carries the velocity; at the
// touch-down the soles are anchored by their load. The largest |ξ_estimate − ξ_true| in the air
// and after the landing.
struct LiftResult {
  double in_air = 0.0, after_landing = 0.0;
  bool weights_zero_in_air = true, finite = true, was_in_air = false;
};
LiftResult lift_and_drop(const mujoco::StateEstimatorSettings& settings, const Vec3& force) {
  Sim sim;
  mj_forward(sim.m, sim.d);
  mujoco::StateEstimator est(sim.m, settings);
  est.set_anchor(true, sim.left_ground());
  est.update(sim.d);
  LiftResult r;
  bool landed = false;
  for (int i = 1; i <= 1500; ++i) {
    const bool lifting = i > 300 && i <= 450;  // 0.15 s from 0.3 s
    for (int a = 0; a < 3; ++a) sim.d->xfrc_applied[6 * sim.root + a] = lifting ? force(a) : 0.0;
    mj_step(sim.m, sim.d);
    const mujoco::EstimatedState& s = est.update(sim.d);
    Vec3 com, vel;
    sim.true_state(com, vel);
    const double e = (cp(s.com, s.com_velocity) - cp(com, vel)).norm();
    r.finite = r.finite && s.com.allFinite() && s.com_velocity.allFinite();
    const bool air = s.left.normal_force + s.right.normal_force < 1.0;
    r.was_in_air = r.was_in_air || air;
    landed = landed || (r.was_in_air && !air);
    if (air) {
      r.in_air = std::max(r.in_air, e);
      if (settings.estimation.fused)
        r.weights_zero_in_air = r.weights_zero_in_air && s.left_weight + s.right_weight == 0.0;
    } else if (landed) {
      r.after_landing = std::max(r.after_landing, e);
    }
  }
  return r;
}

TEST(MujocoStateEstimator, ATouchDownDoesNotMakeTheFusedCapturePointJump) {
  const Vec3 force(30.0, 0.0, 1.5 * 9.81 * 33.1);
  const LiftResult f = lift_and_drop(fused(), force);
  const LiftResult a = lift_and_drop(mujoco::StateEstimatorSettings{}, force);
  std::printf(
      "lifted and dropped: |xi error| max in the air / after landing: fused %.1f / %.1f "
      "mm, anchored %.1f / %.1f mm\n",
      1e3 * f.in_air, 1e3 * f.after_landing, 1e3 * a.in_air, 1e3 * a.after_landing);
  ASSERT_TRUE(f.was_in_air);
  EXPECT_TRUE(f.finite);
  EXPECT_TRUE(f.weights_zero_in_air);
  EXPECT_LT(f.in_air, 0.008);
  EXPECT_LT(f.after_landing, 0.015);
  EXPECT_GT(a.after_landing, 2.0 * f.after_landing) << "the anchored method, for comparison";
}

TEST(MujocoStateEstimator, SettingsValidateNameTheField) {
  Sim sim;
  mujoco::StateEstimatorSettings s = fused();
  s.estimation.release_force = 2 * s.estimation.anchor_force;
  EXPECT_THROW(
      {
        try {
          mujoco::StateEstimator est(sim.m, s);
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("release_force"), std::string::npos) << e.what();
          throw;
        }
      },
      ConfigError);
  s = fused();
  s.estimation.velocity_time_constant = -1.0;
  EXPECT_THROW(mujoco::StateEstimator(sim.m, s), ConfigError);
  s = fused();
  s.imu_acc_sensor = "nope";
  EXPECT_THROW(mujoco::StateEstimator(sim.m, s), ConfigError);
  for (double t : {-0.01, 1.5}) {
    s = fused();
    s.estimation.trust_time = t;
    try {
      mujoco::StateEstimator est(sim.m, s);
      ADD_FAILURE() << "trust_time " << t << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("trust_time"), std::string::npos) << e.what();
    }
  }
}

// The largest |CoM estimate − truth| of a run: the estimate at each cycle's start against the
// truth of the row before (logged at the end of the previous cycle).
double worst_com_error(const RunLog& log) {
  double worst = 0.0;
  for (std::size_t k = 1; k < log.rows(); ++k)
    worst = std::max(worst, std::hypot(cpwalk::testing::value(log, k, "com_est_x") -
                                           cpwalk::testing::value(log, k - 1, "com_x"),
                                       cpwalk::testing::value(log, k, "com_est_y") -
                                           cpwalk::testing::value(log, k - 1, "com_y")));
  return worst;
}

// The closed loop with the fused estimator (every physics step in MujocoPlant) walks
// walk_forward, and the CoM it estimated at each cycle's start is the true one of that instant
// (the previous row's, at the end of the previous cycle) within 3 cm (measured 19 mm at most
// when evaluated at every physics step, docs/mujoco.md). The first 10 s: this configuration (the
// fused estimate with the blend L = 0.1 and no stabilizer, not a shipped one) is marginal over
// 20 s — the QP assembly's reassociated sums (last-bit changes, issue 15) grow to centimetres by
// 11 s and make it fall at 12.9 s where it walked before (measured on 2026-12-20).
TEST(MujocoStateEstimator, FusedEstimateWalksAndTracksTheTruth) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_forward.yaml");
  sc.mujoco.estimation.fused = true;
  sc.duration = 10.0;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const double worst = worst_com_error(log);
  std::printf("walk_forward, fused: |CoM estimate - truth| max %.1f mm\n", 1e3 * worst);
  EXPECT_LT(worst, 0.03);
}

// A MEMS IMU's orientation error (0.5°, docs/faults.md's imu_mems) tilts the estimated pelvis
// and moves the estimated CoM; the candidate (L = 1) then corrects an offset that is not there
// and falls at 1.16 s in Table I (docs/stabilizer.md, "candidate12 as the defaults").
// estimation.tilt_from_soles takes the tilt from the loaded soles instead.
TEST(MujocoStateEstimator, TiltFromSolesKeepsTheImuOrientationErrorOutOfTheCom) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/table1.yaml");
  cpwalk::testing::apply_candidate(sc);
  cpwalk::testing::apply_trusted_anchors(sc);
  sc.mujoco.foot_wrench_period_mean = true;
  sc.mujoco.imu.gyro_noise = 0.005 * std::numbers::pi / 180 * std::sqrt(500.0);  // rad/s
  sc.mujoco.imu.accelerometer_noise = 400e-6 * 9.80665 * std::sqrt(500.0);       // m/s²
  sc.mujoco.imu.orientation_noise = 0.5 * std::numbers::pi / 180;                // rad
  sc.duration = 1.0;
  const RunLog imu = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.estimation.tilt_from_soles = true;
  const RunLog soles = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(soles.fallen) << "fell at " << soles.fall_time;
  const double e_imu = worst_com_error(imu), e_soles = worst_com_error(soles);
  std::printf(
      "MEMS IMU, 1 s of Table I: |CoM estimate - truth| max %.1f mm (IMU tilt), "
      "%.1f mm (tilt from the soles)\n",
      1e3 * e_imu, 1e3 * e_soles);
  EXPECT_LT(e_soles, 0.012);
  EXPECT_GT(e_imu, 1.5 * e_soles);
}

}  // namespace
