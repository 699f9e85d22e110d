// The import's first XML step (tinyxml2): the config's elements renamed to cpwalk's names, the
// floating base, the sole boxes, contact bits, floor and options.

#include <initializer_list>
#include <string>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco::import_detail {

using tinyxml2::XMLElement;

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool has_name(const XMLElement* e, const std::string& name) {
  const char* n = e->Attribute("name");
  return n && name == n;
}

// The first element below `root` (depth first) with one of `tags` and this name.
XMLElement* find_named(XMLElement* root, std::initializer_list<const char*> tags,
                       const std::string& name) {
  for (XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    for (const char* t : tags)
      if (std::string(e->Name()) == t && has_name(e, name)) return e;
    if (XMLElement* found = find_named(e, tags, name)) return found;
  }
  return nullptr;
}

struct Kind {
  const char* what;                         // in messages
  std::initializer_list<const char*> tags;  // element tags of this kind
  std::initializer_list<const char*> refs;  // attributes that refer to one by name
};
const Kind kJoint{"joint", {"joint", "freejoint"}, {"joint", "joint1", "joint2"}};
const Kind kBody{"body", {"body"}, {"body", "body1", "body2"}};
const Kind kGeom{"geom", {"geom"}, {"geom", "geom1", "geom2"}};

void rename_refs(XMLElement* e, const Kind& k, const std::string& from, const std::string& to) {
  for (; e; e = e->NextSiblingElement()) {
    for (const char* a : k.refs)
      if (e->Attribute(a) && from == e->Attribute(a)) e->SetAttribute(a, to.c_str());
    rename_refs(e->FirstChildElement(), k, from, to);
  }
}

// Renames the config's element `from` (the value of config field `field`) to cpwalk's `to`.
XMLElement* rename(tinyxml2::XMLDocument& doc, const Kind& k, const std::string& field,
                   const std::string& from, const std::string& to) {
  XMLElement* root = doc.RootElement();
  XMLElement* e = find_named(root, k.tags, from);
  if (!e) fail_field(field, quoted(from), std::string("a ") + k.what + " of the source model");
  XMLElement* other = find_named(root, k.tags, to);
  if (other && other != e)
    fail_field(field, quoted(from),
               std::string("no other ") + k.what + " named " + quoted(to) +
                   " in the source (cpwalk gives that name to this element)");
  e->SetAttribute("name", to.c_str());
  rename_refs(root, k, from, to);
  return e;
}

bool is_below(const XMLElement* e, const XMLElement* ancestor) {
  for (; e; e = e->Parent() ? e->Parent()->ToElement() : nullptr)
    if (e == ancestor) return true;
  return false;
}

// Neither a sole geom nor a sole_box in the config: the foot body's only box geom (a URDF's
// collision boxes have no names in MuJoCo) becomes the sole.
XMLElement* foot_box(XMLElement* foot, const std::string& field) {
  XMLElement* box = nullptr;
  int boxes = 0;
  for (XMLElement* g = foot->FirstChildElement("geom"); g; g = g->NextSiblingElement("geom"))
    if (g->Attribute("type") && std::string(g->Attribute("type")) == "box") {
      box = g;
      ++boxes;
    }
  if (boxes != 1)
    fail_field(field, "\"\"",
               "the sole's box geom, or a sole_box, or exactly one box geom in the foot body (it "
               "has " +
                   std::to_string(boxes) + ")");
  return box;
}

