// The controller's settings derived from an imported model (docs/porting.md, "Derived
// settings"): each from the model's geometry, mass and the pendulum's time constant.

#include <algorithm>
#include <cmath>
#include <string>

#include "cpwalk/core/check.hpp"
#include "cpwalk/mujoco/robot_import.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco {

using import_detail::leg_joint_name;

namespace {

// v rounded to a multiple of 1/per (division by an integer: 0.5709, not 0.5709000000000001).
double round_to(double v, double per) { return std::round(v * per) / per; }

int id_of(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0)
    fail_field("model", "\"" + name + "\" missing", "cpwalk's names (docs/robot_model.md)");
  return id;
}

// The sole box's extent in its site's frame: the polygon, counter-clockwise.
std::vector<Vec2> sole_polygon(const mjModel* m, const mjData* d) {
  const int g = id_of(m, mjOBJ_GEOM, "l_sole_geom"), s = id_of(m, mjOBJ_SITE, "l_sole");
  const double *G = d->geom_xmat + 9 * g, *S = d->site_xmat + 9 * s;
  double half[2] = {0, 0}, centre[2] = {0, 0};
  for (int a = 0; a < 2; ++a)
    for (int k = 0; k < 3; ++k) {
      double c = 0;  // (S^T G)[a][k]: the box axis k along the site's axis a
      for (int i = 0; i < 3; ++i) c += S[3 * i + a] * G[3 * i + k];
      half[a] += std::abs(c) * m->geom_size[3 * g + k];
      centre[a] += S[3 * k + a] * (d->geom_xpos[3 * g + k] - d->site_xpos[3 * s + k]);
    }
  auto r = [](double v) { return round_to(v, 1e6); };
  const double x0 = r(centre[0] - half[0]), x1 = r(centre[0] + half[0]);
  const double y0 = r(centre[1] - half[1]), y1 = r(centre[1] + half[1]);
  return {{x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
}

double sole_z(const mjModel* m, const mjData* d) {
  return 0.5 * (d->site_xpos[3 * id_of(m, mjOBJ_SITE, "l_sole") + 2] +
                d->site_xpos[3 * id_of(m, mjOBJ_SITE, "r_sole") + 2]);
}

// Mean over both legs of the hip pitch axis's height above the sole.
double hip_above_sole(const mjModel* m, const mjData* d) {
  double h = 0;
  for (char side : {'l', 'r'}) {
    const int j = id_of(m, mjOBJ_JOINT, leg_joint_name(side, 0));
    const int s = id_of(m, mjOBJ_SITE, std::string(1, side) + "_sole");
    h += 0.5 * (d->xanchor[3 * j + 2] - d->site_xpos[3 * s + 2]);
  }
  return h;
}

// Leg length and CoM height with the keyframe's posture but straight legs.
void straight_legs(const mjModel* m, mjData* d, DerivedSettings& out) {
  for (char side : {'l', 'r'})
    for (int i = 0; i < 6; ++i)
      d->qpos[m->jnt_qposadr[id_of(m, mjOBJ_JOINT, leg_joint_name(side, i))]] = 0.0;
  mj_fwdPosition(m, d);
  out.leg_length = hip_above_sole(m, d);
  out.straight_com_height = d->subtree_com[3 * id_of(m, mjOBJ_BODY, "pelvis") + 2] - sole_z(m, d);
}

void derive_gait(const mjModel* m, DerivedSettings& out) {
  const RobotDescription& r = out.robot;
  out.omega = std::sqrt(r.gravity / r.com_height);
  const double tau = 1.0 / out.omega;
  out.sampling_time = std::max(0.01, round_to(tau / 6.0, 100));
  out.step_duration = std::max(2.0, std::round(2.7 * tau / out.sampling_time)) * out.sampling_time;
  StepBounds& b = out.step_bounds;
  b.max_forward = b.max_backward = std::max(0.01, round_to(2.0 * out.reach * 2.0 / 3.0, 100));
  b.min_width = round_to(r.foot_separation + 0.005, 1000);
  b.max_width = round_to(r.foot_separation + 0.45 * out.reach, 200);
  const int yaw = id_of(m, mjOBJ_JOINT, leg_joint_name('l', 2));
  const double* range = m->jnt_range + 2 * yaw;
  b.max_turn = m->jnt_limited[yaw]
                   ? std::min(0.55, round_to(0.4 * std::min(-range[0], range[1]), 100))
                   : 0.55;
}

// The default velocity limits, lowered where the derived step bounds cannot reach them (the
// validation of WalkingControllerSettings): rounded down to 0.01.
void derive_velocity_limits(DerivedSettings& out) {
  const StepBounds& b = out.step_bounds;
  const double t = out.step_duration;
  VelocityLimits& l = out.velocity_limits;
  auto floor_to = [](double v) { return std::floor(v * 100.0 + 1e-9) / 100.0; };
  l.vx = std::min(l.vx, floor_to(std::min(b.max_forward, b.max_backward) / t));
  l.vy = std::min(l.vy, floor_to((b.max_width - b.min_width) / (2.0 * t)));
  l.wz = std::min(l.wz, floor_to(b.max_turn / t));
}

}  // namespace

DerivedSettings derive_settings(const mjModel* m, const std::string& name) {
  DerivedSettings out;
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, id_of(m, mjOBJ_KEY, "walk_ready"));
  mj_fwdPosition(m, d);
  RobotDescription& r = out.robot;
  r.name = name;
  r.mass = round_to(mj_getTotalmass(m), 1e4);
  r.com_height =
      round_to(d->subtree_com[3 * id_of(m, mjOBJ_BODY, "pelvis") + 2] - sole_z(m, d), 1e4);
  r.gravity = -m->opt.gravity[2];
  r.sole_polygon = sole_polygon(m, d);
  const int ls = id_of(m, mjOBJ_SITE, "l_sole"), rs = id_of(m, mjOBJ_SITE, "r_sole");
  r.foot_separation = round_to(std::abs(d->site_xpos[3 * ls + 1] - d->site_xpos[3 * rs + 1]), 1e4);
  out.hip_height = hip_above_sole(m, d);
  out.knee_bend = std::abs(d->qpos[m->jnt_qposadr[id_of(m, mjOBJ_JOINT, "l_knee")]]);
  straight_legs(m, d, out);
  mj_deleteData(d);
  out.reach =
      std::sqrt(std::max(0.0, out.leg_length * out.leg_length - out.hip_height * out.hip_height));
  derive_gait(m, out);
  derive_velocity_limits(out);
  return out;
}

