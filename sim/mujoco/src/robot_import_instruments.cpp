// The import's second XML step, on the compiled first-step model: the sole, IMU and hand sites,
// the PD position servos, the sensors, the tracking camera, and the keyframe.

#include <cmath>
#include <string>

#include "cpwalk/core/check.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco::import_detail {

using tinyxml2::XMLElement;

namespace {

XMLElement* find_body(XMLElement* e, const std::string& name) {
  for (; e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "body" && e->Attribute("name") && name == e->Attribute("name"))
      return e;
    if (XMLElement* f = find_body(e->FirstChildElement(), name)) return f;
  }
  return nullptr;
}

XMLElement* find_joint(XMLElement* e, const std::string& name) {
  for (; e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "joint" && e->Attribute("name") && name == e->Attribute("name"))
      return e;
    if (XMLElement* f = find_joint(e->FirstChildElement(), name)) return f;
  }
  return nullptr;
}

// A site in `body` at world point `p` (qpos0), its axes the world's (x forward, z up).
void add_site(tinyxml2::XMLDocument& doc, const mjModel* m, const mjData* d, int body,
              const char* name, const double p[3]) {
  double rel[3], local[3], q[4];
  mju_sub3(rel, p, d->xpos + 3 * body);
  mju_mulMatTVec(local, d->xmat + 9 * body, rel, 3, 3);
  mju_negQuat(q, d->xquat + 4 * body);
  XMLElement* e = doc.NewElement("site");
  e->SetAttribute("name", name);
  e->SetAttribute("pos", numbers(local, 3).c_str());
  e->SetAttribute("quat", numbers(q, 4).c_str());
  e->SetAttribute("size", "0.01");
  find_body(doc.RootElement()->FirstChildElement("worldbody"), m->names + m->name_bodyadr[body])
      ->InsertEndChild(e);
}

// The sole site: the centre of the sole box's bottom face; the box's z axis must be vertical.
void add_sole_site(tinyxml2::XMLDocument& doc, const mjModel* m, const mjData* d, char side) {
  const std::string s(1, side);
  const int g = mj_name2id(m, mjOBJ_GEOM, (s + "_sole_geom").c_str());
  const double* R = d->geom_xmat + 9 * g;
  const double zz = R[8];
  const std::string field = side == 'l' ? "left_leg.sole_geom" : "right_leg.sole_geom";
  if (std::abs(zz) < std::cos(5.0 * M_PI / 180.0))
    fail_field(field,
               "a box tilted by " + format_number(std::acos(std::min(1.0, std::abs(zz)))) + " rad",
               "a box whose z axis is vertical with every joint at 0");
  const double down = zz > 0 ? -m->geom_size[3 * g + 2] : m->geom_size[3 * g + 2];
  double p[3];
  for (int i = 0; i < 3; ++i) p[i] = d->geom_xpos[3 * g + i] + down * R[3 * i + 2];
  add_site(doc, m, d, m->geom_bodyid[g], (s + "_sole").c_str(), p);
}

void add_sites(tinyxml2::XMLDocument& doc, const mjModel* m, const RobotImportSettings& c) {
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  add_sole_site(doc, m, d, 'l');
  add_sole_site(doc, m, d, 'r');
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  double imu[3];
  mju_mulMatVec(imu, d->xmat + 9 * pelvis, c.imu_pos.data(), 3, 3);
  mju_addTo3(imu, d->xpos + 3 * pelvis);
  add_site(doc, m, d, pelvis, "imu", imu);
  if (!c.left_hand.empty())
    for (const char* h : {"l_hand", "r_hand"}) {
      const int b = mj_name2id(m, mjOBJ_BODY, h);
      add_site(doc, m, d, b, h, d->xpos + 3 * b);
    }
  mj_deleteData(d);
}

// The config's name of one of cpwalk's joint names (the servo groups match the source's names).
std::string source_name(const RobotImportSettings& c, const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == leg_joint_name('l', i)) return leg_joints(c.left_leg)[i];
    if (name == leg_joint_name('r', i)) return leg_joints(c.right_leg)[i];
  }
  return name == "torso_yaw" && !c.torso_yaw.empty() ? c.torso_yaw : name;
}

// The joint's servo group, its torque limit the URDF's effort when the group's is 0.
ServoGroup servo_of(const RobotImportSettings& c, const std::string& source,
                    const EffortLimits& efforts) {
  for (std::size_t i = 0; i < c.servos.size(); ++i) {
    ServoGroup g = c.servos[i];
    if (source.find(g.match) == std::string::npos) continue;
    if (g.torque_limit > 0.0) return g;
    const auto effort = efforts.find(source);
    if (effort == efforts.end())
      fail_field("servos[" + std::to_string(i) + "].torque_limit", "0",
                 "> 0: joint \"" + source + "\" has no URDF effort limit to take");
    g.torque_limit = effort->second;
    return g;
  }
  fail_field("servos", "no group matching joint \"" + source + "\"",
             "a servo group for every joint (match = a part of its name, \"\" matches all)");
}

