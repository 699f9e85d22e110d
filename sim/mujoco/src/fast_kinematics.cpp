// Bit-identical shortcuts for kinematic copies (docs/ik.md, "Speed").

#include "cpwalk/mujoco/fast_kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace cpwalk::mujoco {

mjModel kinematic_view(const mjModel* model, int nsite) {
  mjModel view = *model;
  view.ngeom = 0;
  view.nsite = std::clamp(nsite, 0, model->nsite);
  return view;
}

namespace {

// r = a ⊗ b (Hamilton product, w first).
inline void quat_mul(mjtNum* r, const mjtNum* a, const mjtNum* b) {
  const mjtNum w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  const mjtNum x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  const mjtNum y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  const mjtNum z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  r[0] = w, r[1] = x, r[2] = y, r[3] = z;
}

// r = R(q) v, q a unit quaternion: v + 2 q_w (q_v × v) + 2 q_v × (q_v × v).
inline void quat_rotate(mjtNum* r, const mjtNum* v, const mjtNum* q) {
  const mjtNum t[3] = {2 * (q[2] * v[2] - q[3] * v[1]), 2 * (q[3] * v[0] - q[1] * v[2]),
                       2 * (q[1] * v[1] - q[2] * v[0])};
  r[0] = v[0] + q[0] * t[0] + (q[2] * t[2] - q[3] * t[1]);
  r[1] = v[1] + q[0] * t[1] + (q[3] * t[0] - q[1] * t[2]);
  r[2] = v[2] + q[0] * t[2] + (q[1] * t[1] - q[2] * t[0]);
}

// r = m v, m row-major 3 × 3.
inline void mat_rotate(mjtNum* r, const mjtNum* v, const mjtNum* m) {
  r[0] = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
  r[1] = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
  r[2] = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
}

// A joint's motion on the body frame (xpos, xquat) it moves; its xanchor and xaxis.
void joint_motion(const mjModel* m, mjData* d, int j, mjtNum* xpos, mjtNum* xquat) {
  const mjtNum* q = d->qpos + m->jnt_qposadr[j];
  mjtNum* anchor = d->xanchor + 3 * j;
  mjtNum* axis = d->xaxis + 3 * j;
  const int type = m->jnt_type[j];
  if (type == mjJNT_FREE) {
    mju_copy3(xpos, q);
    mju_copy4(xquat, q + 3);
    mju_normalize4(xquat);
    mju_copy3(anchor, xpos);
    mju_copy3(axis, m->jnt_axis + 3 * j);
    return;
  }
  const mjtNum* pos = m->jnt_pos + 3 * j;
  quat_rotate(anchor, pos, xquat);
  mju_addTo3(anchor, xpos);
  quat_rotate(axis, m->jnt_axis + 3 * j, xquat);
  if (type == mjJNT_SLIDE) {
    mju_addToScl3(xpos, axis, q[0] - m->qpos0[m->jnt_qposadr[j]]);
    return;
  }
  mjtNum local[4];
  if (type == mjJNT_BALL) {
    mju_copy4(local, q);
    mju_normalize4(local);
  } else {  // hinge: the rotation by q − q0 about the joint's local axis
    const mjtNum half = 0.5 * (q[0] - m->qpos0[m->jnt_qposadr[j]]);
    const mjtNum s = std::sin(half);
    const mjtNum* a = m->jnt_axis + 3 * j;
    local[0] = std::cos(half), local[1] = a[0] * s, local[2] = a[1] * s, local[3] = a[2] * s;
  }
  quat_mul(xquat, xquat, local);
  mjtNum moved[3];  // the rotation is about the anchor
  quat_rotate(moved, pos, xquat);
  mju_sub3(xpos, anchor, moved);
}

// A dof's motion at the point c (cdof: [angular; linear]); offset = c − anchor, nullptr: slide.
void dof_at(mjtNum* cdof, const mjtNum* axis, const mjtNum* offset) {
  if (offset) {
    mju_copy3(cdof, axis);
    mju_cross(cdof + 3, axis, offset);
  } else {
    mju_zero3(cdof);
    mju_copy3(cdof + 3, axis);
  }
}

// The cdof of joint j (the root's subtree CoM c as the reference point).
void joint_dofs(const mjModel* m, mjData* d, int j) {
  int id = m->jnt_dofadr[j];
  const int body = m->jnt_bodyid[j];
  mjtNum offset[3];
  mju_sub3(offset, d->subtree_com + 3 * m->body_rootid[body], d->xanchor + 3 * j);
  switch (m->jnt_type[j]) {
    case mjJNT_FREE:
      mju_zero(d->cdof + 6 * id, 18);
      for (int i = 0; i < 3; ++i) d->cdof[6 * (id + i) + 3 + i] = 1;
      id += 3;
      [[fallthrough]];
    case mjJNT_BALL:
      for (int i = 0; i < 3; ++i) {
        const mjtNum axis[3] = {d->xmat[9 * body + i], d->xmat[9 * body + i + 3],
                                d->xmat[9 * body + i + 6]};
        dof_at(d->cdof + 6 * (id + i), axis, offset);
      }
      break;
    case mjJNT_SLIDE:
      dof_at(d->cdof + 6 * id, d->xaxis + 3 * j, nullptr);
      break;
    default:  // hinge
      dof_at(d->cdof + 6 * id, d->xaxis + 3 * j, offset);
      break;
  }
}

}  // namespace

