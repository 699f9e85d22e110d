#include "cpwalk/mujoco/step_accelerometer.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk::mujoco {

namespace {
int require_id(const mjModel* m, int type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) fail_field(what, "\"" + name + "\"", "a name that exists in the robot model");
  return id;
}
Mat3 quat_to_mat(const mjtNum* q) {
  mjtNum R[9];
  mju_quat2Mat(R, q);
  Mat3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[3 * r + c];
  return M;
}
}  // namespace

StepAccelerometer::StepAccelerometer(const mjModel* m, const mjData* d, const std::string& site,
                                     const std::string& sensor)
    : m_(m) {
  site_ = require_id(m, mjOBJ_SITE, site, "imu_site");
  acc_adr_ = m->sensor_adr[require_id(m, mjOBJ_SENSOR, sensor, "imu_acc_sensor")];
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE || m->site_bodyid[site_] != m->jnt_bodyid[0])
    fail_field("accelerometer_from_step", "true", "an IMU site on the root body's free joint");
  offset_ = Vec3(m->site_pos[3 * site_], m->site_pos[3 * site_ + 1], m->site_pos[3 * site_ + 2]);
  site_rot_ = quat_to_mat(m->site_quat + 4 * site_);
  v_prev_ = site_velocity(d, &R_prev_);
}

Vec3 StepAccelerometer::site_velocity(const mjData* d, Mat3* R) const {
  // Free joint: qpos = (p, q body→world), qvel = (v world, ω body frame).
  const Mat3 Rb = quat_to_mat(d->qpos + 3);
  const Vec3 w(d->qvel[3], d->qvel[4], d->qvel[5]);
  *R = Rb * site_rot_;
  return Vec3(d->qvel[0], d->qvel[1], d->qvel[2]) + Rb * w.cross(offset_);
}

void StepAccelerometer::apply(mjData* d) {
  Mat3 R;
  const Vec3 v = site_velocity(d, &R);
  const double h = m_->opt.timestep;
  const Vec3 g(m_->opt.gravity[0], m_->opt.gravity[1], m_->opt.gravity[2]);
  const Vec3 f = R_prev_.transpose() * ((v - v_prev_) / h - g);
  for (int k = 0; k < 3; ++k) d->sensordata[acc_adr_ + k] = f(k);
  v_prev_ = v;
  R_prev_ = R;
}

}  // namespace cpwalk::mujoco
