#include "cpwalk/mujoco/state_estimator.hpp"

#include <algorithm>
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

StateEstimator::StateEstimator(const mjModel* m, const StateEstimatorSettings& s)
    : m_(m), s_(s), foot_wrench_(m, s.foot_wrench) {
  s.estimation.validate();
  lsite_ = require_id(m, mjOBJ_SITE, s.left_sole_site, "left_sole_site");
  rsite_ = require_id(m, mjOBJ_SITE, s.right_sole_site, "right_sole_site");
  lgeom_ = require_id(m, mjOBJ_GEOM, s.left_sole_geom, "left_sole_geom");
  rgeom_ = require_id(m, mjOBJ_GEOM, s.right_sole_geom, "right_sole_geom");
  floor_ = require_id(m, mjOBJ_GEOM, s.floor_geom, "floor_geom");
  imu_site_ = require_id(m, mjOBJ_SITE, s.imu_site, "imu_site");
  root_ = require_id(m, mjOBJ_BODY, s.root_body, "root_body");
  const int qs = require_id(m, mjOBJ_SENSOR, s.imu_quat_sensor, "imu_quat_sensor");
  const int gs = require_id(m, mjOBJ_SENSOR, s.imu_gyro_sensor, "imu_gyro_sensor");
  const int as = require_id(m, mjOBJ_SENSOR, s.imu_acc_sensor, "imu_acc_sensor");
  quat_adr_ = m->sensor_adr[qs];
  gyro_adr_ = m->sensor_adr[gs];
  acc_adr_ = m->sensor_adr[as];
  lbody_ = m->site_bodyid[lsite_];
  rbody_ = m->site_bodyid[rsite_];
  if (m->njnt < 1 || m->jnt_type[0] != mjJNT_FREE || m->jnt_bodyid[0] != root_)
    fail_field("root joint", "joint 0", "a free joint on the root body");
  d_ = mj_makeData(m);
  kin_m_ = kinematic_view(m, std::max({lsite_, rsite_, imu_site_}) + 1);
  com_jac_ = SubtreeComJacobian(m, root_);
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
  for (Anchor& a : feet_) a = Anchor{};
  Anchor& a = feet_[left ? 0 : 1];
  a.on = true;
  a.position = Vec3(ground_pose.x, ground_pose.y, 0.0);
  a.yaw = ground_pose.yaw;
  a.loaded_for = s_.estimation.trust_time;  // the initial anchor is trusted
  started_ = false;
  have_rel_ = false;
}

