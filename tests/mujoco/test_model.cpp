// Tests of the iCub-like MuJoCo model (models/icub_like): structure (names, types, geometry,
// masses against robot.yaml), the walk_ready keyframe, standing still on the position actuators,
// and pushes (a small one is survived, a huge one makes a fall detectable).
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cpwalk/io/yaml_io.hpp"
#include "shipped_model.hpp"

namespace {

const std::string kModelDir = std::string(CPWALK_SOURCE_DIR) + "/models/icub_like";
const std::string kXml = kModelDir + "/icub_like.xml";
const std::string kYaml = kModelDir + "/robot.yaml";

using cpwalk::mujoco::testing::DataPtr;
using cpwalk::mujoco::testing::ModelPtr;

const char* const kLegJoints[] = {"hip_pitch", "hip_roll",    "hip_yaw",
                                  "knee",      "ankle_pitch", "ankle_roll"};
const char* const kTorsoJoints[] = {"torso_pitch", "torso_roll", "torso_yaw"};
const char* const kArmJoints[] = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow"};

std::vector<std::string> all_joint_names() {
  std::vector<std::string> names;
  for (const char* side : {"l_", "r_"})
    for (const char* j : kLegJoints) names.push_back(std::string(side) + j);
  for (const char* j : kTorsoJoints) names.emplace_back(j);
  for (const char* side : {"l_", "r_"})
    for (const char* j : kArmJoints) names.push_back(std::string(side) + j);
  return names;
}

class ModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::array<char, 1024> err{};
    model_.reset(mj_loadXML(kXml.c_str(), nullptr, err.data(), static_cast<int>(err.size())));
    load_error_ = err.data();
  }
  static void TearDownTestSuite() { model_.reset(); }

  void SetUp() override {
    ASSERT_NE(model_, nullptr) << "mj_loadXML(" << kXml << ") failed: " << load_error_;
    m = model_.get();
    data_.reset(mj_makeData(m));
    d = data_.get();
    desc = cpwalk::load_robot_description_file(kYaml);
    floor_ = id(mjOBJ_GEOM, "floor");
    sole_geom_[0] = id(mjOBJ_GEOM, "l_sole_geom");
    sole_geom_[1] = id(mjOBJ_GEOM, "r_sole_geom");
    sole_site_[0] = id(mjOBJ_SITE, "l_sole");
    sole_site_[1] = id(mjOBJ_SITE, "r_sole");
    pelvis_ = id(mjOBJ_BODY, "pelvis");
    key_ = id(mjOBJ_KEY, "walk_ready");
  }

  int id(mjtObj type, const std::string& name) const { return mj_name2id(m, type, name.c_str()); }

  void reset_to_walk_ready() {
    ASSERT_GE(key_, 0);
    mj_resetDataKeyframe(m, d, key_);
    mj_forward(m, d);
  }

  double total_mass() const {
    double s = 0;
    for (int b = 0; b < m->nbody; ++b) s += m->body_mass[b];
    return s;
  }

  bool is_sole(int geom) const { return geom == sole_geom_[0] || geom == sole_geom_[1]; }

  /// Robot geoms (other than the soles) in contact with the floor.
  int non_sole_floor_contacts() const {
    int n = 0;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const int other = c.geom1 == floor_ ? c.geom2 : (c.geom2 == floor_ ? c.geom1 : -1);
      if (other >= 0 && !is_sole(other)) ++n;
    }
    return n;
  }

  /// Sum of the vertical components of the floor contact forces on the soles (N).
  double sole_vertical_force() const {
    double fz = 0;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (!is_sole(c.geom1) && !is_sole(c.geom2)) continue;
      mjtNum f[6];
      mj_contactForce(m, d, i, f);
      // Contact frame rows: normal, tangent 1, tangent 2 (world coordinates).
      fz += std::abs(f[0] * c.frame[2] + f[1] * c.frame[5] + f[2] * c.frame[8]);
    }
    return fz;
  }

  std::array<double, 3> site_pos(int site) const {
    return {d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]};
  }
  std::array<double, 3> anchor(const std::string& joint) const {
    const int j = id(mjOBJ_JOINT, joint);
    return {d->xanchor[3 * j], d->xanchor[3 * j + 1], d->xanchor[3 * j + 2]};
  }
  double pelvis_z() const { return d->xpos[3 * pelvis_ + 2]; }

  static double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
  }

  /// Steps `seconds` with the walk_ready ctrl held; pushes the pelvis with `force_x` (N, world
  /// frame) during [push_start, push_start + push_duration). Returns true if a non-sole geom
  /// touched the floor (a fall).
  bool simulate(double seconds, double force_x = 0, double push_start = 0,
                double push_duration = 0) {
    const int steps = static_cast<int>(std::lround(seconds / m->opt.timestep));
    bool fell = false;
    for (int k = 0; k < steps; ++k) {
      const double t = d->time;
      const bool pushing = t >= push_start && t < push_start + push_duration;
      d->xfrc_applied[6 * pelvis_ + 0] = pushing ? force_x : 0.0;
      mj_step(m, d);
      if (non_sole_floor_contacts() > 0) fell = true;
    }
    d->xfrc_applied[6 * pelvis_ + 0] = 0.0;
    return fell;
  }

  static inline ModelPtr model_;
  static inline std::string load_error_;
  DataPtr data_;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  cpwalk::RobotDescription desc;
  int floor_ = -1, pelvis_ = -1, key_ = -1;
  int sole_geom_[2] = {-1, -1}, sole_site_[2] = {-1, -1};
};

