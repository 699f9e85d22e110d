// The external wrench on the hands from the wrist sensors (hand_wrench.hpp).
#include "cpwalk/mujoco/hand_wrench.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk::mujoco {

namespace {

int require_id(const mjModel* m, int type, const std::string& name, const char* field) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw ConfigError(std::string("HandWrenchSettings::") + field + " = \"" + name +
                      "\": expected a name that exists in the robot model");
  return id;
}

}  // namespace

HandWrenchEstimator::HandWrenchEstimator(const mjModel* model, const HandWrenchSettings& s)
    : m_(model) {
  const std::string* bodies[2] = {&s.left_hand_body, &s.right_hand_body};
  const std::string* forces[2] = {&s.left_force_sensor, &s.right_force_sensor};
  const std::string* torques[2] = {&s.left_torque_sensor, &s.right_torque_sensor};
  const char* body_field[2] = {"left_hand_body", "right_hand_body"};
  const char* force_field[2] = {"left_force_sensor", "right_force_sensor"};
  const char* torque_field[2] = {"left_torque_sensor", "right_torque_sensor"};
  for (int h = 0; h < 2; ++h) {
    Hand& hand = hands_[h];
    hand.body = require_id(m_, mjOBJ_BODY, *bodies[h], body_field[h]);
    const int fs = require_id(m_, mjOBJ_SENSOR, *forces[h], force_field[h]);
    const int ts = require_id(m_, mjOBJ_SENSOR, *torques[h], torque_field[h]);
    if (m_->sensor_type[fs] != mjSENS_FORCE || m_->sensor_type[ts] != mjSENS_TORQUE)
      throw ConfigError(std::string("HandWrenchSettings::") + force_field[h] + "/" +
                        torque_field[h] + ": expected a force and a torque sensor");
    hand.site = m_->sensor_objid[fs];
    if (m_->sensor_objid[ts] != hand.site || m_->site_bodyid[hand.site] != hand.body)
      throw ConfigError(std::string("HandWrenchSettings::") + force_field[h] +
                        ": the force and torque sensors must share one site on the hand body \"" +
                        *bodies[h] + "\"");
    hand.force_adr = m_->sensor_adr[fs];
    hand.torque_adr = m_->sensor_adr[ts];
  }
  root_ = require_id(m_, mjOBJ_BODY, s.root_body, "root_body");
}

HandWrench HandWrenchEstimator::measure(const mjData* d) const {
  HandWrench w;
  const Vec3 root(d->xpos[3 * root_], d->xpos[3 * root_ + 1], d->xpos[3 * root_ + 2]);
  for (const Hand& h : hands_) {
    mjtNum fw[3], tw[3], acc[6];
    mju_mulMatVec(fw, d->site_xmat + 9 * h.site, d->sensordata + h.force_adr, 3, 3);
    mju_mulMatVec(tw, d->site_xmat + 9 * h.site, d->sensordata + h.torque_adr, 3, 3);
    mj_objectAcceleration(m_, d, mjOBJ_BODY, h.body, acc, 0);  // at the CoM, world axes
    const double mass = m_->body_mass[h.body];
    const Vec3 f_sensor(fw[0], fw[1], fw[2]);
    const Vec3 f_ext = mass * Vec3(acc[3], acc[4], acc[5]) - f_sensor;
    const Vec3 com(d->xipos[3 * h.body], d->xipos[3 * h.body + 1], d->xipos[3 * h.body + 2]);
    const Vec3 site(d->site_xpos[3 * h.site], d->site_xpos[3 * h.site + 1],
                    d->site_xpos[3 * h.site + 2]);
    const Vec3 tau_ext = -Vec3(tw[0], tw[1], tw[2]) - (site - com).cross(f_sensor);
    w.force += f_ext;
    w.vertical_moment += tau_ext.z() + (com - root).cross(f_ext).z();
  }
  return w;
}

}  // namespace cpwalk::mujoco
