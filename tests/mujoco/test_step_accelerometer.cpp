// The IMU's accelerometer read over each physics step (mujoco/step_accelerometer.hpp, setting
// mujoco.accelerometer_from_step; docs/stabilizer.md, "The stance sole's motion under its
// anchor"): under the shipped implicit integrator its integral is the simulated velocity of the
// IMU site, MuJoCo's own sensor's is not; clear errors; no allocation.
#include "cpwalk/mujoco/step_accelerometer.hpp"

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <cmath>

#include "../common/allocation_counter.hpp"
#include "cpwalk/core/check.hpp"
#include "shipped_model.hpp"

namespace cpwalk::mujoco {
namespace {

using StepAccelerometerTest = testing::ShippedModelTest;

// The velocity integrated from the reading at `adr` after the step: R f + g, R the site's
// orientation of the step's start (the simulator's stale site_xmat after mj_step).
void integrate(const mjModel* m, const mjData* d, int site, int adr, Vec3* v) {
  const mjtNum* R = d->site_xmat + 9 * site;
  const mjtNum* f = d->sensordata + adr;
  for (int r = 0; r < 3; ++r)
    (*v)(r) += m->opt.timestep *
               (R[3 * r] * f[0] + R[3 * r + 1] * f[1] + R[3 * r + 2] * f[2] + m->opt.gravity[r]);
}

TEST_F(StepAccelerometerTest, ItsIntegralIsTheSimulatedVelocityMujocosSensorsIsNot) {
  ASSERT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  const int site = mj_name2id(m, mjOBJ_SITE, "imu");
  const int adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "imu_acc")];
  ASSERT_EQ(m->site_bodyid[site], m->jnt_bodyid[0]);
  // The IMU site is at the pelvis origin: its world velocity is the free joint's (qvel[0..2]).
  ASSERT_EQ(Vec3(m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2]),
            Vec3::Zero());
  StepAccelerometer acc(m, d, "imu", "imu_acc");
  const Vec3 v0(d->qvel[0], d->qvel[1], d->qvel[2]);
  Vec3 v_step = v0, v_mujoco = v0;
  const int body = mj_name2id(m, mjOBJ_BODY, "chest");
  double worst_step = 0.0, worst_mujoco = 0.0;
  for (int k = 0; k < 600; ++k) {  // a push, and the servos bending the knees
    d->xfrc_applied[6 * body] = k < 100 ? 60.0 : 0.0;
    for (int a = 0; a < m->nu; ++a) d->ctrl[a] += 2e-4 * std::sin(0.01 * k + a);
    mj_step(m, d);
    integrate(m, d, site, adr, &v_mujoco);
    acc.apply(d);
    integrate(m, d, site, adr, &v_step);
    const Vec3 v(d->qvel[0], d->qvel[1], d->qvel[2]);
    worst_step = std::max(worst_step, (v_step - v).norm());
    worst_mujoco = std::max(worst_mujoco, (v_mujoco - v).norm());
  }
  EXPECT_LT(worst_step, 1e-9) << "m/s";
  EXPECT_GT(worst_mujoco, 1e-3) << "m/s: MuJoCo's sensor under the implicit integrator";
}

TEST_F(StepAccelerometerTest, ApplyDoesNotAllocateAndBadNamesAreNamed) {
  StepAccelerometer acc(m, d, "imu", "imu_acc");
  mj_step(m, d);
  const long before = allocation_count();
  acc.apply(d);
  EXPECT_EQ(allocation_count(), before);
  EXPECT_THROW(StepAccelerometer(m, d, "nope", "imu_acc"), ConfigError);
  EXPECT_THROW(StepAccelerometer(m, d, "imu", "nope"), ConfigError);
  EXPECT_THROW(StepAccelerometer(m, d, "l_sole", "imu_acc"), ConfigError);  // not on the root
}

}  // namespace
}  // namespace cpwalk::mujoco