TEST_F(ModelTest, LoadsAndHasTheExpectedSize) {
  EXPECT_EQ(m->nq, 7 + 23);
  EXPECT_EQ(m->nv, 6 + 23);
  EXPECT_EQ(m->nu, 23);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001);
  EXPECT_DOUBLE_EQ(m->opt.gravity[2], -9.81);
  EXPECT_GE(key_, 0) << "keyframe walk_ready missing";
}

TEST_F(ModelTest, MassMatchesRobotYaml) {
  const double mass = total_mass();
  EXPECT_NEAR(mass, desc.mass, 1e-6);
  EXPECT_NEAR(mass, 33.0, 1.0);
  EXPECT_NEAR(m->body_mass[pelvis_], 5.1, 1e-9);
  for (const char* side : {"l_", "r_"}) {
    // Hip to foot: the subtree of the hip pitch link.
    EXPECT_NEAR(m->body_subtreemass[id(mjOBJ_BODY, std::string(side) + "hip_pitch_link")], 6.1,
                1e-9)
        << side;
  }
  EXPECT_DOUBLE_EQ(desc.gravity, 9.81);
  EXPECT_NEAR(desc.foot_separation, 0.15, 1e-12);
}

TEST_F(ModelTest, SoleGeometryMatchesRobotYamlPolygon) {
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& v : desc.sole_polygon) {
    xmin = std::min(xmin, v.x());
    xmax = std::max(xmax, v.x());
    ymin = std::min(ymin, v.y());
    ymax = std::max(ymax, v.y());
  }
  ASSERT_EQ(desc.sole_polygon.size(), 4u);
  for (int s = 0; s < 2; ++s) {
    const int g = sole_geom_[s], site = sole_site_[s];
    ASSERT_GE(g, 0);
    ASSERT_GE(site, 0);
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    EXPECT_NEAR(2 * m->geom_size[3 * g + 0], 0.16, 1e-9);
    EXPECT_NEAR(2 * m->geom_size[3 * g + 1], 0.072, 1e-9);
    // The polygon is the box footprint centred on the site (same body, same frame).
    EXPECT_EQ(m->site_bodyid[site], m->geom_bodyid[g]);
    EXPECT_NEAR(xmax, m->geom_size[3 * g + 0], 1e-9);
    EXPECT_NEAR(-xmin, m->geom_size[3 * g + 0], 1e-9);
    EXPECT_NEAR(ymax, m->geom_size[3 * g + 1], 1e-9);
    EXPECT_NEAR(-ymin, m->geom_size[3 * g + 1], 1e-9);
    EXPECT_NEAR(m->site_pos[3 * site + 0], m->geom_pos[3 * g + 0], 1e-9);
    EXPECT_NEAR(m->site_pos[3 * site + 1], m->geom_pos[3 * g + 1], 1e-9);
    EXPECT_NEAR(m->site_pos[3 * site + 2], m->geom_pos[3 * g + 2] - m->geom_size[3 * g + 2], 1e-9)
        << "the sole site must be on the bottom face";
    // Site and box axes aligned with the foot body.
    EXPECT_NEAR(std::abs(m->site_quat[4 * site]), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(m->geom_quat[4 * g]), 1.0, 1e-9);
  }
}

