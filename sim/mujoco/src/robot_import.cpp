// `cpwalk robot import`: the source compiled by MuJoCo, made cpwalk's model in two XML steps, the
// keyframe solved, the settings derived (docs/porting.md).

#include "cpwalk/mujoco/robot_import.hpp"

#include <filesystem>
#include <fstream>
#include <memory>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "robot_import_detail.hpp"

namespace cpwalk::mujoco {

namespace fs = std::filesystem;
using namespace import_detail;

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

ModelPtr compile(tinyxml2::XMLDocument& doc, const std::string& path) {
  save_xml(doc, path);
  return ModelPtr(load_with_mujoco(path, "imported model"));
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) fail_field("out", "\"" + path + "\"", "a writable file");
}

void check_masses(const mjModel* m) {
  if (!(mj_getTotalmass(m) > 0.0))
    fail_field("source", "a total mass of " + format_number(mj_getTotalmass(m)) + " kg",
               "a robot whose links have masses > 0");
}

}  // namespace

ImportResult import_robot(const std::string& source, const RobotImportSettings& config,
                          const std::string& out_dir) {
  config.validate();
  fs::create_directories(out_dir);
  const fs::path out(out_dir);
  const std::string plain = (out / "source.xml").string();
  const EffortLimits efforts = source_to_mjcf(source, out_dir, plain);
  tinyxml2::XMLDocument doc;
  load_xml(doc, plain);
  fs::remove(plain);
  fs::remove(out / "source.urdf");
  prepare_model(doc, config);
  ImportResult r;
  r.model_path = (out / "model.xml").string();
  ModelPtr m = compile(doc, r.model_path);
  check_masses(m.get());
  add_instruments(doc, m.get(), config, efforts);
  m = compile(doc, r.model_path);
  add_keyframe(doc, solve_standing(m.get(), config));
  doc.InsertFirstChild(
      doc.NewComment((" Written by `cpwalk robot import` from " + fs::path(source).string() +
                      " (docs/porting.md): import again rather than edit this file. ")
                         .c_str()));
  m = compile(doc, r.model_path);
  r.derived = derive_settings(m.get(), config.name);
  r.robot_path = (out / "robot.yaml").string();
  r.controller_path = (out / "controller.yaml").string();
  write_text(r.robot_path, derived_robot_yaml(r.derived));
  write_text(r.controller_path, derived_controller_yaml(r.derived));
  load_robot_description_file(r.robot_path);  // what the plant will read: valid
  return r;
}

}  // namespace cpwalk::mujoco
