// WholeBodyIk's structured path (docs/ik.md, "Speed": the inlined body kinematics, the CoM
// Jacobian per dof, the task blocks' supports, the fixed-size solves) against independent
// oracles on every shipped robot: body_kinematics / com_positions against MuJoCo's
// mj_kinematics / mj_comPos, and one IK iteration against the formulation written out densely
// here on MuJoCo's own functions (mj_jacSubtreeCom, mj_jacSite, mj_jacBody) and a dynamic-size
// LLT, i.e. the IK as it was before the speed-up.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cpwalk/mujoco/fast_kinematics.hpp"
#include "cpwalk/mujoco/whole_body_ik.hpp"
#include "shipped_model.hpp"

namespace {

using cpwalk::MatX;
using cpwalk::Vec3;
using cpwalk::VecX;
using cpwalk::mujoco::IkTargets;
using cpwalk::mujoco::WholeBodyIk;
using cpwalk::mujoco::WholeBodyIkSettings;
using Mat3 = Eigen::Matrix3d;

using cpwalk::mujoco::testing::DataPtr;
using cpwalk::mujoco::testing::ModelPtr;

const char* const kRobots[] = {"icub_like/icub_like.xml", "icub/model.xml",
                               "h1_2_like/h1_2_like.xml"};

ModelPtr load_robot(const std::string& file) {
  const std::string path = std::string(CPWALK_SOURCE_DIR) + "/models/" + file;
  char error[1000] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

WholeBodyIkSettings settings_for(const mjModel* m) {
  WholeBodyIkSettings s;  // as MujocoPlant: the torso-yaw joint only where the model has one
  if (mj_name2id(m, mjOBJ_JOINT, s.torso_yaw_joint.c_str()) < 0) s.torso_yaw_joint.clear();
  s.max_iterations = 1;  // one step: the oracle below is one iteration
  return s;
}

double max_difference(const mjtNum* a, const mjtNum* b, int n) {
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

// ---- the dense reference of one iteration (docs/ik.md, "Tasks" and "Joint limits") ----

Vec3 rotation_error(double yaw, const mjtNum* xmat) {
  const Mat3 r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xmat);
  const Mat3 target = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  Eigen::AngleAxisd aa(Eigen::Quaterniond(target * r.transpose()).normalized());
  if (aa.angle() > M_PI) return -(2 * M_PI - aa.angle()) * aa.axis();
  return aa.angle() * aa.axis();
}

struct Limit {
  int qadr, vadr;
  double lo, hi;
};

std::vector<Limit> limits_of(const mjModel* m, double margin) {
  std::vector<Limit> limits;
  for (int j = 0; j < m->njnt; ++j) {
    if ((m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) || !m->jnt_limited[j])
      continue;
    double lo = m->jnt_range[2 * j] + margin, hi = m->jnt_range[2 * j + 1] - margin;
    if (lo > hi) lo = hi = 0.5 * (m->jnt_range[2 * j] + m->jnt_range[2 * j + 1]);
    limits.push_back({m->jnt_qposadr[j], m->jnt_dofadr[j], lo, hi});
  }
  return limits;
}

void clamp(std::vector<Limit> const& limits, mjtNum* q) {
  for (const Limit& l : limits) q[l.qadr] = std::clamp(q[l.qadr], l.lo, l.hi);
}

// D: 1 on the free joint and the leg joints, upper_body_mobility on the others.
VecX mobility_of(const mjModel* m, const WholeBodyIkSettings& s) {
  VecX mobility = VecX::Constant(m->nv, s.upper_body_mobility);
  mobility.segment<6>(m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, s.free_joint.c_str())]).setOnes();
  for (const std::string& name : s.leg_joints)
    mobility[m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, name.c_str())]] = 1.0;
  return mobility;
}

