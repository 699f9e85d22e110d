// The standing keyframe `walk_ready` of an imported robot: pelvis upright, feet flat with the sole
// sites on the floor, the CoM above the soles' midpoint at the height of the knee bend (or the
// configured height). Generalises models/icub_like/solve_keyframe.cpp to any pitch-axis signs.

#include <algorithm>
#include <cmath>
#include <string>

#include "cpwalk/core/check.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco::import_detail {

namespace {

std::string field_of(char side, int i) {
  return std::string(side == 'l' ? "left_leg." : "right_leg.") + kLegRoles[i];
}

// The standing problem: the pitch joints of both legs and their axes' world y components.
struct Stance {
  const mjModel* m;
  mjData* d;
  std::vector<double> base;  // qpos with the posture, legs straight
  int pitch[2][3];           // qpos address of hip pitch, knee, ankle pitch (left, right)
  double axis_y[2][3];       // world y component of their axes at qpos0 (±1)
  int sole[2];               // sole sites
  int pelvis;
};

double clamp_to_range(const mjModel* m, int j, double v) {
  return m->jnt_limited[j] ? std::clamp(v, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]) : v;
}

bool is_leg_joint(const RobotImportSettings& c, const std::string& name) {
  for (int k = 0; k < 6; ++k)
    if (name == leg_joint_name('l', k) || name == leg_joint_name('r', k) ||
        name == leg_joints(c.left_leg)[k] || name == leg_joints(c.right_leg)[k])
      return true;
  return false;
}

// Joints other than the legs: 0 (clamped to the range), then the config's posture.
void set_posture(Stance& s, const RobotImportSettings& c) {
  const mjModel* m = s.m;
  s.base.assign(m->qpos0, m->qpos0 + m->nq);
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_HINGE) s.base[m->jnt_qposadr[j]] = clamp_to_range(m, j, 0.0);
  for (std::size_t i = 0; i < c.posture.size(); ++i) {
    const std::string f = "posture[" + std::to_string(i) + "].joint";
    const std::string name = c.posture[i].joint == c.torso_yaw ? "torso_yaw" : c.posture[i].joint;
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0) fail_field(f, "\"" + c.posture[i].joint + "\"", "a joint of the source model");
    if (is_leg_joint(c, c.posture[i].joint) || is_leg_joint(c, name))
      fail_field(f, "\"" + c.posture[i].joint + "\"", "a joint that is not a leg joint");
    if (clamp_to_range(m, j, c.posture[i].value) != c.posture[i].value)
      fail_field("posture[" + std::to_string(i) + "].value", format_number(c.posture[i].value),
                 "a value within the joint's range");
    s.base[m->jnt_qposadr[j]] = c.posture[i].value;
  }
}

void find_pitch_axes(Stance& s) {
  const mjModel* m = s.m;
  std::copy(s.base.begin(), s.base.end(), s.d->qpos);
  mj_kinematics(m, s.d);
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 3; ++k) {
      const int role = k == 0 ? 0 : k + 2;  // hip_pitch, knee, ankle_pitch
      const char c = side ? 'r' : 'l';
      const int j = mj_name2id(m, mjOBJ_JOINT, leg_joint_name(c, role).c_str());
      const double ay = s.d->xaxis[3 * j + 1];
      if (std::abs(ay) < 0.99)
        fail_field(field_of(c, role), "a joint with axis y component " + format_number(ay),
                   "a pitch joint: its axis along the lateral (y) axis with every joint at 0");
      s.pitch[side][k] = m->jnt_qposadr[j];
      s.axis_y[side][k] = ay > 0 ? 1.0 : -1.0;
    }
}

// The pose for a knee bend b and a hip pitch h (rotations about the world's y; the knee's b > 0
// moves the ankle back, the ankle's makes the foot flat), pelvis placed so that the soles'
// midpoint is at the origin; returns the CoM's x.
double place(Stance& s, double b, double h) {
  const mjModel* m = s.m;
  mjData* d = s.d;
  std::copy(s.base.begin(), s.base.end(), d->qpos);
  for (int side = 0; side < 2; ++side) {
    const double world[3] = {h, b, -h - b};
    for (int k = 0; k < 3; ++k) d->qpos[s.pitch[side][k]] = world[k] * s.axis_y[side][k];
  }
  d->qpos[0] = d->qpos[1] = 0.0;
  d->qpos[2] = 1.0;
  mj_kinematics(m, d);
  double mid[3];
  for (int i = 0; i < 3; ++i)
    mid[i] = 0.5 * (d->site_xpos[3 * s.sole[0] + i] + d->site_xpos[3 * s.sole[1] + i]);
  d->qpos[0] = -mid[0];
  d->qpos[1] = -mid[1];
  d->qpos[2] = 1.0 - mid[2];
  mj_fwdPosition(m, d);
  return d->subtree_com[3 * s.pelvis];
}