TEST_F(ModelTest, LegSegmentLengthsInStraightConfiguration) {
  mj_resetData(m, d);  // qpos0: straight, parallel legs
  mj_kinematics(m, d);
  const double pz = d->xpos[3 * pelvis_ + 2];
  for (const std::string side : {"l_", "r_"}) {
    const auto hip = anchor(side + "hip_pitch");
    const auto knee = anchor(side + "knee");
    const auto ankle = anchor(side + "ankle_pitch");
    const auto sole = site_pos(sole_site_[side == "l_" ? 0 : 1]);
    // All three hip axes and both ankle axes intersect.
    EXPECT_LT(dist(hip, anchor(side + "hip_roll")), 1e-9);
    EXPECT_LT(dist(hip, anchor(side + "hip_yaw")), 1e-9);
    EXPECT_LT(dist(ankle, anchor(side + "ankle_roll")), 1e-9);
    EXPECT_NEAR(pz - hip[2], 0.120, 1e-3) << side;
    EXPECT_NEAR(dist(hip, knee), 0.2345, 1e-3) << side;
    EXPECT_NEAR(dist(knee, ankle), 0.2005, 1e-3) << side;
    EXPECT_NEAR(ankle[2] - sole[2], 0.0645, 1e-3) << side;
    // Sole centre 0.0265 m ahead of the ankle (0.0535 behind .. 0.1065 ahead), 5 mm outward.
    EXPECT_NEAR(sole[0] - ankle[0], 0.0265, 1e-6) << side;
    EXPECT_NEAR(std::abs(sole[1]) - std::abs(ankle[1]), 0.005, 1e-6) << side;
  }
  EXPECT_NEAR(anchor("l_hip_pitch")[1] - anchor("r_hip_pitch")[1], 0.140, 1e-6);
  // qpos0 stands on the floor with straight legs.
  EXPECT_NEAR(site_pos(sole_site_[0])[2], 0.0, 1e-9);
  EXPECT_NEAR(site_pos(sole_site_[1])[2], 0.0, 1e-9);
  EXPECT_NEAR(site_pos(sole_site_[0])[1] - site_pos(sole_site_[1])[1], desc.foot_separation, 1e-6);
}