void StateEstimator::reanchor(bool left) {
  if (s_.estimation.fused) return;  // the soles' loads anchor them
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

Vec3 StateEstimator::site_position(int site) const {
  return Vec3(d_->site_xpos[3 * site], d_->site_xpos[3 * site + 1], d_->site_xpos[3 * site + 2]);
}

void StateEstimator::load_kinematics(const mjData* sim, const FootWrenches& fw, mjtNum* w_pelvis) {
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
  mj_kinematics(&kin_m_, d_);
  if (s_.estimation.tilt_from_soles) level_on_soles(fw, sim->time);
  mj_comPos(&kin_m_, d_);
  // Angular velocity: the gyro measures in the IMU site frame; the free joint's angular velocity
  // is in the pelvis frame: ω_pelvis = R_site_local · ω_site.
  mjtNum Rl[9], w_site[3];
  mju_quat2Mat(Rl, m_->site_quat + 4 * imu_site_);
  std::memcpy(w_site, sim->sensordata + gyro_adr_, sizeof w_site);
  mju_mulMatVec(w_pelvis, Rl, w_site, 3, 3);
  d_->qvel[0] = d_->qvel[1] = d_->qvel[2] = 0.0;
  for (int k = 0; k < 3; ++k) d_->qvel[3 + k] = w_pelvis[k];
}

// A sole lies flat on the floor: loaded above anchor_force and, with the fused method, trusted
// (loaded for trust_time without a break) and not settling.
bool StateEstimator::flat_sole(int i, double force) const {
  const StateEstimationSettings& e = s_.estimation;
  if (force <= e.anchor_force) return false;
  if (!e.fused) return true;
  const Anchor& a = feet_[i];
  return a.on && !a.settling && a.loaded_for >= e.trust_time;
}

void StateEstimator::level_on_soles(const FootWrenches& fw, double time) {
  // The flat soles' normals in the world by the IMU's orientation, weighted by their loads
  // (f − the release force); they lie flat, so the IMU's tilt error is the rotation from that
  // normal to the vertical, r (a rotation vector with a horizontal axis: no yaw). Its low-pass
  // b ← b + α (r − b), α = dt / (τ + dt) (α = 1 at τ = 0 and at the first reading), is applied to
  // every reading, q ← exp(b) ⊗ q, and held while no sole is flat.
  const StateEstimationSettings& e = s_.estimation;
  const double f[2] = {fw.left.normal_force, fw.right.normal_force};
  const int sites[2] = {lsite_, rsite_};
  Vec3 n = Vec3::Zero();
  for (int i = 0; i < 2; ++i) {
    if (!flat_sole(i, f[i])) continue;
    const mjtNum* R = d_->site_xmat + 9 * sites[i];
    n += (f[i] - e.release_force) * Vec3(R[2], R[5], R[8]);  // the sole's z axis
  }
  if (n.norm() >= 1e-9) {
    n.normalize();
    const Vec3 axis = n.cross(Vec3::UnitZ());  // |axis| = sin(angle)
    const double s = axis.norm();
    const Vec3 r = s < 1e-12 ? Vec3::Zero() : Vec3(axis * (std::atan2(s, n.z()) / s));
    const double dt = std::max(0.0, time - tilt_time_);
    const double alpha =
        !tilt_started_ || e.tilt_time_constant <= 0.0 ? 1.0 : dt / (e.tilt_time_constant + dt);
    tilt_correction_ += alpha * (r - tilt_correction_);
    tilt_started_ = true;
  }
  tilt_time_ = time;
  const double angle = tilt_correction_.norm();
  if (angle < 1e-12) return;
  mjtNum qc[4] = {std::cos(angle / 2), 0, 0, 0}, q[4];
  for (int k = 0; k < 3; ++k) qc[1 + k] = std::sin(angle / 2) * tilt_correction_(k) / angle;
  mju_mulQuat(q, qc, d_->qpos + 3);
  mju_normalize4(q);
  std::memcpy(d_->qpos + 3, q, sizeof q);
  mj_kinematics(&kin_m_, d_);
}

void StateEstimator::anchored_base() {
  const int nv = m_->nv;
  // Anchor: the stance sole at its ground pose (x, y, z = 0).
  const int as = anchor_left_ ? lsite_ : rsite_;
  const Vec3 shift(anchor_.x - d_->site_xpos[3 * as], anchor_.y - d_->site_xpos[3 * as + 1],
                   -d_->site_xpos[3 * as + 2]);
  for (int k = 0; k < 3; ++k) d_->qpos[k] = shift(k);
  mj_kinematics(&kin_m_, d_);
  mj_comPos(&kin_m_, d_);
  // Base linear velocity from the still stance sole: the free joint's linear dofs enter the
  // sole's translational Jacobian as the identity, so v = −J_sole[:, 3:] q̇[3:].
  mj_jacSite(m_, d_, jac_, nullptr, as);
  for (int r = 0; r < 3; ++r) {
    double v = 0.0;
    for (int c = 3; c < nv; ++c) v += jac_[r * nv + c] * d_->qvel[c];
    d_->qvel[r] = -v;
  }
  state_.left_weight = anchor_left_ ? 1.0 : 0.0;
  state_.right_weight = 1.0 - state_.left_weight;
}

void StateEstimator::update_anchors(const FootWrenches& fw, double dt) {
  // d_ holds the kinematics with the base at the origin: base_ + site position = the sole's
  // estimated world position. A sole is anchored at it (on the floor, z = 0) once loaded.
  const StateEstimationSettings& e = s_.estimation;
  const int sites[2] = {lsite_, rsite_};
  const double f[2] = {fw.left.normal_force, fw.right.normal_force};
  for (int i = 0; i < 2; ++i) {
    Anchor& a = feet_[i];
    if (!a.on && f[i] > e.anchor_force) {
      a.on = true;
      a.settling = e.settle_speed > 0.0 && feet_[1 - i].on;
      a.position = base_ + site_position(sites[i]);
      a.position.z() = 0.0;
      a.yaw = yaw_of(d_->site_xmat + 9 * sites[i]);
    } else if (a.on && f[i] < e.release_force) {
      a.on = a.settling = false;
    }
  }
  if (e.settle_speed > 0.0) settle_anchors(f, dt);
  if (e.trust_time > 0.0) follow_untrusted(f, dt);
  for (int i = 0; i < 2; ++i) {
    const Anchor& a = feet_[i];
    const bool trusted = a.loaded_for >= e.trust_time;
    feet_[i].weight = a.on && !a.settling && trusted ? std::max(0.0, f[i] - e.release_force) : 0.0;
  }
}

void StateEstimator::follow(int i) {
  const int site = i == 0 ? lsite_ : rsite_;
  Anchor& a = feet_[i];
  a.position = base_ + site_position(site);
  a.position.z() = 0.0;
  a.yaw = yaw_of(d_->site_xmat + 9 * site);
}

void StateEstimator::follow_untrusted(const double f[2], double dt) {
  // A sole is trusted once it has carried more than anchor_force for trust_time without a
  // break (a landing sole bounces and slides under its first load: docs/stabilizer.md, "The
  // stance sole's motion under its anchor"); until then it is followed, weight 0.
  for (int i = 0; i < 2; ++i) {
    Anchor& a = feet_[i];
    a.loaded_for = a.on && f[i] > s_.estimation.anchor_force ? a.loaded_for + dt : 0.0;
    if (a.on && a.loaded_for < s_.estimation.trust_time) follow(i);
  }
}

void StateEstimator::settle_anchors(const double f[2], double dt) {
  // Two loaded soles that move against each other (by the kinematics alone): the lighter one is
  // the one moving (a landing sole that still slides or settles, a leaving one that rolls off):
  // it is followed, placed where the other one puts it, with weight 0, until they are still
  // against each other (docs/stabilizer.md, "Anchors that wait for the landing sole to settle").
  const Vec3 rel = site_position(lsite_) - site_position(rsite_);
  const bool both = feet_[0].on && feet_[1].on;
  if (both && have_rel_ && dt > 0.0) {
    const bool moving = (rel - rel_prev_).norm() > s_.estimation.settle_speed * dt;
    const int lighter = f[0] < f[1] ? 0 : 1;
    if (moving && !feet_[1 - lighter].settling) feet_[lighter].settling = true;
    if (!moving) feet_[0].settling = feet_[1].settling = false;
  } else if (!both) {
    feet_[0].settling = feet_[1].settling = false;
  }
  rel_prev_ = rel;
  have_rel_ = true;
  for (int i = 0; i < 2; ++i)
    if (feet_[i].settling) follow(i);
}

Vec3 StateEstimator::odometry_velocity(const FootWrenches& fw) {
  // Each loaded sole still at its measured CoP (clamped to the sole box, the site at its centre):
  // v_base = −J_point[:, 3:] q̇[3:]; the loads weigh the soles.
  const int nv = m_->nv;
  const int sites[2] = {lsite_, rsite_}, bodies[2] = {lbody_, rbody_}, geoms[2] = {lgeom_, rgeom_};
  const FootWrench* w[2] = {&fw.left, &fw.right};
  Vec3 v = Vec3::Zero();
  double wsum = 0.0;
  for (int i = 0; i < 2; ++i) {
    if (feet_[i].weight <= 0.0) continue;
    const mjtNum* R = d_->site_xmat + 9 * sites[i];
    Vec2 c = Vec2::Zero();
    if (s_.estimation.still_at_cop && w[i]->local_cop.allFinite()) {
      const mjtNum* hs = m_->geom_size + 3 * geoms[i];
      c = Vec2(std::clamp(w[i]->local_cop.x(), -hs[0], hs[0]),
               std::clamp(w[i]->local_cop.y(), -hs[1], hs[1]));
    }
    mjtNum p[3];
    for (int r = 0; r < 3; ++r)
      p[r] = d_->site_xpos[3 * sites[i] + r] + R[3 * r] * c.x() + R[3 * r + 1] * c.y();
    mj_jac(m_, d_, jac_, nullptr, p, bodies[i]);
    for (int r = 0; r < 3; ++r) {
      double vr = 0.0;
      for (int col = 3; col < nv; ++col) vr += jac_[r * nv + col] * d_->qvel[col];
      v(r) -= feet_[i].weight * vr;
    }
    wsum += feet_[i].weight;
  }
  return wsum > 0.0 ? Vec3(v / wsum) : Vec3::Zero();
}

void StateEstimator::fuse_accelerometer(const mjData* sim, const Vec3& v_odo, bool have_odo) {
  // Complementary filter at the IMU site: its velocity integrates the accelerometer (specific
  // force in the site frame, rotated to the world, plus gravity) and is pulled towards the
  // odometry's velocity of the site with the time constant τ. The base gets the same correction
  // (a translation of every point's velocity).
  const int nv = m_->nv;
  const double tau = s_.estimation.velocity_time_constant;
  if (tau <= 0.0) {
    const Vec3 v = have_odo ? v_odo : Vec3(d_->qvel[0], d_->qvel[1], d_->qvel[2]);
    for (int r = 0; r < 3; ++r) d_->qvel[r] = v(r);
    return;
  }
  for (int r = 0; r < 3; ++r) d_->qvel[r] = v_odo(r);
  mj_jacSite(m_, d_, jac_, nullptr, imu_site_);
  Vec3 v_site = Vec3::Zero();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < nv; ++c) v_site(r) += jac_[r * nv + c] * d_->qvel[c];
  const double dt = started_ ? std::max(0.0, sim->time - last_time_) : 0.0;
  if (!started_) {
    imu_velocity_ = v_site;
  } else {
    const mjtNum* R = d_->site_xmat + 9 * imu_site_;
    const mjtNum* f = sim->sensordata + acc_adr_;
    for (int r = 0; r < 3; ++r)
      imu_velocity_(r) +=
          dt * (R[3 * r] * f[0] + R[3 * r + 1] * f[1] + R[3 * r + 2] * f[2] + m_->opt.gravity[r]);
    if (have_odo) imu_velocity_ += (dt / (tau + dt)) * (v_site - imu_velocity_);
  }
  for (int r = 0; r < 3; ++r) d_->qvel[r] = v_odo(r) + imu_velocity_(r) - v_site(r);
}

