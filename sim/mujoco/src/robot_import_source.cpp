// The import's source: a URDF or MJCF checked, compiled by MuJoCo and saved as plain MJCF.

#include <filesystem>
#include <mutex>

#include "cpwalk/core/check.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco::import_detail {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool is_urdf(const tinyxml2::XMLDocument& doc) {
  return doc.RootElement() && std::string(doc.RootElement()->Name()) == "robot";
}

// Every mass the source states must be > 0 (MuJoCo would take some and fail on others with a
// message that names no element): URDF <link><inertial><mass value>, MJCF <inertial mass>.
void check_masses(const XMLElement* e, bool urdf) {
  for (; e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    const XMLElement* mass = nullptr;
    if (urdf && tag == "link" && e->FirstChildElement("inertial"))
      mass = e->FirstChildElement("inertial")->FirstChildElement("mass");
    if (!urdf && tag == "inertial") mass = e;
    const char* attr = urdf ? "value" : "mass";
    if (mass && mass->Attribute(attr) && !(mass->DoubleAttribute(attr) > 0.0)) {
      const XMLElement* named = urdf ? e : e->Parent()->ToElement();
      const char* name = named && named->Attribute("name") ? named->Attribute("name") : "?";
      fail_field(std::string(urdf ? "link " : "body ") + quoted(name) + " mass",
                 mass->Attribute(attr), "a mass > 0 kg");
    }
    check_masses(e->FirstChildElement(), urdf);
  }
}

EffortLimits urdf_efforts(const tinyxml2::XMLDocument& doc) {
  EffortLimits e;
  for (const XMLElement* j = doc.RootElement()->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const XMLElement* limit = j->FirstChildElement("limit");
    if (j->Attribute("name") && limit && limit->DoubleAttribute("effort") > 0.0)
      e[j->Attribute("name")] = limit->DoubleAttribute("effort");
  }
  return e;
}

// MuJoCo's URDF reader fuses links joined by fixed joints (feet, hands, sole links would
// vanish) and needs mesh files for visual geoms: keep every link, drop the visuals.
void set_urdf_compiler(tinyxml2::XMLDocument& doc, const fs::path& source_dir) {
  XMLElement* robot = doc.RootElement();
  XMLElement* mj = robot->FirstChildElement("mujoco");
  if (!mj) mj = robot->InsertFirstChild(doc.NewElement("mujoco"))->ToElement();
  XMLElement* compiler = mj->FirstChildElement("compiler");
  if (!compiler) compiler = mj->InsertEndChild(doc.NewElement("compiler"))->ToElement();
  compiler->SetAttribute("fusestatic", "false");
  compiler->SetAttribute("discardvisual", "true");
  const char* meshdir = compiler->Attribute("meshdir");
  compiler->SetAttribute("meshdir", (source_dir / (meshdir ? meshdir : "")).string().c_str());
}

// The saved MJCF lives in the output directory: asset directories made absolute; a model with
// no mesh or texture files keeps none (no machine's paths in a shipped model).
void absolute_asset_dirs(tinyxml2::XMLDocument& doc, const fs::path& source_dir, bool assets) {
  XMLElement* compiler = doc.RootElement()->FirstChildElement("compiler");
  if (!compiler) return;
  if (!assets) {
    compiler->DeleteAttribute("meshdir");
    compiler->DeleteAttribute("texturedir");
    return;
  }
  for (const char* a : {"meshdir", "texturedir"}) {
    const char* dir = compiler->Attribute(a);
    if (dir && !fs::path(dir).is_absolute())
      compiler->SetAttribute(a, (source_dir / dir).string().c_str());
  }
}

}  // namespace

std::string leg_joint_name(char side, int i) { return std::string(1, side) + "_" + kLegRoles[i]; }

std::string numbers(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? " " : "") + format_number(v[i]);
  return s;
}

void load_xml(tinyxml2::XMLDocument& doc, const std::string& path) {
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement())
    fail_field("source", quoted(path),
               std::string("a readable XML file (") + (doc.ErrorStr() ? doc.ErrorStr() : "") + ")");
}

void save_xml(tinyxml2::XMLDocument& doc, const std::string& path) {
  if (doc.SaveFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    fail_field("out", quoted(path), "a writable file");
}

mjModel* load_with_mujoco(const std::string& path, const std::string& what,
                          const std::string& shown) {
  char err[1000] = "";
  mjModel* m = nullptr;
  {
    static std::mutex load_mutex;  // MuJoCo 2.2's XML loader is not documented as thread-safe
    const std::lock_guard<std::mutex> lock(load_mutex);
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  }
  for (char* c = err; *c; ++c)
    if (*c == '\n') *c = ' ';
  if (!m)
    fail_field(what, quoted(shown.empty() ? path : shown),
               std::string("a model MuJoCo 2.2.2 loads (MuJoCo: ") + err + ")");
  return m;
}

EffortLimits source_to_mjcf(const std::string& source, const std::string& work_dir,
                            const std::string& out) {
  if (!fs::exists(source)) fail_field("source", quoted(source), "an existing URDF or MJCF file");
  const fs::path source_dir = fs::absolute(source).parent_path();
  tinyxml2::XMLDocument doc;
  load_xml(doc, source);
  const bool urdf = is_urdf(doc);
  check_masses(doc.RootElement()->FirstChildElement(), urdf);
  std::string to_load = source;
  const EffortLimits efforts = urdf ? urdf_efforts(doc) : EffortLimits{};
  if (urdf) {
    set_urdf_compiler(doc, source_dir);
    to_load = (fs::path(work_dir) / "source.urdf").string();
    save_xml(doc, to_load);
  }
  mjModel* m = nullptr;
  try {
    m = load_with_mujoco(to_load, "source", source);
  } catch (const ConfigError&) {
    if (urdf) fs::remove(to_load);
    throw;
  }
  char err[1000] = "";
  const int ok = mj_saveLastXML(out.c_str(), m, err, sizeof err);
  const bool assets = m->nmesh > 0 || m->ntex > 0;
  mj_deleteModel(m);
  if (!ok)
    fail_field("source", quoted(source), std::string("a model MuJoCo can save (") + err + ")");
  tinyxml2::XMLDocument saved;
  load_xml(saved, out);
  absolute_asset_dirs(saved, source_dir, assets);
  save_xml(saved, out);
  return efforts;
}

}  // namespace cpwalk::mujoco::import_detail
