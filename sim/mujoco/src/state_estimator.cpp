#include "cpwalk/mujoco/state_estimator.hpp"

#include <cmath>
#include <cstring>

#include "cpwalk/core/check.hpp"

namespace cpwalk::mujoco {

namespace {
int require_id(const mjModel* m, int type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) fail_field(what, "\"" + name + "\"", "a name that exists in the robot model");
  return id;
}
double yaw_of(const mjtNum* R) { return std::atan2(R[3], R[0]); }  // row-major xmat
}  // namespace

StateEstimator::StateEstimator(const mjModel* m, const StateEstimatorSettings& s) : m_(m), s_(s) {
  lsite_ = require_id(m, mjOBJ_SITE, s.left_sole_site, "left_sole_site");
  rsite_ = require_id(m, mjOBJ_SITE, s.right_sole_site, "right_sole_site");
  lgeom_ = require_id(m, mjOBJ_GEOM, s.left_sole_geom, "left_sole_geom");
  rgeom_ = require_id(m, mjOBJ_GEOM, s.right_sole_geom, "right_sole_geom");
  floor_ = require_id(m, mjOBJ_GEOM, s.floor_geom, "floor_geom");
  imu_site_ = require_id(m, mjOBJ_SITE, s.imu_site, "imu_site");
  root_ = require_id(m, mjOBJ_BODY, s.root_body, "root_body");
  const int qs = require_id(m, mjOBJ_SENSOR, s.imu_quat_sensor, "imu_quat_sensor");
  const int gs = require_id(m, mjOBJ_SENSOR, s.imu_gyro_sensor, "imu_gyro_sensor");
  quat_adr_ = m->sensor_adr[qs];
  gyro_adr_ = m->sensor_adr[gs];
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE || m->jnt_bodyid[0] != root_)
    fail_field("root joint", "joint 0", "a free joint on the root body");
  d_ = mj_makeData(m);
  jac_ = new mjtNum[3 * m->nv];
  jacr_ = new mjtNum[3 * m->nv];
}

StateEstimator::~StateEstimator() {
  mj_deleteData(d_);
  delete[] jac_;
  delete[] jacr_;
}

void StateEstimator::set_anchor(bool left, const Pose2& ground_pose) {
  anchor_left_ = left;
  anchor_ = ground_pose;
}

void StateEstimator::reanchor(bool left) {
  set_anchor(left, left ? state_.left_foot : state_.right_foot);
}

FootContact StateEstimator::foot_contact(const mjData* sim, int geom) const {
  FootContact fc;
  Vec2 moment = Vec2::Zero();
  mjtNum f6[6];
  for (int i = 0; i < sim->ncon; ++i) {
    const mjContact& c = sim->contact[i];
    if (!((c.geom1 == geom && c.geom2 == floor_) || (c.geom2 == geom && c.geom1 == floor_)))
      continue;
    mj_contactForce(m_, sim, i, f6);
    const double fn = f6[0] * c.frame[2];  // normal force, vertical component (flat floor)
    const double fz = std::abs(fn);
    fc.normal_force += fz;
    moment += fz * Vec2(c.pos[0], c.pos[1]);
  }
  if (fc.normal_force > 1e-9) fc.cop = moment / fc.normal_force;
  fc.in_contact = fc.normal_force > s_.contact_threshold;
  return fc;
}

