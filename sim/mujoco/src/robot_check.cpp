// `cpwalk robot check DIR`: the derived settings against robot.yaml, the static joint loads,
// and what looks wrong in an imported model.

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/robot_import.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco {

namespace fs = std::filesystem;
using import_detail::leg_joint_name;

namespace {

// Above this servo damping number the Euler integrator's explicit servo damping makes the
// servo torques spike (measured: 0.91 and 0.96 on icub_like and icub with armature 0.03, twice
// the cycles at a torque limit; 0.60 with 0.06 as with the implicit integrator).
constexpr double kSmoothServoDamping = 0.75;

// The plant's names (docs/robot_model.md) a model must have: bodies, sites, sensors.
void check_names(const mjModel* m, std::vector<std::string>& w) {
  const std::pair<int, std::vector<const char*>> kinds[] = {
      {mjOBJ_BODY, {"pelvis", "chest", "l_foot", "r_foot"}},
      {mjOBJ_GEOM, {"floor", "l_sole_geom", "r_sole_geom"}},
      {mjOBJ_SITE, {"l_sole", "r_sole", "imu"}},
      {mjOBJ_SENSOR,
       {"imu_quat", "imu_gyro", "imu_acc", "l_foot_force", "l_foot_torque", "r_foot_force",
        "r_foot_torque"}},
      {mjOBJ_KEY, {"walk_ready"}}};
  for (const auto& [type, names] : kinds)
    for (const char* n : names)
      if (mj_name2id(m, type, n) < 0) w.push_back(std::string("missing ") + n);
  if (mj_name2id(m, mjOBJ_BODY, "l_hand") >= 0 && mj_name2id(m, mjOBJ_SENSOR, "l_wrist_force") < 0)
    w.push_back("hands without wrist sensors (l_wrist_force, …): no hand forces measured");
}

// Joints without a range, without a servo, servos without a torque limit.
void check_limits(const mjModel* m, std::vector<std::string>& w) {
  std::vector<bool> driven(m->njnt, false);
  for (int a = 0; a < m->nu; ++a) {
    driven[m->actuator_trnid[2 * a]] = true;
    if (!m->actuator_forcelimited[a])
      w.push_back(std::string("actuator ") + (m->names + m->name_actuatoradr[a]) +
                  " has no torque limit");
  }
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    const std::string n = m->names + m->name_jntadr[j];
    if (!m->jnt_limited[j]) w.push_back("joint " + n + " has no range");
    if (!driven[j]) w.push_back("joint " + n + " has no servo");
  }
}

double torque_limit(const mjModel* m, int joint) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trnid[2 * a] == joint && m->actuator_forcelimited[a])
      return m->actuator_forcerange[2 * a + 1];
  return 0.0;
}

// |τ| of joint j holding the distal part and a ground force `share` × weight at the sole centre.
double static_torque(const mjModel* m, const mjData* d, int j, int sole, double share) {
  const double g = -m->opt.gravity[2];
  const int b = m->jnt_bodyid[j];
  const double* p = d->xanchor + 3 * j;
  double arm_c[3], arm_d[3], t1[3], t2[3];
  mju_sub3(arm_c, d->site_xpos + 3 * sole, p);
  mju_sub3(arm_d, d->subtree_com + 3 * b, p);
  const double ground[3] = {0, 0, share * mj_getTotalmass(m) * g};
  const double weight[3] = {0, 0, -m->body_subtreemass[b] * g};
  mju_cross(t1, arm_c, ground);
  mju_cross(t2, arm_d, weight);
  return std::abs(mju_dot3(d->xaxis + 3 * j, t1) + mju_dot3(d->xaxis + 3 * j, t2));
}

// The lowest point of geom g (boxes, spheres and capsules exactly, others by bounding sphere).
double lowest_point(const mjModel* m, const mjData* d, int g) {
  const double* R = d->geom_xmat + 9 * g;
  const double* s = m->geom_size + 3 * g;
  const double z = d->geom_xpos[3 * g + 2];
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
      return z - std::abs(R[6]) * s[0] - std::abs(R[7]) * s[1] - std::abs(R[8]) * s[2];
    case mjGEOM_SPHERE:
      return z - s[0];
    case mjGEOM_CAPSULE:
      return z - std::abs(R[8]) * s[1] - s[0];
    default:
      return z - m->geom_rbound[g];
  }
}