TEST_F(ModelTest, NamesAndTypes) {
  EXPECT_EQ(m->jnt_type[id(mjOBJ_JOINT, "root")], mjJNT_FREE);
  EXPECT_EQ(m->body_parentid[pelvis_], 0);
  EXPECT_EQ(m->jnt_bodyid[id(mjOBJ_JOINT, "root")], pelvis_);
  const auto joints = all_joint_names();
  ASSERT_EQ(static_cast<int>(joints.size()), m->nu);
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const std::string& name = joints[k];
    const int j = id(mjOBJ_JOINT, name);
    ASSERT_GE(j, 0) << "joint " << name;
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << name;
    EXPECT_TRUE(m->jnt_limited[j]) << name;
    EXPECT_LT(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]) << name;
    EXPECT_GT(m->dof_damping[m->jnt_dofadr[j]], 0.0) << name;
    EXPECT_GT(m->dof_armature[m->jnt_dofadr[j]], 0.0) << name;
    const int a = id(mjOBJ_ACTUATOR, name);
    ASSERT_GE(a, 0) << "actuator " << name;
    EXPECT_EQ(a, static_cast<int>(k)) << "actuators are ordered like the joint list";
    EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT) << name;
    EXPECT_EQ(m->actuator_trnid[2 * a], j) << name;
    // A PD position servo: force = kp (ctrl - q) - kv q̇ (README "Actuators").
    EXPECT_EQ(m->actuator_biastype[a], mjBIAS_AFFINE) << name;
    EXPECT_EQ(m->actuator_gaintype[a], mjGAIN_FIXED) << name;
    EXPECT_EQ(m->actuator_dyntype[a], mjDYN_NONE) << name;
    EXPECT_GT(m->actuator_gainprm[mjNGAIN * a], 0.0) << name;
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 1], -m->actuator_gainprm[mjNGAIN * a]);
    const bool arm =
        name.find("shoulder") != std::string::npos || name.find("elbow") != std::string::npos;
    const double kv = name.rfind("torso", 0) == 0 ? 60.0 : arm ? 2.0 : 30.0;
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 2], -kv) << name;
    EXPECT_TRUE(m->actuator_ctrllimited[a]) << name;
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], m->jnt_range[2 * j]) << name;
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], m->jnt_range[2 * j + 1]) << name;
    EXPECT_TRUE(m->actuator_forcelimited[a]) << name;
    EXPECT_DOUBLE_EQ(-m->actuator_forcerange[2 * a], m->actuator_forcerange[2 * a + 1]) << name;
  }
  // iCub 2.5 leg torque limits.
  for (const std::string side : {"l_", "r_"}) {
    for (const char* j : kLegJoints) {
      const int a = id(mjOBJ_ACTUATOR, side + j);
      const double limit = std::string(j) == "hip_pitch" ? 55.5 : 37.0;
      EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a + 1], limit) << side << j;
    }
  }
  // Knees bend one way only (negative = flexion).
  for (const char* knee : {"l_knee", "r_knee"}) {
    const int j = id(mjOBJ_JOINT, knee);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * j + 1], 0.0);
    EXPECT_LT(m->jnt_range[2 * j], -2.0);
  }
  for (const char* site : {"l_sole", "r_sole", "l_hand", "r_hand", "imu"})
    EXPECT_GE(id(mjOBJ_SITE, site), 0) << "site " << site;
  EXPECT_EQ(m->site_bodyid[id(mjOBJ_SITE, "imu")], pelvis_);
  EXPECT_GE(id(mjOBJ_CAMERA, "track"), 0);
  struct Sensor {
    const char* name;
    mjtSensor type;
    const char* site;
  };
  const Sensor sensors[] = {
      {"l_wrist_force", mjSENS_FORCE, "l_hand"}, {"l_wrist_torque", mjSENS_TORQUE, "l_hand"},
      {"r_wrist_force", mjSENS_FORCE, "r_hand"}, {"r_wrist_torque", mjSENS_TORQUE, "r_hand"},
      {"l_foot_force", mjSENS_FORCE, "l_sole"},  {"l_foot_torque", mjSENS_TORQUE, "l_sole"},
      {"r_foot_force", mjSENS_FORCE, "r_sole"},  {"r_foot_torque", mjSENS_TORQUE, "r_sole"},
      {"imu_gyro", mjSENS_GYRO, "imu"},          {"imu_acc", mjSENS_ACCELEROMETER, "imu"},
      {"imu_quat", mjSENS_FRAMEQUAT, "imu"},
  };
  for (const auto& s : sensors) {
    const int k = id(mjOBJ_SENSOR, s.name);
    ASSERT_GE(k, 0) << "sensor " << s.name;
    EXPECT_EQ(m->sensor_type[k], s.type) << s.name;
    EXPECT_EQ(m->sensor_objtype[k], mjOBJ_SITE) << s.name;
    EXPECT_EQ(m->sensor_objid[k], id(mjOBJ_SITE, s.site)) << s.name;
    EXPECT_EQ(m->sensor_dim[k], s.type == mjSENS_FRAMEQUAT ? 4 : 3) << s.name;
  }
}

TEST_F(ModelTest, ContactBitsSolesOnlyAndNoSelfCollision) {
  ASSERT_GE(floor_, 0);
  EXPECT_EQ(m->geom_type[floor_], mjGEOM_PLANE);
  EXPECT_GE(m->geom_friction[3 * floor_], 0.8);
  EXPECT_LE(m->geom_friction[3 * floor_], 1.0);
  auto collide = [&](int a, int b) {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) ||
           (m->geom_contype[b] & m->geom_conaffinity[a]);
  };
  int robot_geoms = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    ++robot_geoms;
    EXPECT_TRUE(collide(g, floor_)) << "geom " << g << " could pass through the floor";
    EXPECT_LE(m->geom_friction[3 * g], 1.0);
    for (int h = g + 1; h < m->ngeom; ++h)
      if (m->geom_bodyid[h] != 0) EXPECT_FALSE(collide(g, h)) << g << " / " << h;
  }
  EXPECT_GT(robot_geoms, 20);
}