// A = √W J D and b = √W e at d's configuration (MuJoCo's Jacobians, dense).
void dense_tasks(const mjModel* m, mjData* d, const WholeBodyIk& ik, const IkTargets& t, MatX& a,
                 VecX& b) {
  const WholeBodyIkSettings& s = ik.settings();
  const int pelvis = mj_name2id(m, mjOBJ_BODY, s.pelvis_body.c_str());
  const int ls = mj_name2id(m, mjOBJ_SITE, s.left_sole_site.c_str());
  const int rs = mj_name2id(m, mjOBJ_SITE, s.right_sole_site.c_str());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jp(3, m->nv), jr(3, m->nv),
      j(18, m->nv);
  mj_jacSubtreeCom(m, d, jp.data(), pelvis);
  j.middleRows<3>(0) = jp;
  mj_jacSite(m, d, jp.data(), jr.data(), ls);
  j.middleRows<3>(3) = jp, j.middleRows<3>(6) = jr;
  mj_jacSite(m, d, jp.data(), jr.data(), rs);
  j.middleRows<3>(9) = jp, j.middleRows<3>(12) = jr;
  mj_jacBody(m, d, jp.data(), jr.data(), pelvis);
  j.middleRows<3>(15) = jr;
  VecX e(18), w(18);
  e << t.com - Vec3::Map(d->subtree_com + 3 * pelvis),
      t.left_sole.position - Vec3::Map(d->site_xpos + 3 * ls),
      rotation_error(t.left_sole.yaw, d->site_xmat + 9 * ls),
      t.right_sole.position - Vec3::Map(d->site_xpos + 3 * rs),
      rotation_error(t.right_sole.yaw, d->site_xmat + 9 * rs),
      rotation_error(t.pelvis_yaw, d->xmat + 9 * pelvis);
  const double wp = s.foot_position_weight, wr = s.foot_orientation_weight;
  w << VecX::Constant(3, s.com_weight), VecX::Constant(3, wp), VecX::Constant(3, wr),
      VecX::Constant(3, wp), VecX::Constant(3, wr), VecX::Constant(3, s.pelvis_orientation_weight);
  w = w.cwiseSqrt();
  a = w.asDiagonal() * j * mobility_of(m, s).asDiagonal();
  b = w.cwiseProduct(e);
}

// One iteration from `seed` (the posture target without a trunk-yaw target): the qpos after it.
VecX dense_step(const mjModel* m, const WholeBodyIk& ik, const IkTargets& t, const VecX& seed) {
  const WholeBodyIkSettings& s = ik.settings();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const std::vector<Limit> limits = limits_of(m, s.joint_limit_margin);
  std::copy(seed.data(), seed.data() + m->nq, d->qpos);
  mj_normalizeQuat(m, d->qpos);
  clamp(limits, d->qpos);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  MatX a;
  VecX b;
  dense_tasks(m, d, ik, t, a, b);
  const VecX mobility = mobility_of(m, s);
  const double lambda2 = s.damping * s.damping + s.damping_error_gain * b.squaredNorm();
  VecX posture(m->nv);
  posture.setZero();
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE) {
      const int qa = m->jnt_qposadr[j];
      posture[m->jnt_dofadr[j]] = std::clamp(s.posture_weight * (ik.posture()[qa] - d->qpos[qa]),
                                             -s.posture_max_step, s.posture_max_step);
    }
  std::vector<char> locked(m->nv, 0);
  VecX fixed = VecX::Zero(m->nv), rhs = b, dq;
  const MatX eye = MatX::Identity(18, 18);
  for (int pass = 0; pass < 6; ++pass) {
    const MatX gram = a * a.transpose();
    dq = mobility.cwiseProduct(a.transpose() * (gram + lambda2 * eye).llt().solve(rhs)) + fixed;
    VecX p = posture.cwiseQuotient(mobility);
    for (int v = 0; v < m->nv; ++v)
      if (locked[v]) p[v] = 0;
    dq += mobility.cwiseProduct(p - a.transpose() * (gram + 1e-10 * eye).llt().solve(a * p));
    bool newly = false;
    for (const Limit& l : limits) {
      const double q = d->qpos[l.qadr];
      if (locked[l.vadr] || (q + dq[l.vadr] >= l.lo && q + dq[l.vadr] <= l.hi)) continue;
      locked[l.vadr] = 1, newly = true;
      fixed[l.vadr] = (q + dq[l.vadr] < l.lo ? l.lo : l.hi) - q;
      rhs -= a.col(l.vadr) * (fixed[l.vadr] / mobility[l.vadr]);
      a.col(l.vadr).setZero();
    }
    if (!newly) break;
  }
  const double largest = dq.cwiseAbs().maxCoeff();
  if (largest > s.max_step) dq *= s.max_step / largest;
  mj_integratePos(m, d->qpos, dq.data(), 1.0);
  mj_normalizeQuat(m, d->qpos);
  clamp(limits, d->qpos);
  return VecX::Map(d->qpos, m->nq);
}

}  // namespace