namespace {

std::string line(const std::string& key, double v, const std::string& why) {
  return key + ": " + format_number(v) + "  # " + why + "\n";
}

}  // namespace

std::string derived_robot_yaml(const DerivedSettings& d) {
  const RobotDescription& r = d.robot;
  std::string s = "# cpwalk RobotDescription, derived by `cpwalk robot import` from model.xml\n";
  s += "# (docs/porting.md, \"Derived settings\").\n";
  s += "name: " + r.name + "\n";
  s += line("mass", r.mass, "kg, the sum of the model's body masses");
  s += line("com_height", r.com_height,
            "m, CoM above the soles at keyframe walk_ready (knee bent " +
                format_number(round_to(d.knee_bend, 1e4)) + " rad; straight legs: " +
                format_number(round_to(d.straight_com_height, 1e4)) + " m)");
  s += line("gravity", r.gravity, "m/s^2, the model's gravity");
  s += "sole_polygon: [";
  for (std::size_t i = 0; i < r.sole_polygon.size(); ++i)
    s += (i ? ", [" : "[") + format_number(r.sole_polygon[i].x()) + ", " +
         format_number(r.sole_polygon[i].y()) + "]";
  s += "]  # m, the l_sole_geom box's extent in the l_sole site frame (CCW)\n";
  s += line("foot_separation", r.foot_separation,
            "m, lateral distance between the sole sites at walk_ready (hips and soles)");
  return s;
}

namespace {

// The velocity limits that differ from the defaults (lowered to the step bounds), if any.
std::string derived_velocity_limits_yaml(const DerivedSettings& d) {
  const VelocityLimits def, &v = d.velocity_limits;
  std::string s;
  auto add = [&](const char* k, double value, double dflt, const char* why) {
    if (value != dflt) s += "    " + line(k, value, why);
  };
  add("vx", v.vx, def.vx, "m/s, the default lowered to min(max_forward, max_backward) / T_sp");
  add("vy", v.vy, def.vy, "m/s, the default lowered to (max_width - min_width) / (2 T_sp)");
  add("wz", v.wz, def.wz, "rad/s, the default lowered to max_turn / T_sp");
  return s.empty() ? s : "  velocity_limits:\n" + s;
}

}  // namespace

std::string derived_controller_yaml(const DerivedSettings& d) {
  const double tau = 1.0 / d.omega;
  const StepBounds& b = d.step_bounds;
  auto l = [](const std::string& k, double v, const std::string& why) {
    return "  " + line(k, v, why);
  };
  std::string s = "# The controller settings derived from model.xml by `cpwalk robot import`: a\n";
  s += "# scenario's `controller:` section (docs/porting.md, \"Derived settings\"). tau = 1/omega "
       "= " +
       format_number(round_to(tau, 1e4)) +
       " s,\n# leg reach at the standing hip height = " + format_number(round_to(d.reach, 1e4)) +
       " m (leg " + format_number(round_to(d.leg_length, 1e4)) + " m, hip at " +
       format_number(round_to(d.hip_height, 1e4)) + " m).\n";
  s += "controller:\n";
  s += l("sampling_time", d.sampling_time, "s, T = tau/6 rounded to 10 ms");
  s += l("step_duration", d.step_duration, "s, T_sp = 2.7 tau rounded to a multiple of T");
  s += "  step_bounds:\n";
  s += "  " + l("max_forward", b.max_forward, "m, 2/3 of the stride reach (2 x reach)");
  s += "  " + l("max_backward", b.max_backward, "m, same as forward");
  s += "  " + l("min_width", b.min_width, "m, the standing foot separation + 5 mm");
  s += "  " + l("max_width", b.max_width, "m, foot separation + 0.45 reach (rounded to 5 mm)");
  s += "  " + l("max_turn", b.max_turn, "rad, 0.4 x the hip yaw range, at most 0.55");
  return s + derived_velocity_limits_yaml(d);
}

}  // namespace cpwalk::mujoco