bool body_kinematics(const mjModel* m, mjData* d) {
  if (m->nmocap > 0) return false;
  mju_zero3(d->xpos);
  mju_unit4(d->xquat);
  mju_zero(d->xmat, 9);
  d->xmat[0] = d->xmat[4] = d->xmat[8] = 1;
  mju_zero3(d->xipos);
  for (int i = 1; i < m->nbody; ++i) {
    const int parent = m->body_parentid[i];
    mjtNum* xpos = d->xpos + 3 * i;
    mjtNum* xquat = d->xquat + 4 * i;
    mat_rotate(xpos, m->body_pos + 3 * i, d->xmat + 9 * parent);
    mju_addTo3(xpos, d->xpos + 3 * parent);
    quat_mul(xquat, d->xquat + 4 * parent, m->body_quat + 4 * i);
    for (int j = m->body_jntadr[i]; j < m->body_jntadr[i] + m->body_jntnum[i]; ++j)
      joint_motion(m, d, j, xpos, xquat);
    mju_normalize4(xquat);
    mju_quat2Mat(d->xmat + 9 * i, xquat);
    mat_rotate(d->xipos + 3 * i, m->body_ipos + 3 * i, d->xmat + 9 * i);
    mju_addTo3(d->xipos + 3 * i, xpos);
  }
  for (int s = 0; s < m->nsite; ++s) {
    const int b = m->site_bodyid[s];
    mat_rotate(d->site_xpos + 3 * s, m->site_pos + 3 * s, d->xmat + 9 * b);
    mju_addTo3(d->site_xpos + 3 * s, d->xpos + 3 * b);
    mjtNum quat[4];
    quat_mul(quat, d->xquat + 4 * b, m->site_quat + 4 * s);
    mju_quat2Mat(d->site_xmat + 9 * s, quat);
  }
  return true;
}

void com_positions(const mjModel* m, mjData* d, mjtNum* mass) {
  std::fill(mass, mass + m->nbody, 0.0);
  std::fill(d->subtree_com, d->subtree_com + 3 * m->nbody, 0.0);
  // Backwards over the bodies (children after their parents): the mass-weighted sums.
  for (int i = m->nbody - 1; i >= 0; --i) {
    mju_addToScl3(d->subtree_com + 3 * i, d->xipos + 3 * i, m->body_mass[i]);
    mass[i] += m->body_mass[i];
    if (i) {
      mju_addTo3(d->subtree_com + 3 * m->body_parentid[i], d->subtree_com + 3 * i);
      mass[m->body_parentid[i]] += mass[i];
    }
    if (mass[i] < mjMINVAL)
      mju_copy3(d->subtree_com + 3 * i, d->xipos + 3 * i);
    else
      mju_scl3(d->subtree_com + 3 * i, d->subtree_com + 3 * i, 1.0 / mass[i]);
  }
  for (int j = 0; j < m->njnt; ++j) joint_dofs(m, d, j);
}

SubtreeComJacobian::SubtreeComJacobian(const mjModel* m, int body) : body_(body) {
  chain_begin_.push_back(0);
  for (int b = body; b < m->nbody; ++b) {
    int a = b;
    while (a > body) a = m->body_parentid[a];
    if (a != body) continue;  // not in the subtree
    // As mj_jac: the first ancestor (or itself) with dofs; none → a zero Jacobian.
    int moving = b;
    while (moving && !m->body_dofnum[moving]) moving = m->body_parentid[moving];
    if (!moving) continue;
    bodies_.push_back(b);
    for (int i = m->body_dofadr[moving] + m->body_dofnum[moving] - 1; i >= 0;
         i = m->dof_parentid[i])
      chains_.push_back(i);
    chain_begin_.push_back(static_cast<int>(chains_.size()));
  }
}

// mj_jacSubtreeCom: jacp = (Σ_b m_b J_b(xipos_b)) · (1 / subtree mass), J_b of mj_jac
// (cdof_lin + cdof_ang × (point − subtree_com of the root)); each product and sum as MuJoCo's,
// in the same order per entry (the skipped terms are exact zeros added).
void SubtreeComJacobian::compute(const mjModel* m, const mjData* d, mjtNum* jacp) const {
  const int nv = m->nv;
  std::fill(jacp, jacp + 3 * nv, 0.0);
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    const int b = bodies_[k];
    const mjtNum* point = d->xipos + 3 * b;
    const mjtNum* root_com = d->subtree_com + 3 * m->body_rootid[b];
    const mjtNum offset[3] = {point[0] - root_com[0], point[1] - root_com[1],
                              point[2] - root_com[2]};
    const mjtNum mass = m->body_mass[b];
    for (int c = chain_begin_[k]; c < chain_begin_[k + 1]; ++c) {
      const int i = chains_[c];
      const mjtNum* cdof = d->cdof + 6 * i;
      const mjtNum tmp[3] = {cdof[1] * offset[2] - cdof[2] * offset[1],
                             cdof[2] * offset[0] - cdof[0] * offset[2],
                             cdof[0] * offset[1] - cdof[1] * offset[0]};
      for (int r = 0; r < 3; ++r) {
        const mjtNum jac = cdof[3 + r] + tmp[r];
        jacp[i + r * nv] = jacp[i + r * nv] + jac * mass;
      }
    }
  }
  const mjtNum scale = 1 / m->body_subtreemass[body_];
  for (int k = 0; k < 3 * nv; ++k) jacp[k] = jacp[k] * scale;
}

}  // namespace cpwalk::mujoco
