// The ground's wrench on the soles from the ankle F/T sensors (foot_wrench.hpp).
#include "cpwalk/mujoco/foot_wrench.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk::mujoco {

namespace {

int require_id(const mjModel* m, int type, const std::string& name, const char* field) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw ConfigError(std::string("FootWrenchSettings::") + field + " = \"" + name +
                      "\": expected a name that exists in the robot model");
  return id;
}

Vec3 vec3(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

FootWrenchEstimator::FootWrenchEstimator(const mjModel* model, const FootWrenchSettings& s)
    : m_(model), s_(s) {
  if (m_ == nullptr) throw ConfigError("FootWrenchEstimator: model = null: expected an mjModel");
  const std::string* bodies[2] = {&s.left_foot_body, &s.right_foot_body};
  const std::string* forces[2] = {&s.left_force_sensor, &s.right_force_sensor};
  const std::string* torques[2] = {&s.left_torque_sensor, &s.right_torque_sensor};
  const char* body_field[2] = {"left_foot_body", "right_foot_body"};
  const char* force_field[2] = {"left_force_sensor", "right_force_sensor"};
  const char* torque_field[2] = {"left_torque_sensor", "right_torque_sensor"};
  for (int i = 0; i < 2; ++i) {
    Foot& foot = feet_[i];
    foot.body = require_id(m_, mjOBJ_BODY, *bodies[i], body_field[i]);
    const int fs = require_id(m_, mjOBJ_SENSOR, *forces[i], force_field[i]);
    const int ts = require_id(m_, mjOBJ_SENSOR, *torques[i], torque_field[i]);
    if (m_->sensor_type[fs] != mjSENS_FORCE || m_->sensor_type[ts] != mjSENS_TORQUE)
      throw ConfigError(std::string("FootWrenchSettings::") + force_field[i] + "/" +
                        torque_field[i] + ": expected a force and a torque sensor");
    foot.site = m_->sensor_objid[fs];
    if (m_->sensor_objid[ts] != foot.site || m_->site_bodyid[foot.site] != foot.body)
      throw ConfigError(std::string("FootWrenchSettings::") + force_field[i] +
                        ": the force and torque sensors must share one site on the foot body \"" +
                        *bodies[i] + "\"");
    foot.force_adr = m_->sensor_adr[fs];
    foot.torque_adr = m_->sensor_adr[ts];
  }
}

FootWrench FootWrenchEstimator::measure_foot(const mjData* d, const Foot& f) const {
  FootWrench w;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->site_xmat +
                                                                           9 * f.site);
  const Vec3 f_sensor = rot * vec3(d->sensordata + f.force_adr);
  const Vec3 t_sensor = rot * vec3(d->sensordata + f.torque_adr);
  w.force = -f_sensor;
  w.torque = -t_sensor;
  if (s_.compensate_foot_inertia) {
    mjtNum acc[6];
    mj_objectAcceleration(m_, d, mjOBJ_BODY, f.body, acc, 0);  // at the CoM, world axes
    const Vec3 inertial = m_->body_mass[f.body] * Vec3(acc[3], acc[4], acc[5]);
    w.force += inertial;
    w.torque += (vec3(d->xipos + 3 * f.body) - vec3(d->site_xpos + 3 * f.site)).cross(inertial);
  }
  w.local_force = rot.transpose() * w.force;
  w.local_torque = rot.transpose() * w.torque;
  w.normal_force = w.local_force.z();
  if (w.normal_force > s_.min_normal_force) {
    w.local_cop = Vec2(-w.local_torque.y(), w.local_torque.x()) / w.normal_force;
    const Vec3 cop =
        vec3(d->site_xpos + 3 * f.site) + rot * Vec3(w.local_cop.x(), w.local_cop.y(), 0.0);
    w.cop = cop.head<2>();
  }
  return w;
}

FootWrenches FootWrenchEstimator::measure(const mjData* d) const {
  return {measure_foot(d, feet_[0]), measure_foot(d, feet_[1])};
}

FootWrenchMean::FootWrenchMean(double min_normal_force) : min_normal_force_(min_normal_force) {}

void FootWrenchMean::reset() {
  sums_[0] = sums_[1] = Sums{};
  n_ = 0;
}

void FootWrenchMean::add_to(Sums& s, const FootWrench& w) {
  s.force += w.force;
  s.torque += w.torque;
  s.local_force += w.local_force;
  s.local_torque += w.local_torque;
  if (w.cop.allFinite()) {
    s.fz_cop += w.normal_force * w.cop;
    s.fz_with_cop += w.normal_force;
  }
}

void FootWrenchMean::add(const FootWrenches& w) {
  add_to(sums_[0], w.left);
  add_to(sums_[1], w.right);
  ++n_;
}

FootWrench FootWrenchMean::mean_of(const Sums& s) const {
  FootWrench w;
  if (n_ == 0) return w;
  const double k = 1.0 / n_;
  w.force = k * s.force;
  w.torque = k * s.torque;
  w.local_force = k * s.local_force;
  w.local_torque = k * s.local_torque;
  w.normal_force = w.local_force.z();
  if (w.normal_force > min_normal_force_) {
    w.local_cop = Vec2(-w.local_torque.y(), w.local_torque.x()) / w.normal_force;
    if (s.fz_with_cop > 0.0) w.cop = s.fz_cop / s.fz_with_cop;
  }
  return w;
}

FootWrenches FootWrenchMean::mean() const { return {mean_of(sums_[0]), mean_of(sums_[1])}; }

}  // namespace cpwalk::mujoco