Vec3 StateEstimator::anchored_base_position(double dt) const {
  Vec3 p = Vec3::Zero();
  double wsum = 0.0;
  for (int i = 0; i < 2; ++i) {
    if (feet_[i].weight <= 0.0) continue;
    p += feet_[i].weight * (feet_[i].position - site_position(i == 0 ? lsite_ : rsite_));
    wsum += feet_[i].weight;
  }
  // No sole loaded (lifted, flight): dead reckoning on the last velocity.
  return wsum > 0.0 ? Vec3(p / wsum) : Vec3(base_ + dt * base_velocity_);
}

void StateEstimator::fused_base(const mjData* sim, const FootWrenches& fw) {
  const double dt = started_ ? std::max(0.0, sim->time - last_time_) : 0.0;
  if (!started_) {  // the initial anchor (set_anchor) places the base
    const int i = anchor_left_ ? 0 : 1;
    base_ = feet_[i].position - site_position(i == 0 ? lsite_ : rsite_);
  }
  // The base of this instant from the soles anchored so far (a sole anchored now is placed from
  // it, not from the previous physics step's base, which lags the pelvis by its motion in dt).
  const double w_before = feet_[0].weight + feet_[1].weight;
  // trust_time: with no trusted sole the base is dead-reckoned once, before the soles it places.
  const bool trust = s_.estimation.trust_time > 0.0;
  if (started_ && (w_before > 0.0 || trust)) base_ = anchored_base_position(dt);
  update_anchors(fw, dt);
  if (!trust || feet_[0].weight + feet_[1].weight > 0.0) base_ = anchored_base_position(dt);
  const double wsum = feet_[0].weight + feet_[1].weight;
  for (int k = 0; k < 3; ++k) d_->qpos[k] = base_(k);
  mj_kinematics(&kin_m_, d_);
  mj_comPos(&kin_m_, d_);
  for (int k = 0; k < 3; ++k) d_->qvel[k] = base_velocity_(k);
  fuse_accelerometer(sim, odometry_velocity(fw), wsum > 0.0);
  base_velocity_ = Vec3(d_->qvel[0], d_->qvel[1], d_->qvel[2]);
  state_.left_weight = wsum > 0.0 ? feet_[0].weight / wsum : 0.0;
  state_.right_weight = wsum > 0.0 ? feet_[1].weight / wsum : 0.0;
  last_time_ = sim->time;
  started_ = true;
}

