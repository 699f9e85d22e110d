// `cpwalk robot import` / `check` (issue 19, docs/porting.md): the shipped robot's importable
// source imports to a model equivalent to the shipped one, with derived settings equal to the
// hand-written ones, that stands and steps in place; a small URDF biped imports; bad models and
// configs fail with errors naming the element.

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../scenario/run_checks.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/robot_import.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;
namespace fs = std::filesystem;

namespace {

const std::string kModels = std::string(CPWALK_SOURCE_DIR) + "/models/icub_like/";

// The tests' directories, removed when the test program ends.
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    std::error_code ec;
    for (const fs::path& d : dirs) fs::remove_all(d, ec);
  }
};

fs::path temp_dir(const std::string& name) {
  static TempDirs made;
  const fs::path p =
      fs::temp_directory_path() / ("cpwalk_import_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  made.dirs.push_back(p);
  return p;
}

mujoco::ImportResult import_icub_like(const std::string& name) {
  return mujoco::import_robot(kModels + "icub_like_source.xml",
                              load_robot_import_file(kModels + "import.yaml"),
                              temp_dir(name).string());
}

TEST(RobotImport, IcubLikeDerivesTheHandWrittenRobotYaml) {
  const mujoco::ImportResult r = import_icub_like("derive");
  const RobotDescription hand = load_robot_description_file(kModels + "robot.yaml");
  const RobotDescription& d = load_robot_description_file(r.robot_path);
  EXPECT_NEAR(d.mass, hand.mass, 1e-6);
  EXPECT_NEAR(d.com_height, hand.com_height, 1e-3);
  EXPECT_NEAR(d.foot_separation, hand.foot_separation, 1e-3);
  ASSERT_EQ(d.sole_polygon.size(), hand.sole_polygon.size());
  for (std::size_t i = 0; i < d.sole_polygon.size(); ++i)
    EXPECT_LT((d.sole_polygon[i] - hand.sole_polygon[i]).norm(), 1e-6) << i;
  // The derived controller settings are the shipped defaults (the ratios are the shipped robot's).
  const Scenario sc = load_scenario_file(r.controller_path);
  const WalkingControllerSettings def;
  EXPECT_DOUBLE_EQ(sc.controller.sampling_time, def.sampling_time);
  EXPECT_DOUBLE_EQ(sc.controller.step_duration, def.step_duration);
  EXPECT_NEAR(sc.controller.step_bounds.max_forward, def.step_bounds.max_forward, 0.011);
  EXPECT_NEAR(sc.controller.step_bounds.min_width, def.step_bounds.min_width, 1e-9);
  EXPECT_NEAR(sc.controller.step_bounds.max_width, def.step_bounds.max_width, 0.011);
  EXPECT_NEAR(sc.controller.step_bounds.max_turn, def.step_bounds.max_turn, 1e-9);
}

TEST(RobotImport, IcubLikeImportHasTheShippedModelsElementsAndKeyframe) {
  const mujoco::ImportResult r = import_icub_like("elements");
  char err[1000] = "";
  mjModel* a = mj_loadXML(r.model_path.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(a, nullptr) << err;
  mjModel* b = mj_loadXML((kModels + "icub_like.xml").c_str(), nullptr, err, sizeof err);
  ASSERT_NE(b, nullptr) << err;
  EXPECT_EQ(a->nq, b->nq);
  EXPECT_EQ(a->nu, b->nu);
  EXPECT_EQ(a->nsensor, b->nsensor);
  for (int i = 0; i < b->nsensor; ++i)
    EXPECT_GE(mj_name2id(a, mjOBJ_SENSOR, b->names + b->name_sensoradr[i]), 0)
        << b->names + b->name_sensoradr[i];
  for (int i = 0; i < b->nsite; ++i)
    EXPECT_GE(mj_name2id(a, mjOBJ_SITE, b->names + b->name_siteadr[i]), 0);
  for (int u = 0; u < b->nu; ++u) {
    const int v = mj_name2id(a, mjOBJ_ACTUATOR, b->names + b->name_actuatoradr[u]);
    ASSERT_GE(v, 0);
    EXPECT_DOUBLE_EQ(a->actuator_gainprm[v * mjNGAIN], b->actuator_gainprm[u * mjNGAIN]);
    EXPECT_DOUBLE_EQ(a->actuator_forcerange[2 * v + 1], b->actuator_forcerange[2 * u + 1]);
  }
  // The keyframe solved for the knee bend: the shipped one within 0.1 mm / 1e-4 rad.
  for (int i = 0; i < b->nq; ++i) EXPECT_NEAR(a->key_qpos[i], b->key_qpos[i], 1e-4) << i;
  mj_deleteModel(a);
  mj_deleteModel(b);
  const mujoco::RobotCheck c = mujoco::check_robot(fs::path(r.model_path).parent_path().string());
  for (const std::string& w : c.warnings) EXPECT_EQ(w.find("missing"), std::string::npos) << w;
  EXPECT_EQ(c.loads.size(), 12u);
}

TEST(RobotImport, ImportedIcubLikeStandsAndStepsInPlace) {
  const mujoco::ImportResult r = import_icub_like("walk");
  Scenario sc = load_scenario_file(r.controller_path);
  sc.mujoco.model = r.model_path;
  sc.duration = 2.0;
  sc.start_stepping = 100.0;
  const RunLog stand = mujoco::run_scenario_mujoco(sc);
  EXPECT_FALSE(stand.fallen);
  sc.duration = 5.0;
  sc.start_stepping = 0.0;
  const RunLog step = mujoco::run_scenario_mujoco(sc);
  EXPECT_FALSE(step.fallen) << "fell at " << step.fall_time;
  EXPECT_GE(step.steps, 6);
  const SegmentError e = tracking_error(step, 2.0, 5.0, 0, 0, 0);
  EXPECT_LT(std::hypot(e.vx, e.vy), 0.03) << "stepping in place drifts";
  // The same run on the shipped model: the imported one moves the same way (MuJoCo's saved XML
  // keeps 6 significant digits, hence not bit for bit).
  sc.mujoco.model.clear();
  const RunLog shipped = mujoco::run_scenario_mujoco(sc);
  ASSERT_EQ(shipped.rows(), step.rows());
  for (const char* c : {"com_x", "com_y", "lfoot_x", "rfoot_y"}) {
    const std::vector<double> a = step.column(c), b = shipped.column(c);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-3) << c << " row " << i;
  }
}

// ---------------------------------------------------------------- the iCub (models/icub)

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The text after the first comment (`cpwalk robot import` names the source's absolute path there).
std::string after_first_comment(const std::string& xml) {
  const std::size_t end = xml.find("-->");
  return end == std::string::npos ? xml : xml.substr(end + 3);
}

// models/icub ships what the import writes from icub.urdf and import.yaml: importing again
// gives the same model.xml, robot.yaml and controller.yaml.
TEST(RobotImport, IcubImportReproducesTheShippedFiles) {
  const std::string icub = std::string(CPWALK_SOURCE_DIR) + "/models/icub/";
  const mujoco::ImportResult r = mujoco::import_robot(
      icub + "icub.urdf", load_robot_import_file(icub + "import.yaml"), temp_dir("icub").string());
  EXPECT_EQ(after_first_comment(text_of(r.model_path)),
            after_first_comment(text_of(icub + "model.xml")));
  EXPECT_EQ(text_of(r.model_path).find("meshdir"), std::string::npos) << "no meshes, no paths";
  EXPECT_EQ(text_of(r.robot_path), text_of(icub + "robot.yaml"));
  EXPECT_EQ(text_of(r.controller_path), text_of(icub + "controller.yaml"));
  // iCub 2.5: 32 joints, 33.06 kg, 0.16 x 0.072 m soles.
  EXPECT_NEAR(r.derived.robot.mass, 33.06, 0.005);
  EXPECT_NEAR(r.derived.robot.sole_polygon[1].x() - r.derived.robot.sole_polygon[2].x(), 0.16,
              1e-6);
  EXPECT_NEAR(r.derived.robot.sole_polygon[1].y() - r.derived.robot.sole_polygon[0].y(), 0.072,
              1e-6);
  char err[1000] = "";
  mjModel* m = mj_loadXML(r.model_path.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  EXPECT_EQ(m->njnt, 33);  // the free joint and the 32 hinges
  EXPECT_EQ(m->nu, 32);
  mj_deleteModel(m);
}

// ---------------------------------------------------------------- a small URDF biped

std::string urdf_link(const std::string& name, double mass, const std::string& geom) {
  return "<link name=\"" + name + "\"><inertial><mass value=\"" + format_number(mass) +
         "\"/><inertia ixx=\"0.002\" iyy=\"0.002\" izz=\"0.002\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
         "</inertial>" +
         geom + "</link>\n";
}

std::string urdf_joint(const std::string& name, const std::string& parent, const std::string& child,
                       const std::string& xyz, const std::string& axis, const std::string& range) {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"" + axis +
         "\"/><limit lower=\"" + range.substr(0, range.find(' ')) + "\" upper=\"" +
         range.substr(range.find(' ') + 1) + "\" effort=\"50\" velocity=\"5\"/></joint>\n";
}

std::string box(const std::string& xyz, const std::string& size) {
  return "<collision><origin xyz=\"" + xyz + "\"/><geometry><box size=\"" + size +
         "\"/></geometry></collision>";
}

// 0.6 m tall biped: thigh and shank 0.25 m, foot 0.05 m below the ankle; the soles are links
// joined by a fixed joint to the ankle roll link, without collision geometry (as a URDF whose
// feet are meshes, dropped): the config adds the sole boxes.
std::string biped_urdf() {
  std::string u = "<robot name=\"biped\">\n" +
                  urdf_link("base", 6.0, box("0 0 0", "0.12 0.2 0.1")) +
                  urdf_link("torso", 4.0, box("0 0 0.15", "0.1 0.2 0.2")) +
                  "<joint name=\"torso_fixed\" type=\"fixed\"><parent link=\"base\"/><child "
                  "link=\"torso\"/><origin xyz=\"0 0 0.05\"/></joint>\n";
  for (const std::string s : {"l", "r"}) {
    const std::string y = s == "l" ? "0.08" : "-0.08";
    u += urdf_link(s + "_hip1", 0.2, "") + urdf_link(s + "_hip2", 0.2, "") +
         urdf_link(s + "_thigh", 1.5, box("0 0 -0.12", "0.06 0.06 0.2")) +
         urdf_link(s + "_shank", 1.0, box("0 0 -0.12", "0.05 0.05 0.2")) +
         urdf_link(s + "_ankle", 0.1, "") + urdf_link(s + "_foot_link", 0.4, "") +
         urdf_link(s + "_sole_link", 0.05, "");
    u += urdf_joint(s + "_hp", "base", s + "_hip1", "0 " + y + " -0.05", "0 1 0", "-1.5 1.5") +
         urdf_joint(s + "_hr", s + "_hip1", s + "_hip2", "0 0 0", "1 0 0", "-0.5 0.5") +
         urdf_joint(s + "_hy", s + "_hip2", s + "_thigh", "0 0 0", "0 0 1", "-0.5 0.5") +
         urdf_joint(s + "_kn", s + "_thigh", s + "_shank", "0 0 -0.25", "0 1 0", "0 2.0") +
         urdf_joint(s + "_ap", s + "_shank", s + "_ankle", "0 0 -0.25", "0 1 0", "-0.8 0.8") +
         urdf_joint(s + "_ar", s + "_ankle", s + "_foot_link", "0 0 0", "1 0 0", "-0.4 0.4") +
         "<joint name=\"" + s + "_sole_fixed\" type=\"fixed\"><parent link=\"" + s +
         "_foot_link\"/><child link=\"" + s + "_sole_link\"/></joint>\n";
  }
  return u + "</robot>\n";
}

std::string biped_config() {
  std::string c =
      "name: biped\nroot_body: base\nchest: torso\nknee_bend: 0.5\n"
      "servos: [{match: '', kp: 800, kv: 8, torque_limit: 50, damping: 1}]\n";
  for (const std::string s : {"l", "r"})
    c += std::string(s == "l" ? "left_leg" : "right_leg") + ":\n  hip_pitch: " + s +
         "_hp\n  hip_roll: " + s + "_hr\n  hip_yaw: " + s + "_hy\n  knee: " + s +
         "_kn\n  ankle_pitch: " + s + "_ap\n  ankle_roll: " + s + "_ar\n  foot: " + s +
         "_sole_link\n  sole_geom: ''\n  sole_box: [0.16, 0.08, 0.02]\n  sole_box_pos: [0.02, 0, "
         "-0.04]\n";
  return c;
}

// Imports (urdf, config) written to files; returns the result or throws.
mujoco::ImportResult import_biped(const std::string& name, const std::string& urdf,
                                  const std::string& config) {
  const fs::path dir = temp_dir(name);
  std::ofstream(dir / "biped.urdf") << urdf;
  return mujoco::import_robot((dir / "biped.urdf").string(),
                              parse_robot_import(config, "biped.yaml"), (dir / "out").string());
}

// The ConfigError's message of importing (urdf, config).
std::string import_error(const std::string& urdf, const std::string& config) {
  try {
    import_biped("error", urdf, config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(RobotImport, SmallUrdfBipedImportsWithAddedSoleBoxes) {
  const mujoco::ImportResult r = import_biped("biped", biped_urdf(), biped_config());
  const RobotDescription d = load_robot_description_file(r.robot_path);
  EXPECT_NEAR(d.mass, 6 + 4 + 2 * (0.2 + 0.2 + 1.5 + 1.0 + 0.1 + 0.4 + 0.05), 1e-6);
  EXPECT_NEAR(d.foot_separation, 0.16, 1e-6);
  EXPECT_NEAR(d.sole_polygon[1].x(), 0.08, 1e-6);
  EXPECT_NEAR(d.sole_polygon[1].y(), 0.04, 1e-6);
  // Straight legs put the CoM about 0.55 m up; a 0.5 rad knee bend lowers it a few cm.
  EXPECT_GT(d.com_height, 0.4);
  EXPECT_LT(d.com_height, r.derived.straight_com_height - 0.01);
  const mujoco::RobotCheck c = mujoco::check_robot(fs::path(r.model_path).parent_path().string());
  for (const std::string& w : c.warnings) EXPECT_EQ(w.find("missing"), std::string::npos) << w;
}

TEST(RobotImport, SmallUrdfBipedStandsAndStepsInPlaceWithTheDerivedSettings) {
  const mujoco::ImportResult r = import_biped("biped_walk", biped_urdf(), biped_config());
  Scenario sc = load_scenario_file(r.controller_path);
  sc.mujoco.model = r.model_path;
  sc.duration = 4.0;
  const RunLog step = mujoco::run_scenario_mujoco(sc);
  EXPECT_FALSE(step.fallen) << "fell at " << step.fall_time;
  EXPECT_GE(step.steps, 5);
}

TEST(RobotImport, CheckWarnsAboutAGeomOtherThanTheSolesOnTheFloor) {
  std::string urdf = biped_urdf();
  const std::string sole = "<link name=\"l_sole_link\"><inertial><mass value=\"0.05\"/>";
  const std::size_t at = urdf.find(sole);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = urdf.find("</link>", at);
  urdf.insert(end, box("0.02 0 -0.04", "0.16 0.08 0.02"));  // a second box where the sole is
  const mujoco::ImportResult r = import_biped("floor_geom", urdf, biped_config());
  const mujoco::RobotCheck c = mujoco::check_robot(fs::path(r.model_path).parent_path().string());
  bool warned = false;
  for (const std::string& w : c.warnings)
    warned |= w.find("of body l_foot reaches the floor") != std::string::npos;
  EXPECT_TRUE(warned) << mujoco::format_check(c);
}

// `s` with every occurrence of `from` replaced by `to`.
std::string replaced_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// The biped with a collision box in each sole link (a URDF's feet boxes, as icub-models'), and
// `boxes` of them in the left one.
std::string biped_urdf_with_foot_boxes(int boxes) {
  std::string urdf = biped_urdf();
  for (const std::string side : {"l", "r"}) {
    const std::string sole = "<link name=\"" + side + "_sole_link\"><inertial>";
    const std::size_t at = urdf.find(sole);
    const std::size_t end = urdf.find("</link>", at);
    for (int i = 0; i < (side == "l" ? boxes : 1); ++i)
      urdf.insert(end, box("0.02 0 -0.04", "0.16 0.08 0.02"));
  }
  return urdf;
}

TEST(RobotImport, FootsOnlyBoxIsTheSoleWithoutASoleBox) {
  const std::string config =
      replaced_all(replaced_all(biped_config(), "  sole_box: [0.16, 0.08, 0.02]\n", ""),
                   "  sole_box_pos: [0.02, 0, -0.04]\n", "");
  const mujoco::ImportResult r = import_biped("foot_box", biped_urdf_with_foot_boxes(1), config);
  const RobotDescription d = load_robot_description_file(r.robot_path);
  EXPECT_NEAR(d.sole_polygon[1].x(), 0.08, 1e-6);
  EXPECT_NEAR(d.sole_polygon[1].y(), 0.04, 1e-6);
  const mujoco::RobotCheck c = mujoco::check_robot(fs::path(r.model_path).parent_path().string());
  for (const std::string& w : c.warnings) EXPECT_EQ(w.find("floor"), std::string::npos) << w;
  const std::string two = import_error(biped_urdf_with_foot_boxes(2), config);
  EXPECT_NE(two.find("left_leg.sole_geom"), std::string::npos) << two;
  EXPECT_NE(two.find("(it has 2)"), std::string::npos) << two;
}

TEST(RobotImport, ZeroTorqueLimitTakesTheUrdfEffort) {
  const mujoco::ImportResult r = import_biped(
      "effort", biped_urdf(), replaced(biped_config(), "torque_limit: 50", "torque_limit: 0"));
  char err[1000] = "";
  mjModel* m = mj_loadXML(r.model_path.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  ASSERT_EQ(m->nu, 12);
  for (int a = 0; a < m->nu; ++a) EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a + 1], 50.0);
  mj_deleteModel(m);
  // An MJCF has no effort limits: 0 is then an error naming the group and the joint.
  RobotImportSettings c = load_robot_import_file(kModels + "import.yaml");
  c.servos[0].torque_limit = 0.0;
  try {
    mujoco::import_robot(kModels + "icub_like_source.xml", c, temp_dir("no_effort").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("servos[0].torque_limit = 0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("hip_pitch"), std::string::npos) << e.what();
  }
}

TEST(RobotImport, MissingSoleNamesTheField) {
  const std::string e = import_error(
      biped_urdf(), replaced(biped_config(), "sole_geom: ''\n  sole_box: [0.16, 0.08, 0.02]",
                             "sole_geom: l_sole"));
  EXPECT_NE(e.find("left_leg.sole_geom = \"l_sole\""), std::string::npos) << e;
  const std::string no_box =
      import_error(biped_urdf(), replaced(biped_config(), "sole_box: [0.16, 0.08, 0.02]", ""));
  EXPECT_NE(no_box.find("left_leg.sole_geom"), std::string::npos) << no_box;
}

TEST(RobotImport, JointOfTheConfigMissingInTheModelNamesIt) {
  const std::string e =
      import_error(biped_urdf(), replaced(biped_config(), "knee: r_kn", "knee: r_knee_pitch"));
  EXPECT_NE(e.find("right_leg.knee = \"r_knee_pitch\""), std::string::npos) << e;
  EXPECT_NE(e.find("a joint of the source model"), std::string::npos) << e;
}

TEST(RobotImport, NonPositiveMassNamesTheLink) {
  std::string urdf = biped_urdf();
  const std::string shank = "<link name=\"l_shank\"><inertial><mass value=\"1\"/>";
  const std::string e =
      import_error(replaced(urdf, shank, "<link name=\"l_shank\"><inertial><mass value=\"-1\"/>"),
                   biped_config());
  EXPECT_NE(e.find("link \"l_shank\" mass = -1"), std::string::npos) << e;
}

TEST(RobotImport, LegThatCannotReachTheCoMHeightIsAnError) {
  const std::string e = import_error(biped_urdf(), biped_config() + "com_height: 0.9\n");
  EXPECT_NE(e.find("com_height = 0.9"), std::string::npos) << e;
  EXPECT_NE(e.find("the legs cannot reach higher"), std::string::npos) << e;
}

TEST(RobotImport, UrdfMuJoCoRejectsIsAnErrorWithMuJoCosMessage) {
  const std::string e =
      import_error(replaced(biped_urdf(), "<child link=\"l_shank\"/>", "<child link=\"l_calf\"/>"),
                   biped_config());
  EXPECT_NE(e.find("source = \""), std::string::npos) << e;
  EXPECT_NE(e.find("biped.urdf\""), std::string::npos) << e;  // the user's file, not a copy
  EXPECT_NE(e.find("joint"), std::string::npos) << e;
  EXPECT_NE(e.find("MuJoCo"), std::string::npos) << e;
}

TEST(RobotImport, ConfigErrorsNameTheField) {
  EXPECT_THROW(parse_robot_import("name: x\n", "c.yaml"), ConfigError);
  try {
    parse_robot_import(replaced(biped_config(), "kp: 800", "kp: -1"), "c.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("servos[0].kp"), std::string::npos) << e.what();
  }
}

TEST(RobotImport, CheckWarnsAboutAMissingSensor) {
  const mujoco::ImportResult r = import_biped("check", biped_urdf(), biped_config());
  std::ifstream in(r.model_path);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(r.model_path) << replaced(xml, "name=\"imu_gyro\"", "name=\"gyro2\"");
  const mujoco::RobotCheck c = mujoco::check_robot(fs::path(r.model_path).parent_path().string());
  bool warned = false;
  for (const std::string& w : c.warnings) warned |= w == "missing imu_gyro";
  EXPECT_TRUE(warned) << mujoco::format_check(c);
}

}  // namespace