// At walk_ready only the soles may reach the floor (any other floor contact is a fall).
void check_contacts(const mjModel* m, std::vector<std::string>& w) {
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "walk_ready"));
  mj_fwdPosition(m, d);
  const int soles[2] = {mj_name2id(m, mjOBJ_GEOM, "l_sole_geom"),
                        mj_name2id(m, mjOBJ_GEOM, "r_sole_geom")};
  const double floor = std::min(lowest_point(m, d, soles[0]), lowest_point(m, d, soles[1]));
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] != 0 && g != soles[0] && g != soles[1] && m->geom_contype[g] != 0 &&
        lowest_point(m, d, g) < floor + 0.002)
      w.push_back("geom " + std::to_string(g) + " of body " +
                  (m->names + m->name_bodyadr[m->geom_bodyid[g]]) +
                  " reaches the floor at walk_ready (only the soles may: a fall)");
  mj_deleteData(d);
}

std::vector<JointLoad> leg_loads(const mjModel* m) {
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "walk_ready"));
  mj_fwdPosition(m, d);
  std::vector<JointLoad> loads;
  for (char side : {'l', 'r'}) {
    const int sole = mj_name2id(m, mjOBJ_SITE, (std::string(1, side) + "_sole").c_str());
    for (int i = 0; i < 6; ++i) {
      const std::string n = leg_joint_name(side, i);
      const int j = mj_name2id(m, mjOBJ_JOINT, n.c_str());
      loads.push_back({n, static_torque(m, d, j, sole, 0.5), static_torque(m, d, j, sole, 1.0),
                       torque_limit(m, j)});
    }
  }
  mj_deleteData(d);
  return loads;
}

void check_settings(const RobotCheck& c, std::vector<std::string>& w) {
  const RobotDescription &r = c.written, &d = c.derived.robot;
  if (std::abs(r.mass - d.mass) > 0.01 * d.mass)
    w.push_back("robot.yaml mass " + format_number(r.mass) + " kg, the model's " +
                format_number(d.mass));
  if (r.com_height >= c.derived.straight_com_height)
    w.push_back("robot.yaml com_height " + format_number(r.com_height) +
                " m: the legs cannot reach it (straight legs: " +
                format_number(c.derived.straight_com_height) + " m)");
  else if (std::abs(r.com_height - d.com_height) > 0.005)
    w.push_back("robot.yaml com_height " + format_number(r.com_height) + " m, walk_ready's " +
                format_number(d.com_height) + " m");
  for (const JointLoad& l : c.loads)
    if (l.limit > 0 && l.single_support > 0.8 * l.limit)
      w.push_back("joint " + l.joint + ": " +
                  format_number(std::round(l.single_support * 10) / 10) +
                  " N·m in single support, " +
                  format_number(std::round(100 * l.single_support / l.limit)) + " % of its limit");
}

}  // namespace

// h λ_max((M + h B)⁻¹ K_v) at walk_ready (RobotCheck::servo_damping_number), from the symmetric
// K_v^½ (M + h B)⁻¹ K_v^½, which has the same eigenvalues.
double servo_damping_number(const mjModel* m) {
  mjData* d = mj_makeData(m);
  const int key = mj_name2id(m, mjOBJ_KEY, "walk_ready");
  if (key >= 0) mj_resetDataKeyframe(m, d, key);
  mj_fwdPosition(m, d);
  const int nv = m->nv;
  Eigen::MatrixXd mass(nv, nv);
  mj_fullM(m, mass.data(), d->qM);  // symmetric: row- and column-major alike
  mj_deleteData(d);
  const double h = m->opt.timestep;
  for (int v = 0; v < nv; ++v) mass(v, v) += h * m->dof_damping[v];
  Eigen::VectorXd kv_sqrt = Eigen::VectorXd::Zero(nv);
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trntype[a] == mjTRN_JOINT)
      kv_sqrt[m->jnt_dofadr[m->actuator_trnid[2 * a]]] =
          std::sqrt(std::max(0.0, -m->actuator_biasprm[mjNBIAS * a + 2]));
  const Eigen::MatrixXd sym = kv_sqrt.asDiagonal() * mass.inverse() * kv_sqrt.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (sym + sym.transpose()),
                                                           Eigen::EigenvaluesOnly);
  return h * eig.eigenvalues().maxCoeff();
}