TEST_F(ModelTest, WalkReadyCoMAboveSolesAtRobotYamlHeight) {
  reset_to_walk_ready();
  const auto l = site_pos(sole_site_[0]), r = site_pos(sole_site_[1]);
  const double* com = &d->subtree_com[3 * pelvis_];
  // The pelvis subtree is the whole robot.
  EXPECT_NEAR(m->body_subtreemass[pelvis_], total_mass(), 1e-9);
  EXPECT_NEAR(com[0], 0.5 * (l[0] + r[0]), 5e-3);
  EXPECT_NEAR(com[1], 0.5 * (l[1] + r[1]), 5e-3);
  EXPECT_NEAR(com[2] - 0.5 * (l[2] + r[2]), desc.com_height, 1e-3);
  // Sole centres at (0, ±0.075), bottoms on the floor, soles flat and pointing forward.
  EXPECT_NEAR(l[0], 0.0, 1e-6);
  EXPECT_NEAR(r[0], 0.0, 1e-6);
  EXPECT_NEAR(l[1], 0.075, 1e-6);
  EXPECT_NEAR(r[1], -0.075, 1e-6);
  for (int s = 0; s < 2; ++s) {
    const double* R = &d->site_xmat[9 * sole_site_[s]];
    EXPECT_NEAR(R[0], 1.0, 1e-6);  // x axis forward
    EXPECT_NEAR(R[8], 1.0, 1e-6);  // z axis up
    EXPECT_NEAR(site_pos(sole_site_[s])[2], 0.0, 1e-6) << "sole bottom not on the floor";
  }
  // Knees well away from the stretched-knee singularity; every joint within its range.
  for (int j = 1; j < m->njnt; ++j) {
    const double q = d->qpos[m->jnt_qposadr[j]];
    EXPECT_GE(q, m->jnt_range[2 * j]) << mj_id2name(m, mjOBJ_JOINT, j);
    EXPECT_LE(q, m->jnt_range[2 * j + 1]) << mj_id2name(m, mjOBJ_JOINT, j);
  }
  // Bent by at least 20° (the knee's 37 N·m limit favours a straight knee in single support: at
  // 54° it saturated while stepping; 27° at z_c = 0.56 m leaves it under 80% of the limit).
  EXPECT_LT(d->qpos[m->jnt_qposadr[id(mjOBJ_JOINT, "l_knee")]], -0.35);
  // ctrl holds the pose.
  for (int a = 0; a < m->nu; ++a)
    EXPECT_DOUBLE_EQ(d->ctrl[a], d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]]);
  // The soles touch the floor after a few steps (zero distance at the keyframe itself).
  simulate(0.01);
  bool touching[2] = {false, false};
  for (int i = 0; i < d->ncon; ++i)
    for (int s = 0; s < 2; ++s)
      if (d->contact[i].geom1 == sole_geom_[s] || d->contact[i].geom2 == sole_geom_[s])
        touching[s] = true;
  EXPECT_TRUE(touching[0] && touching[1]);
}

TEST_F(ModelTest, HoldsWalkReadyForThreeSeconds) {
  reset_to_walk_ready();
  const double z0 = pelvis_z();
  const auto l0 = site_pos(sole_site_[0]), r0 = site_pos(sole_site_[1]);
  double zmin = z0, zmax = z0;
  int others = 0;
  for (int k = 0; k < 3000; ++k) {
    mj_step(m, d);
    zmin = std::min(zmin, pelvis_z());
    zmax = std::max(zmax, pelvis_z());
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (!(is_sole(c.geom1) && c.geom2 == floor_) && !(is_sole(c.geom2) && c.geom1 == floor_))
        ++others;
    }
  }
  EXPECT_EQ(others, 0) << "contacts other than sole/floor";
  mj_forward(m, d);  // sensors and contact forces of the final state
  EXPECT_LT(z0 - zmin, 0.02);
  EXPECT_LT(zmax - z0, 0.02);
  const double weight = total_mass() * 9.81;
  EXPECT_NEAR(sole_vertical_force(), weight, 0.02 * weight);
  auto slip = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1]);
  };
  EXPECT_LT(slip(site_pos(sole_site_[0]), l0), 2e-3);
  EXPECT_LT(slip(site_pos(sole_site_[1]), r0), 2e-3);
  // At rest the IMU's accelerometer reads +g (specific force); the gyro reads the pelvis angular
  // velocity in the pelvis frame (the free joint's angular velocity), here a residual slow sway
  // (position servos without velocity feedback, see the model README).
  const int acc = m->sensor_adr[id(mjOBJ_SENSOR, "imu_acc")];
  const int gyro = m->sensor_adr[id(mjOBJ_SENSOR, "imu_gyro")];
  const double* a = &d->sensordata[acc];
  EXPECT_NEAR(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), 9.81, 0.1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d->sensordata[gyro + i], d->qvel[3 + i], 1e-9);
    EXPECT_LT(std::abs(d->sensordata[gyro + i]), 0.15);
  }
  // The ankle force sensors carry the weight above the feet.
  const double feet =
      m->body_subtreemass[id(mjOBJ_BODY, "l_foot")] + m->body_subtreemass[id(mjOBJ_BODY, "r_foot")];
  double fz = 0;
  for (const char* s : {"l_foot_force", "r_foot_force"})
    fz += d->sensordata[m->sensor_adr[id(mjOBJ_SENSOR, s)] + 2];  // site z is vertical
  EXPECT_NEAR(std::abs(fz), (total_mass() - feet) * 9.81, 0.03 * weight);
}