// body_kinematics and com_positions against mj_kinematics and mj_comPos on random configurations
// of every body of every shipped robot (every site kept).
TEST(WholeBodyIkReference, FastKinematicsMatchMujoco) {
  for (const char* robot : kRobots) {
    ModelPtr m = load_robot(robot);
    ASSERT_TRUE(m);
    DataPtr full(mj_makeData(m.get())), fast(mj_makeData(m.get()));
    std::vector<mjtNum> mass(m->nbody);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0;
    for (int trial = 0; trial < 30; ++trial) {
      for (int i = 0; i < m->nq; ++i) full->qpos[i] = m->qpos0[i] + 0.5 * u(rng);
      mj_normalizeQuat(m.get(), full->qpos);
      std::copy(full->qpos, full->qpos + m->nq, fast->qpos);
      mj_kinematics(m.get(), full.get());
      mj_comPos(m.get(), full.get());
      ASSERT_TRUE(cpwalk::mujoco::body_kinematics(m.get(), fast.get()));
      cpwalk::mujoco::com_positions(m.get(), fast.get(), mass.data());
      const int nb = m->nbody, nj = m->njnt;
      for (double e : {max_difference(full->xpos, fast->xpos, 3 * nb),
                       max_difference(full->xquat, fast->xquat, 4 * nb),
                       max_difference(full->xmat, fast->xmat, 9 * nb),
                       max_difference(full->xipos, fast->xipos, 3 * nb),
                       max_difference(full->xanchor, fast->xanchor, 3 * nj),
                       max_difference(full->xaxis, fast->xaxis, 3 * nj),
                       max_difference(full->site_xpos, fast->site_xpos, 3 * m->nsite),
                       max_difference(full->site_xmat, fast->site_xmat, 9 * m->nsite),
                       max_difference(full->subtree_com, fast->subtree_com, 3 * nb),
                       max_difference(full->cdof, fast->cdof, 6 * m->nv)})
        worst = std::max(worst, e);
    }
    std::cout << "[fast kinematics] " << robot << ": worst difference " << worst << "\n";
    EXPECT_LT(worst, 1e-12) << robot;
  }
}

// One IK iteration (max_iterations 1) from random seeds towards random targets, joints pushed
// onto their limits included: the same qpos as the dense formulation, to rounding (≤ 3e-12 rad
// from seeds near the posture; up to 3e-9 from the far ones, whose locked joints leave A Aᵀ + εI,
// ε = 1e-10, ill-conditioned; a wrong support or scaling moves the step by 1e-3 or more).
TEST(WholeBodyIkReference, OneIterationIsTheDenseFormulation) {
  for (const char* robot : kRobots) {
    ModelPtr m = load_robot(robot);
    ASSERT_TRUE(m);
    WholeBodyIk ik(m.get(), settings_for(m.get()));
    const IkTargets home = ik.forward(ik.posture().data());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst = 0;
    int with_limits = 0;
    for (int trial = 0; trial < 40; ++trial) {
      VecX seed = ik.posture();  // every other seed far out: joints clamped onto their limits
      const double spread = trial % 2 == 0 ? 0.4 : 2.0;
      for (int j = 0; j < m->njnt; ++j)
        if (m->jnt_type[j] == mjJNT_HINGE) seed[m->jnt_qposadr[j]] += spread * u(rng);
      IkTargets t = home;
      t.com += 0.05 * Vec3(u(rng), u(rng), u(rng));
      t.left_sole.position += 0.08 * Vec3(u(rng), u(rng), u(rng));
      t.right_sole.position += 0.08 * Vec3(u(rng), u(rng), u(rng));
      t.left_sole.yaw += 0.3 * u(rng), t.right_sole.yaw += 0.3 * u(rng);
      t.pelvis_yaw += 0.3 * u(rng);
      const VecX reference = dense_step(m.get(), ik, t, seed);
      const auto& r = ik.solve(t, seed.data());
      ASSERT_EQ(r.iterations, 1) << robot << " trial " << trial;
      if (r.joints_at_limit > 0) ++with_limits;
      worst = std::max(worst, (r.qpos - reference).cwiseAbs().maxCoeff());
    }
    std::cout << "[dense reference] " << robot << ": worst qpos difference " << worst << ", "
              << with_limits << " of 40 steps with joints on a limit\n";
    EXPECT_LT(worst, 1e-7) << robot;
    EXPECT_GT(with_limits, 0) << robot << ": the lock passes were not exercised";
  }
}