// The hip pitch that puts the CoM above the soles' midpoint (Newton's method); returns the CoM z.
double balance(Stance& s, double b, double& h) {
  for (int it = 0; it < 50; ++it) {
    const double f = place(s, b, h), e = 1e-7;
    if (std::abs(f) < 1e-10) break;
    const double df = (place(s, b, h + e) - f) / e;
    if (!(std::abs(df) > 1e-9)) break;
    h -= f / df;
  }
  place(s, b, h);
  return s.d->subtree_com[3 * s.pelvis + 2];
}

double knee_bend_for_height(Stance& s, double target, double max_bend, double& h) {
  const double straight = balance(s, 0.0, h);
  if (!(target < straight))
    fail_field("com_height", format_number(target),
               "less than " + format_number(std::round(straight * 1e4) / 1e4) +
                   " m, the CoM height with straight legs (the legs cannot reach higher)");
  double lo = 0.0, hi = max_bend;
  if (balance(s, hi, h) > target)
    fail_field("com_height", format_number(target),
               "at least the CoM height at the knee's largest bend");
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (balance(s, mid, h) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The knee's largest bend allowed by its range (in the bending direction), at most 2 rad.
double max_knee_bend(const Stance& s) {
  double bend = 2.0;
  for (int side = 0; side < 2; ++side) {
    const int j = mj_name2id(s.m, mjOBJ_JOINT, leg_joint_name(side ? 'r' : 'l', 3).c_str());
    if (!s.m->jnt_limited[j]) continue;
    const double* r = s.m->jnt_range + 2 * j;
    bend = std::min(bend, s.axis_y[side][1] > 0 ? r[1] : -r[0]);
  }
  if (!(bend > 0.0))
    fail_field("left_leg.knee", "a knee whose range does not bend it",
               "a range that lets the knee bend (the ankle moving back)");
  return bend;
}

void check_ranges(const Stance& s) {
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 3; ++k) {
      const int role = k == 0 ? 0 : k + 2;
      const char c = side ? 'r' : 'l';
      const int j = mj_name2id(s.m, mjOBJ_JOINT, leg_joint_name(c, role).c_str());
      const double q = s.d->qpos[s.pitch[side][k]];
      if (clamp_to_range(s.m, j, q) != q)
        fail_field(field_of(c, role), "needs " + format_number(q) + " rad standing",
                   "a range containing the standing pose (try another knee_bend or com_height)");
    }
}

}  // namespace

StandingPose solve_standing(const mjModel* m, const RobotImportSettings& c) {
  Stance s{m,
           mj_makeData(m),
           {},
           {},
           {},
           {mj_name2id(m, mjOBJ_SITE, "l_sole"), mj_name2id(m, mjOBJ_SITE, "r_sole")},
           mj_name2id(m, mjOBJ_BODY, "pelvis")};
  StandingPose pose;
  try {
    set_posture(s, c);
    find_pitch_axes(s);
    const double max_bend = max_knee_bend(s);
    double h = 0.0;
    pose.knee_bend = c.com_height > 0.0 ? knee_bend_for_height(s, c.com_height, max_bend, h)
                                        : std::min(c.knee_bend, max_bend);
    if (c.com_height <= 0.0 && c.knee_bend > max_bend)
      fail_field("knee_bend", format_number(c.knee_bend),
                 "at most " + format_number(max_bend) + " rad (the knee's range)");
    pose.com_height = balance(s, pose.knee_bend, h);
    check_ranges(s);
  } catch (...) {
    mj_deleteData(s.d);
    throw;
  }
  pose.qpos.assign(s.d->qpos, s.d->qpos + m->nq);
  for (int a = 0; a < m->nu; ++a)
    pose.ctrl.push_back(s.d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]]);
  mj_deleteData(s.d);
  return pose;
}

}  // namespace cpwalk::mujoco::import_detail