// torque = kp (ctrl − q) − kv q̇, clipped to the limit: <general> with an affine bias (MuJoCo
// 2.2.2's <position> has no velocity gain; models/icub_like/README.md, "Actuators").
void add_servo(tinyxml2::XMLDocument& doc, XMLElement* act, const mjModel* m, int j,
               const ServoGroup& g) {
  const char* name = m->names + m->name_jntadr[j];
  XMLElement* joint = find_joint(doc.RootElement()->FirstChildElement("worldbody"), name);
  joint->SetAttribute("damping", format_number(g.damping).c_str());
  joint->SetAttribute("armature", format_number(g.armature).c_str());
  XMLElement* e = act->InsertEndChild(doc.NewElement("general"))->ToElement();
  e->SetAttribute("name", name);
  e->SetAttribute("joint", name);
  e->SetAttribute("gainprm", format_number(g.kp).c_str());
  e->SetAttribute("biastype", "affine");
  e->SetAttribute("biasprm", ("0 " + format_number(-g.kp) + " " + format_number(-g.kv)).c_str());
  e->SetAttribute("ctrllimited", m->jnt_limited[j] ? "true" : "false");
  if (m->jnt_limited[j]) e->SetAttribute("ctrlrange", numbers(m->jnt_range + 2 * j, 2).c_str());
  e->SetAttribute("forcelimited", "true");
  const double f[2] = {-g.torque_limit, g.torque_limit};
  e->SetAttribute("forcerange", numbers(f, 2).c_str());
}

void add_sensor(tinyxml2::XMLDocument& doc, XMLElement* s, const char* type,
                const std::string& name, const std::string& site) {
  XMLElement* e = s->InsertEndChild(doc.NewElement(type))->ToElement();
  e->SetAttribute("name", name.c_str());
  if (std::string(type) == "framequat") {
    e->SetAttribute("objtype", "site");
    e->SetAttribute("objname", site.c_str());
  } else {
    e->SetAttribute("site", site.c_str());
  }
}

void add_sensors(tinyxml2::XMLDocument& doc, XMLElement* s, bool hands) {
  if (hands)
    for (const char* side : {"l", "r"}) {
      add_sensor(doc, s, "force", std::string(side) + "_wrist_force", std::string(side) + "_hand");
      add_sensor(doc, s, "torque", std::string(side) + "_wrist_torque",
                 std::string(side) + "_hand");
    }
  add_sensor(doc, s, "gyro", "imu_gyro", "imu");
  add_sensor(doc, s, "accelerometer", "imu_acc", "imu");
  add_sensor(doc, s, "framequat", "imu_quat", "imu");
  for (const char* side : {"l", "r"}) {
    add_sensor(doc, s, "force", std::string(side) + "_foot_force", std::string(side) + "_sole");
    add_sensor(doc, s, "torque", std::string(side) + "_foot_torque", std::string(side) + "_sole");
  }
}

void add_camera(tinyxml2::XMLDocument& doc) {
  XMLElement* cam = doc.NewElement("camera");
  cam->SetAttribute("name", "track");
  cam->SetAttribute("mode", "trackcom");
  cam->SetAttribute("pos", "1.7 -1.7 0.25");
  cam->SetAttribute("xyaxes", "0.7071 0.7071 0 -0.0746 0.0746 0.9944");
  find_body(doc.RootElement()->FirstChildElement("worldbody"), "pelvis")->InsertEndChild(cam);
}

}  // namespace

void add_instruments(tinyxml2::XMLDocument& doc, const mjModel* m,
                     const RobotImportSettings& config, const EffortLimits& efforts) {
  add_sites(doc, m, config);
  add_camera(doc);
  XMLElement* act = doc.RootElement()->InsertEndChild(doc.NewElement("actuator"))->ToElement();
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE)
      add_servo(doc, act, m, j,
                servo_of(config, source_name(config, m->names + m->name_jntadr[j]), efforts));
  add_sensors(doc, doc.RootElement()->InsertEndChild(doc.NewElement("sensor"))->ToElement(),
              !config.left_hand.empty());
}

void add_keyframe(tinyxml2::XMLDocument& doc, const StandingPose& pose) {
  XMLElement* k = doc.RootElement()->InsertEndChild(doc.NewElement("keyframe"))->ToElement();
  XMLElement* key = k->InsertEndChild(doc.NewElement("key"))->ToElement();
  key->SetAttribute("name", "walk_ready");
  key->SetAttribute("qpos", numbers(pose.qpos.data(), static_cast<int>(pose.qpos.size())).c_str());
  key->SetAttribute("ctrl", numbers(pose.ctrl.data(), static_cast<int>(pose.ctrl.size())).c_str());
}

}  // namespace cpwalk::mujoco::import_detail