// The ankle 6-axis F/T sensors (as iCub's foot sensors): standing still, their vertical forces
// add up to the weight above the feet and the CoP they give (site frame: (−τ_y, τ_x)/f_z, the
// sites on the sole bottoms) is the contact forces' CoP within a millimetre (the foot's own
// 0.7 kg, not seen by the sensor, moves it by less than that).
TEST_F(ModelTest, FootForceTorqueSensorsGiveTheWeightAndTheContactCoP) {
  reset_to_walk_ready();
  simulate(2.0);
  mj_forward(m, d);
  const double weight = total_mass() * 9.81;
  double fz_sum = 0;
  for (int s = 0; s < 2; ++s) {
    const char* side = s == 0 ? "l" : "r";
    const int fs = id(mjOBJ_SENSOR, std::string(side) + "_foot_force");
    const int ts = id(mjOBJ_SENSOR, std::string(side) + "_foot_torque");
    ASSERT_GE(fs, 0);
    ASSERT_GE(ts, 0);
    ASSERT_EQ(m->sensor_objid[fs], sole_site_[s]);
    ASSERT_EQ(m->sensor_objid[ts], sole_site_[s]);
    // The ankle's force and torque on the foot; the ground's are their opposites.
    const double* f = &d->sensordata[m->sensor_adr[fs]];
    const double* t = &d->sensordata[m->sensor_adr[ts]];
    const double fz = -f[2];
    fz_sum += fz;
    const double cx = t[1] / fz, cy = -t[0] / fz;  // (−τ_y, τ_x)/f_z of the ground's torque
    const double* r = &d->site_xmat[9 * sole_site_[s]];
    const double* o = &d->site_xpos[3 * sole_site_[s]];
    const double cop_x = o[0] + r[0] * cx + r[1] * cy, cop_y = o[1] + r[3] * cx + r[4] * cy;
    double n = 0, mx = 0, my = 0;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.geom1 != sole_geom_[s] && c.geom2 != sole_geom_[s]) continue;
      mjtNum f6[6];
      mj_contactForce(m, d, i, f6);
      const double fn = std::abs(f6[0] * c.frame[2]);
      n += fn;
      mx += fn * c.pos[0];
      my += fn * c.pos[1];
    }
    ASSERT_GT(n, 0.0);
    EXPECT_LT(std::hypot(cop_x - mx / n, cop_y - my / n), 1e-3) << side;
  }
  const double feet =
      m->body_subtreemass[id(mjOBJ_BODY, "l_foot")] + m->body_subtreemass[id(mjOBJ_BODY, "r_foot")];
  EXPECT_NEAR(fz_sum, (total_mass() - feet) * 9.81, 0.02 * weight);
  EXPECT_NEAR(fz_sum, weight, 0.05 * weight);
}

TEST_F(ModelTest, SurvivesSmallPushAndHugePushIsDetectableFall) {
  // 30 N forward on the pelvis for 0.1 s (3 N·s) while standing: no fall. (Measured limit with
  // 0.1 s pushes: 12 N·s survived, 15 N·s falls, forward and backward.)
  reset_to_walk_ready();
  simulate(0.5);
  const double z0 = pelvis_z();
  EXPECT_FALSE(simulate(2.5, 30.0, 0.5, 0.1)) << "fell after a 3 N·s push";
  EXPECT_NEAR(pelvis_z(), z0, 0.02);
  // Backward, and the largest measured survivable pushes.
  for (const double f : {-30.0, 120.0, -120.0}) {
    reset_to_walk_ready();
    EXPECT_FALSE(simulate(3.0, f, 0.5, 0.1)) << "fell after a " << 0.1 * f << " N·s push";
  }
  // 400 N for 0.2 s (80 N·s): the robot falls and a non-sole geom touches the floor.
  reset_to_walk_ready();
  EXPECT_TRUE(simulate(3.0, 400.0, 0.5, 0.2)) << "huge push: no non-sole floor contact";
  EXPECT_LT(pelvis_z(), z0 - 0.1);
}

}  // namespace