void rename_leg(tinyxml2::XMLDocument& doc, const ImportLeg& leg, char side) {
  const std::string f = side == 'l' ? "left_leg." : "right_leg.";
  const std::array<std::string, 6> joints = leg_joints(leg);
  XMLElement* roll = nullptr;
  for (int i = 0; i < 6; ++i)
    roll = rename(doc, kJoint, f + kLegRoles[i], joints[i], leg_joint_name(side, i));
  const std::string s(1, side);
  XMLElement* foot = rename(doc, kBody, f + "foot", leg.foot, s + "_foot");
  if (!is_below(foot, roll->Parent()->ToElement()))
    fail_field(f + "foot", quoted(leg.foot), "the body of " + f + "ankle_roll or a body below it");
  if (leg.sole_geom.empty() && leg.sole_box == std::array<double, 3>{0.0, 0.0, 0.0}) {
    foot_box(foot, f + "sole_geom")->SetAttribute("name", (s + "_sole_geom").c_str());
    return;
  }
  if (leg.sole_geom.empty()) {
    XMLElement* g = foot->InsertEndChild(doc.NewElement("geom"))->ToElement();
    const double half[3] = {leg.sole_box[0] / 2, leg.sole_box[1] / 2, leg.sole_box[2] / 2};
    g->SetAttribute("name", (s + "_sole_geom").c_str());
    g->SetAttribute("type", "box");
    g->SetAttribute("size", numbers(half, 3).c_str());
    g->SetAttribute("pos", numbers(leg.sole_box_pos.data(), 3).c_str());
    g->SetAttribute("mass", "0");
    return;
  }
  XMLElement* sole = rename(doc, kGeom, f + "sole_geom", leg.sole_geom, s + "_sole_geom");
  if (sole->Parent() != foot)
    fail_field(f + "sole_geom", quoted(leg.sole_geom), "a geom of the body " + quoted(leg.foot));
  const char* type = sole->Attribute("type");
  if (!type || std::string(type) != "box")
    fail_field(f + "sole_geom", quoted(leg.sole_geom),
               "a box geom (or leave it empty and give a sole_box)");
}

void rename_roles(tinyxml2::XMLDocument& doc, const RobotImportSettings& c) {
  rename(doc, kBody, "root_body", c.root_body, "pelvis");
  rename(doc, kBody, "chest", c.chest, "chest");
  if (!c.torso_yaw.empty()) rename(doc, kJoint, "torso_yaw", c.torso_yaw, "torso_yaw");
  if (!c.left_hand.empty()) {
    rename(doc, kBody, "left_hand", c.left_hand, "l_hand");
    rename(doc, kBody, "right_hand", c.right_hand, "r_hand");
  }
  rename_leg(doc, c.left_leg, 'l');
  rename_leg(doc, c.right_leg, 'r');
}

// The root body directly under the worldbody, with a free joint named `root`; the world keeps
// nothing else of the source (its floor, lights: cpwalk adds its own).
void set_floating_base(tinyxml2::XMLDocument& doc, XMLElement* world) {
  XMLElement* pelvis = find_named(world, {"body"}, "pelvis");
  if (pelvis->Parent() != world)
    fail_field("root_body", "the body renamed pelvis", "a body directly under the worldbody");
  for (XMLElement* e = world->FirstChildElement(); e;) {
    XMLElement* next = e->NextSiblingElement();
    if (e != pelvis) world->DeleteChild(e);
    e = next;
  }
  if (find_named(doc.RootElement(), {"joint", "freejoint"}, "root"))
    fail_field("root_body", quoted("root"), "no joint named root in the source (the free joint)");
  XMLElement* free = pelvis->FirstChildElement("freejoint");
  for (XMLElement* j = pelvis->FirstChildElement("joint"); j && !free;
       j = j->NextSiblingElement("joint"))
    if (j->Attribute("type") && std::string(j->Attribute("type")) == "free") free = j;
  if (!free) free = pelvis->InsertFirstChild(doc.NewElement("freejoint"))->ToElement();
  free->SetAttribute("name", "root");
}