void StateEstimator::com_and_feet(const mjtNum* w_pelvis) {
  const int nv = m_->nv;
  com_jac_.compute(m_, d_, jac_);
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
  if (!s_.estimation.fused) {
    (anchor_left_ ? st.left_foot : st.right_foot) = anchor_;
    return;
  }
  // Fused: an anchored sole is where it was anchored.
  if (feet_[0].on) st.left_foot = Pose2{feet_[0].position.x(), feet_[0].position.y(), feet_[0].yaw};
  if (feet_[1].on)
    st.right_foot = Pose2{feet_[1].position.x(), feet_[1].position.y(), feet_[1].yaw};
}

const EstimatedState& StateEstimator::update(const mjData* sim) {
  mjtNum w_pelvis[3];
  // The soles' wrenches, once: the tilt from the soles and the fused base read them.
  const bool need_wrench = s_.estimation.fused || s_.estimation.tilt_from_soles;
  const FootWrenches fw = need_wrench ? foot_wrench_.measure(sim) : FootWrenches{};
  load_kinematics(sim, fw, w_pelvis);
  if (s_.estimation.fused)
    fused_base(sim, fw);
  else
    anchored_base();
  com_and_feet(w_pelvis);
  // Contacts and the measured ZMP.
  EstimatedState& st = state_;
  st.left = foot_contact(sim, lgeom_);
  st.right = foot_contact(sim, rgeom_);
  const double ftot = st.left.normal_force + st.right.normal_force;
  st.zmp_valid = ftot > s_.contact_threshold;
  if (ftot > 1e-9)
    st.zmp = (st.left.normal_force * st.left.cop + st.right.normal_force * st.right.cop) / ftot;
  return st;
}

}  // namespace cpwalk::mujoco