RobotCheck check_robot(const std::string& dir) {
  const std::string model = (fs::path(dir) / "model.xml").string();
  if (!fs::exists(model))
    fail_field("dir", "\"" + dir + "\"", "an import directory with model.xml");
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(import_detail::load_with_mujoco(model, "model"),
                                                 mj_deleteModel);
  RobotCheck c;
  check_names(m.get(), c.warnings);
  check_limits(m.get(), c.warnings);
  c.derived = derive_settings(m.get(), "");
  c.loads = leg_loads(m.get());
  c.servo_damping_number = servo_damping_number(m.get());
  c.euler = m->opt.integrator == mjINT_EULER;
  if (c.euler && c.servo_damping_number > kSmoothServoDamping)
    c.warnings.push_back("Euler integrator with servo damping number " +
                         format_number(std::round(c.servo_damping_number * 100) / 100) +
                         " (above " + format_number(kSmoothServoDamping) +
                         ": torque spikes at the limits): raise the armature or use integrator "
                         "implicit");
  check_contacts(m.get(), c.warnings);
  const std::string robot = (fs::path(dir) / "robot.yaml").string();
  if (fs::exists(robot)) {
    c.written = load_robot_description_file(robot);
    c.derived.robot.name = c.written.name;
    check_settings(c, c.warnings);
  } else {
    c.warnings.push_back("missing robot.yaml (the controller's robot description)");
    c.written = c.derived.robot;
  }
  return c;
}

std::string format_check(const RobotCheck& c) {
  std::ostringstream o;
  auto num = [](double v) { return format_number(std::round(v * 1e4) / 1e4); };
  const DerivedSettings& d = c.derived;
  o << "derived settings (docs/porting.md)      robot.yaml\n";
  o << "  mass             " << num(d.robot.mass) << " kg      " << num(c.written.mass) << "\n";
  o << "  com_height       " << num(d.robot.com_height) << " m     " << num(c.written.com_height)
    << "\n";
  o << "  foot_separation  " << num(d.robot.foot_separation) << " m     "
    << num(c.written.foot_separation) << "\n";
  o << "  sole             " << num(d.robot.sole_polygon[0].x() - d.robot.sole_polygon[2].x())
    << " x " << num(d.robot.sole_polygon[1].y() - d.robot.sole_polygon[0].y()) << " m\n";
  o << "  leg " << num(d.leg_length) << " m, hip at " << num(d.hip_height) << " m, reach "
    << num(d.reach) << " m, knee bend " << num(d.knee_bend) << " rad, straight-leg CoM "
    << num(d.straight_com_height) << " m\n";
  o << "  omega " << num(d.omega) << " 1/s: sampling_time " << num(d.sampling_time)
    << " s, step_duration " << num(d.step_duration) << " s\n";
  o << "  step bounds: forward/backward " << num(d.step_bounds.max_forward) << " m, width ["
    << num(d.step_bounds.min_width) << ", " << num(d.step_bounds.max_width) << "] m, turn "
    << num(d.step_bounds.max_turn) << " rad\n";
  o << "static leg torques (N·m): joint, both soles, single support, limit\n";
  for (const JointLoad& l : c.loads)
    o << "  " << l.joint << "  " << format_number(std::round(l.double_support * 10) / 10) << "  "
      << format_number(std::round(l.single_support * 10) / 10) << "  " << format_number(l.limit)
      << "\n";
  o << "integrator " << (c.euler ? "Euler" : "implicit or RK4") << ", servo damping number "
    << num(c.servo_damping_number) << " (Euler: smooth below " << format_number(kSmoothServoDamping)
    << ", unstable at 2)\n";
  o << (c.warnings.empty() ? "no warnings\n" : "warnings:\n");
  for (const std::string& w : c.warnings) o << "  warning: " << w << "\n";
  return o.str();
}

}  // namespace cpwalk::mujoco