// Soles touch only the floor (contype 1), every other robot geom too (contype 2), nothing
// touches itself; the source's purely visual geoms (contype = conaffinity = 0) stay so.
void set_contacts(XMLElement* e, double friction) {
  const std::string fr = format_number(friction) + " 0.005 0.0001";
  for (; e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "geom" &&
        (e->IntAttribute("contype", 1) != 0 || e->IntAttribute("conaffinity", 1) != 0)) {
      const char* n = e->Attribute("name");
      const bool sole = n && (std::string(n) == "l_sole_geom" || std::string(n) == "r_sole_geom");
      e->SetAttribute("contype", sole ? 1 : 2);
      e->SetAttribute("conaffinity", 0);
      e->SetAttribute("condim", 3);
      e->SetAttribute("friction", fr.c_str());
    }
    set_contacts(e->FirstChildElement(), friction);
  }
}

XMLElement* child(tinyxml2::XMLDocument& doc, XMLElement* parent, const char* tag, bool first) {
  XMLElement* e = doc.NewElement(tag);
  return (first ? parent->InsertFirstChild(e) : parent->InsertEndChild(e))->ToElement();
}

// Replaces (or creates) the top-level section `tag`.
XMLElement* section(tinyxml2::XMLDocument& doc, const char* tag) {
  XMLElement* root = doc.RootElement();
  if (XMLElement* old = root->FirstChildElement(tag)) root->DeleteChild(old);
  return child(doc, root, tag, false);
}

void set_options(tinyxml2::XMLDocument& doc, const RobotImportSettings& c) {
  XMLElement* root = doc.RootElement();
  XMLElement* opt = root->FirstChildElement("option");
  if (!opt) opt = child(doc, root, "option", true);
  opt->SetAttribute("timestep", format_number(c.timestep).c_str());
  opt->SetAttribute("gravity", "0 0 -9.81");
  opt->SetAttribute("integrator", c.integrator.str().c_str());
  XMLElement* size = root->FirstChildElement("size");
  if (!size) size = child(doc, root, "size", true);
  size->SetAttribute("nconmax", 200);
  size->SetAttribute("njmax", 600);
  XMLElement* global =
      section(doc, "visual")->InsertEndChild(doc.NewElement("global"))->ToElement();
  global->SetAttribute("offwidth", 1280);
  global->SetAttribute("offheight", 720);
}

void add_floor(tinyxml2::XMLDocument& doc, XMLElement* world, double friction) {
  XMLElement* floor = child(doc, world, "geom", true);
  floor->SetAttribute("name", "floor");
  floor->SetAttribute("type", "plane");
  floor->SetAttribute("size", "0 0 0.05");
  floor->SetAttribute("rgba", "0.75 0.77 0.79 1");
  floor->SetAttribute("contype", 1);
  floor->SetAttribute("conaffinity", 3);
  floor->SetAttribute("friction", (format_number(friction) + " 0.005 0.0001").c_str());
  floor->SetAttribute("solref", "0.02 1");
  floor->SetAttribute("solimp", "0.95 0.99 0.001");
  XMLElement* light = child(doc, world, "light", true);
  light->SetAttribute("name", "sun");
  light->SetAttribute("pos", "1 -1 3");
  light->SetAttribute("dir", "-0.3 0.3 -1");
  light->SetAttribute("directional", "true");
}

}  // namespace

void prepare_model(tinyxml2::XMLDocument& doc, const RobotImportSettings& config) {
  XMLElement* root = doc.RootElement();
  XMLElement* world = root->FirstChildElement("worldbody");
  if (!world) fail_field("source", "a model without <worldbody>", "a robot");
  if (find_named(root, {"geom"}, "floor"))
    fail_field("source", "a geom named \"floor\"", "no geom named floor (cpwalk adds the floor)");
  rename_roles(doc, config);
  set_floating_base(doc, world);
  for (const char* s : {"actuator", "sensor", "keyframe"})
    if (XMLElement* old = root->FirstChildElement(s)) root->DeleteChild(old);
  set_contacts(world->FirstChildElement(), config.friction);
  set_options(doc, config);
  add_floor(doc, world, config.friction);
}

}  // namespace cpwalk::mujoco::import_detail