const EstimatedState& StateEstimator::update(const mjData* sim) {
  const int nq = m_->nq, nv = m_->nv;
  // Joint encoders: every joint after the free joint.
  std::memcpy(d_->qpos + 7, sim->qpos + 7, sizeof(mjtNum) * (nq - 7));
  std::memcpy(d_->qvel + 6, sim->qvel + 6, sizeof(mjtNum) * (nv - 6));
  // Pelvis orientation from the IMU site's orientation: q_pelvis = q_site ⊗ q_site_local⁻¹.
  mjtNum qs_inv[4], qp[4];
  mju_negQuat(qs_inv, m_->site_quat + 4 * imu_site_);
  mju_mulQuat(qp, sim->sensordata + quat_adr_, qs_inv);
  mju_normalize4(qp);
  d_->qpos[0] = d_->qpos[1] = d_->qpos[2] = 0.0;
  std::memcpy(d_->qpos + 3, qp, sizeof(mjtNum) * 4);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  // Anchor: the stance sole at its ground pose (x, y, z = 0).
  const int as = anchor_left_ ? lsite_ : rsite_;
  const Vec3 shift(anchor_.x - d_->site_xpos[3 * as], anchor_.y - d_->site_xpos[3 * as + 1],
                   -d_->site_xpos[3 * as + 2]);
  for (int k = 0; k < 3; ++k) d_->qpos[k] = shift(k);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  // Angular velocity: the gyro measures in the IMU site frame; the free joint's angular velocity
  // is in the pelvis frame: ω_pelvis = R_site_local · ω_site.
  mjtNum Rl[9], w_site[3], w_pelvis[3];
  mju_quat2Mat(Rl, m_->site_quat + 4 * imu_site_);
  std::memcpy(w_site, sim->sensordata + gyro_adr_, sizeof w_site);
  mju_mulMatVec(w_pelvis, Rl, w_site, 3, 3);
  d_->qvel[0] = d_->qvel[1] = d_->qvel[2] = 0.0;
  for (int k = 0; k < 3; ++k) d_->qvel[3 + k] = w_pelvis[k];
  // Base linear velocity from the still stance sole: the free joint's linear dofs enter the
  // sole's translational Jacobian as the identity, so v = −J_sole[:, 3:] q̇[3:].
  mj_jacSite(m_, d_, jac_, nullptr, as);
  for (int r = 0; r < 3; ++r) {
    double v = 0.0;
    for (int c = 3; c < nv; ++c) v += jac_[r * nv + c] * d_->qvel[c];
    d_->qvel[r] = -v;
  }
  // CoM and its velocity.
  mj_jacSubtreeCom(m_, d_, jac_, root_);
  EstimatedState& st = state_;
  for (int r = 0; r < 3; ++r) {
    st.com(r) = d_->subtree_com[3 * root_ + r];
    double v = 0.0;
    for (int c = 0; c < nv; ++c) v += jac_[r * nv + c] * d_->qvel[c];
    st.com_velocity(r) = v;
  }
  // Yaw and yaw rate of the pelvis (world frame rate: R_pelvis ω_pelvis).
  const mjtNum* Rp = d_->xmat + 9 * root_;
  st.yaw = yaw_of(Rp);
  st.yaw_rate = Rp[6] * w_pelvis[0] + Rp[7] * w_pelvis[1] + Rp[8] * w_pelvis[2];
  st.pelvis_position = Vec3(d_->xpos[3 * root_], d_->xpos[3 * root_ + 1], d_->xpos[3 * root_ + 2]);
  auto pose = [&](int site) {
    return Pose2{d_->site_xpos[3 * site], d_->site_xpos[3 * site + 1],
                 yaw_of(d_->site_xmat + 9 * site)};
  };
  st.left_foot = pose(lsite_);
  st.right_foot = pose(rsite_);
  st.left_foot_z = d_->site_xpos[3 * lsite_ + 2];
  st.right_foot_z = d_->site_xpos[3 * rsite_ + 2];
  if (anchor_left_)
    st.left_foot = anchor_;
  else
    st.right_foot = anchor_;
  // Contacts and the measured ZMP.
  st.left = foot_contact(sim, lgeom_);
  st.right = foot_contact(sim, rgeom_);
  const double ftot = st.left.normal_force + st.right.normal_force;
  st.zmp_valid = ftot > s_.contact_threshold;
  if (ftot > 1e-9)
    st.zmp = (st.left.normal_force * st.left.cop + st.right.normal_force * st.right.cop) / ftot;
  return st;
}

}  // namespace cpwalk::mujoco
