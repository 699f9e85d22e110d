// Settings and scenario YAML I/O (io/yaml_io.hpp) and the settings' validate() rules.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/core/choice.hpp"
#include "cpwalk/core/reflect.hpp"
#include "cpwalk/io/yaml_io.hpp"

namespace cpwalk {
namespace {

using ::testing::HasSubstr;

// ------------------------------------------------------------------ field-generic helpers

/// Changes every field from its default while keeping the settings valid: doubles scaled by
/// 1 + 1e-6 (0 becomes 1e-3; 1, the top of the shares and gains in [0, 1], becomes 1 − 1e-6),
/// integers + 1, booleans flipped, strings suffixed, choices set to
/// their next allowed name, lists of
/// structs given two perturbed elements. Covers fields added later automatically.
struct Perturber {
  template <class T>
  void operator()(const char*, T& m, const char*) {
    perturb(m);
  }
  static void perturb(double& x) { x = x == 0.0 ? 1e-3 : x * (x == 1.0 ? 1.0 - 1e-6 : 1.0 + 1e-6); }
  template <class T>
  static void perturb(T& m) {
    if constexpr (std::is_same_v<T, bool>) {
      m = !m;
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
      m += 1;
    } else if constexpr (std::is_same_v<T, std::string>) {
      m += "_x";
    } else if constexpr (ChoiceField<T>) {  // the next allowed name
      const auto names = T::names();
      std::size_t i = 0;
      while (i < names.size() && !(m == names[i])) ++i;
      m = names[(i + 1) % names.size()];
    } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
      for (double& x : m) perturb(x);
    } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
      for (Vec2& p : m) {
        perturb(p.x());
        perturb(p.y());
      }
    } else if constexpr (StructList<T>) {
      for (int i = 0; i < 2; ++i) {
        typename T::value_type e{};
        perturb(e);
        m.push_back(e);
      }
    } else {
      Perturber p;
      visit_fields(p, m);
    }
  }
};

template <class T>
T perturbed() {
  T s{};
  Perturber::perturb(s);
  return s;
}

/// Leaf path → text of the value; a list of structs is one leaf.
struct Flattener {
  std::map<std::string, std::string>& out;
  std::string prefix;
  template <class T>
  void operator()(const char* name, T& m, const char*) {
    const std::string path = prefix + name;
    if constexpr (Visitable<T>) {
      Flattener sub{out, path + "."};
      visit_fields(sub, m);
    } else {
      out[path] = text(m);
    }
  }
  template <class T>
  static std::string text(T& m) {
    std::ostringstream os;
    os.precision(17);
    if constexpr (std::is_same_v<T, std::array<double, 3>>) {
      for (double x : m) os << x << ",";
    } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
      for (const Vec2& p : m) os << p.x() << "," << p.y() << ";";
    } else if constexpr (ChoiceField<T>) {
      os << m.str();
    } else if constexpr (StructList<T>) {
      os << m.size() << ":";
      for (auto& e : m) {
        std::map<std::string, std::string> sub;
        Flattener f{sub, ""};
        visit_fields(f, e);
        for (auto& [k, v] : sub) os << k << "=" << v << ";";
      }
    } else {
      os << m;
    }
    return os.str();
  }
};

template <class T>
std::map<std::string, std::string> flatten(T s) {
  std::map<std::string, std::string> out;
  Flattener f{out, ""};
  visit_fields(f, s);
  return out;
}

enum class Kind { kDouble, kInt, kBool, kUint, kString, kArray3, kPoints, kStructList, kMap };

struct KeyPath {
  std::string path;      ///< as in messages: "commands[0].vx"
  std::string doc_path;  ///< as in the reference: "commands[].vx"
  Kind kind;
};

/// Every key path of a struct; list elements are entered at index 0.
struct PathCollector {
  std::vector<KeyPath>& out;
  std::string prefix, doc_prefix;
  template <class T>
  void operator()(const char* name, T& m, const char*) {
    const std::string path = prefix + name, doc = doc_prefix + name;
    if constexpr (StructList<T>) {
      out.push_back({path, doc, Kind::kStructList});
      typename T::value_type e{};
      PathCollector sub{out, path + "[0].", doc + "[]."};
      visit_fields(sub, e);
    } else if constexpr (Visitable<T>) {
      out.push_back({path, doc, Kind::kMap});
      PathCollector sub{out, path + ".", doc + "."};
      visit_fields(sub, m);
    } else if constexpr (std::is_same_v<T, double>) {
      out.push_back({path, doc, Kind::kDouble});
    } else if constexpr (std::is_same_v<T, bool>) {
      out.push_back({path, doc, Kind::kBool});
    } else if constexpr (std::is_same_v<T, int>) {
      out.push_back({path, doc, Kind::kInt});
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      out.push_back({path, doc, Kind::kUint});
    } else if constexpr (std::is_same_v<T, std::string> || ChoiceField<T>) {
      out.push_back({path, doc, Kind::kString});
    } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
      out.push_back({path, doc, Kind::kArray3});
    } else {
      static_assert(std::is_same_v<T, std::vector<Vec2>>);
      out.push_back({path, doc, Kind::kPoints});
    }
  }
};

template <class T>
std::vector<KeyPath> key_paths() {
  std::vector<KeyPath> out;
  T s{};
  PathCollector c{out, "", ""};
  visit_fields(c, s);
  return out;
}

/// One-line flow YAML setting `path` (e.g. "commands[0].vx") to `value`:
/// {commands: [{vx: value}]}.
std::string flow_yaml(const std::string& path, const std::string& value) {
  std::string open, close;
  std::stringstream ss(path);
  std::string token;
  std::vector<std::string> tokens;
  while (std::getline(ss, token, '.')) tokens.push_back(token);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    std::string t = tokens[i];
    const bool list = t.ends_with("[0]");
    if (list) t.resize(t.size() - 3);
    open += "{" + t + ": ";
    if (list) open += "[";
    close = (list ? "]}" : "}") + close;
  }
  return open + value + close;
}

/// The ConfigError message of f(), or "" when f() does not throw.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string scenario_error(const std::string& yaml) {
  return error_of([&] { parse_scenario(yaml, "walk.yaml"); });
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

// ------------------------------------------------------------------ round trip

template <class T, class Parse>
void check_round_trip(Parse parse) {
  const T defaults{};
  const T p = perturbed<T>();
  const auto flat_default = flatten(defaults), flat_p = flatten(p);
  for (const auto& [path, value] : flat_default)
    EXPECT_NE(value, flat_p.at(path)) << path << " was not perturbed";
  ASSERT_NO_THROW(parse(to_yaml(p))) << to_yaml(p);
  EXPECT_EQ(parse(to_yaml(p)), p) << to_yaml(p);
  EXPECT_EQ(parse(to_yaml(defaults)), defaults) << to_yaml(defaults);
}

TEST(SettingsYamlRoundTrip, Scenario) {
  check_round_trip<Scenario>([](const std::string& y) { return parse_scenario(y, "rt.yaml"); });
}
TEST(SettingsYamlRoundTrip, Controller) {
  check_round_trip<WalkingControllerSettings>(
      [](const std::string& y) { return parse_controller_settings(y, "rt.yaml"); });
}
TEST(SettingsYamlRoundTrip, Robot) {
  check_round_trip<RobotDescription>(
      [](const std::string& y) { return parse_robot_description(y, "rt.yaml"); });
}
TEST(SettingsYamlRoundTrip, Lipm) {
  check_round_trip<LipmSimSettings>(
      [](const std::string& y) { return parse_lipm_settings(y, "rt.yaml"); });
}
TEST(SettingsYamlRoundTrip, Qp) {
  check_round_trip<qp::QpSettings>(
      [](const std::string& y) { return parse_qp_settings(y, "rt.yaml"); });
}

TEST(SettingsYamlRoundTrip, ThroughFiles) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cpwalk_test_settings_io_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "scenario.yaml").string();
  const Scenario s = perturbed<Scenario>();
  save_yaml_file(path, s);
  EXPECT_EQ(load_scenario_file(path), s);
  save_yaml_file(path, s.controller);
  EXPECT_EQ(load_controller_settings_file(path), s.controller);
  save_yaml_file(path, s.robot);
  EXPECT_EQ(load_robot_description_file(path), s.robot);
  save_yaml_file(path, s.lipm);
  EXPECT_EQ(load_lipm_settings_file(path), s.lipm);
  save_yaml_file(path, s.controller.qp);
  EXPECT_EQ(load_qp_settings_file(path), s.controller.qp);
  std::filesystem::remove_all(dir);
}

TEST(SettingsYamlRoundTrip, AwkwardStringsAndNumbers) {
  Scenario s;
  s.name = "with \"quotes\", a: colon, # hash, \\ and ~";
  s.robot.name = "true";
  s.forces.push_back({});
  s.forces[0].target = "null";
  s.commands.push_back({0.1, 1.0 / 3.0, -2e-17, 0.3});
  EXPECT_EQ(parse_scenario(to_yaml(s), "rt.yaml"), s) << to_yaml(s);
}

TEST(SettingsYamlSave, UnwritablePathIsAnError) {
  EXPECT_THAT(error_of([] { save_yaml_file("/nonexistent-dir/x.yaml", Scenario{}); }),
              HasSubstr("/nonexistent-dir/x.yaml"));
}

// ------------------------------------------------------------------ defaults and overrides

// parse_scenario over a base: what the YAML gives wins, what it leaves out keeps the base's value
// (not the default), a list it gives replaces the base's, and the result is validated.
TEST(ScenarioYaml, OverABaseTheFileWinsAndTheRestIsTheBases) {
  Scenario base;
  base.mujoco.state_feedback_gain = 0.5;
  base.controller.step_duration = 0.6;
  base.commands = {CommandSegment{0.0, 0.1, 0.0, 0.0}, CommandSegment{1.0, 0.0, 0.0, 0.0}};
  const Scenario s = parse_scenario(
      "controller: {step_duration: 0.64}\ncommands: [{t: 0, vx: 0.05}]\n", "over.yaml", base);
  EXPECT_EQ(s.controller.step_duration, 0.64);
  EXPECT_EQ(s.mujoco.state_feedback_gain, 0.5) << "the base's, not the default";
  ASSERT_EQ(s.commands.size(), 1u);
  EXPECT_EQ(s.commands[0].vx, 0.05);
  EXPECT_EQ(parse_scenario("{}", "empty.yaml", base), base);
  EXPECT_THAT(
      error_of([&] { parse_scenario("mujoco: {state_feedback_gain: 2}", "bad.yaml", base); }),
      HasSubstr("state_feedback_gain"));
}

TEST(ScenarioYaml, PartialOverrideKeepsDefaults) {
  const Scenario s = parse_scenario(R"(
name: partial
controller:
  weights:
    cp_tracking: 2.5
  qp:
    max_iterations: 50
robot:
  mass: 40
forces:
  - {t: 1, duration: 0.5, force: [10, 0, 0]}
)",
                                    "walk.yaml");
  Scenario expected;
  expected.name = "partial";
  expected.controller.weights.cp_tracking = 2.5;
  expected.controller.qp.max_iterations = 50;
  expected.robot.mass = 40;
  ExternalForce f;
  f.t = 1;
  f.duration = 0.5;
  f.force = {10, 0, 0};
  expected.forces.push_back(f);  // target keeps its default "com"
  EXPECT_EQ(s, expected);
}

TEST(ScenarioYaml, EmptyMapGivesDefaults) {
  EXPECT_EQ(parse_scenario("{}", "walk.yaml"), Scenario{});
  EXPECT_EQ(parse_scenario("controller: {}\ncommands: []\n", "walk.yaml"), Scenario{});
}

TEST(ScenarioYaml, ListsAreReplacedAsAWhole) {
  const RobotDescription r =
      parse_robot_description("sole_polygon: [[0.1, -0.05], [0.1, 0.05], [-0.1, 0]]\n", "r.yaml");
  ASSERT_EQ(r.sole_polygon.size(), 3u);
  EXPECT_EQ(r.sole_polygon[2], Vec2(-0.1, 0));
}

TEST(ControllerSettingsYaml, StandaloneFileUsesSectionKeys) {
  const auto c =
      parse_controller_settings("steps_in_horizon: 3\nweights: {yaw_rate: 2}\n", "c.yaml");
  WalkingControllerSettings expected;
  expected.steps_in_horizon = 3;
  expected.weights.yaw_rate = 2;
  EXPECT_EQ(c, expected);
}

// ------------------------------------------------------------------ unknown keys

TEST(ScenarioYaml, UnknownKeyNamesFileLinePathAndKnownKeys) {
  const std::string e = scenario_error("duration: 5\ncontroller:\n  weights:\n    cp_trackin: 1\n");
  EXPECT_THAT(e, HasSubstr("walk.yaml:4:5: controller.weights.cp_trackin: unknown key "
                           "(expected one of: cp_tracking, com_velocity, zmp_variation"));
}

TEST(ScenarioYaml, UnknownKeyAtEveryNestingLevel) {
  std::vector<std::string> maps = {""};
  for (const auto& k : key_paths<Scenario>())
    if (k.kind == Kind::kMap)
      maps.push_back(k.path);
    else if (k.kind == Kind::kStructList)
      maps.push_back(k.path + "[0]");
  ASSERT_GE(maps.size(), 11u);
  for (const auto& m : maps) {
    const std::string key = m.empty() ? "bogus_key" : m + ".bogus_key";
    const std::string e = scenario_error(flow_yaml(key, "1"));
    EXPECT_THAT(e, HasSubstr("walk.yaml:1:")) << key;
    EXPECT_THAT(e, HasSubstr(": " + key + ": unknown key (expected one of: ")) << key;
  }
}

TEST(SettingsYaml, UnknownKeyInStandaloneFiles) {
  EXPECT_THAT(error_of([] { parse_qp_settings("max_iter: 3\n", "qp.yaml"); }),
              HasSubstr("qp.yaml:1:1: max_iter: unknown key (expected one of: max_iterations, "
                        "time_limit, feasibility_tolerance, warm_start"));
  EXPECT_THAT(error_of([] { parse_lipm_settings("seed: 1\nnoise: 2\n", "l.yaml"); }),
              HasSubstr("l.yaml:2:1: noise: unknown key"));
  EXPECT_THAT(error_of([] { parse_robot_description("massa: 1\n", "r.yaml"); }),
              HasSubstr("r.yaml:1:1: massa: unknown key"));
  EXPECT_THAT(error_of([] { parse_controller_settings("qp: {tol: 1}\n", "c.yaml"); }),
              HasSubstr("c.yaml:1:6: qp.tol: unknown key"));
}

TEST(ScenarioYaml, DuplicateKeyIsAnError) {
  EXPECT_THAT(scenario_error("duration: 5\nduration: 6\n"),
              HasSubstr("walk.yaml:2:1: duration: duplicate key"));
}

// ------------------------------------------------------------------ wrong types

TEST(ScenarioYaml, TypeErrorNamesFileLineColumnPathAndValue) {
  const std::string e = scenario_error(R"(duration: 5
commands:
  - {t: 0, vx: 0.1}
  - {t: 1, vx: 0.2}
  - {t: 2, vx: abc}
)");
  EXPECT_THAT(e, HasSubstr("walk.yaml:5:16: commands[2].vx = \"abc\": expected a number"));
}

TEST(ScenarioYaml, TypeErrorsOfEachKind) {
  EXPECT_THAT(scenario_error("controller: {steps_in_horizon: 4.5}"),
              HasSubstr("controller.steps_in_horizon = 4.5: expected an integer"));
  EXPECT_THAT(scenario_error("controller:\n  qp:\n    warm_start: maybe\n"),
              HasSubstr("walk.yaml:3:17: controller.qp.warm_start = \"maybe\": expected true or "
                        "false"));
  EXPECT_THAT(scenario_error("lipm: {seed: -1}"), HasSubstr("lipm.seed = -1: expected an integer"));
  EXPECT_THAT(scenario_error("name: {a: 1}"), HasSubstr("name = {a: 1}: expected a string"));
  EXPECT_THAT(scenario_error("pushes: [{impulse: [1, 2]}]"),
              HasSubstr("pushes[0].impulse = [1, 2]: expected a list of 3 numbers"));
  EXPECT_THAT(scenario_error("pushes: [{impulse: [1, x, 2]}]"),
              HasSubstr("pushes[0].impulse[1] = \"x\": expected a number"));
  EXPECT_THAT(scenario_error("robot: {sole_polygon: [[1, 2], [1, 2, 3]]}"),
              HasSubstr("robot.sole_polygon[1] = [1, 2, 3]: expected a point [x, y]"));
  EXPECT_THAT(scenario_error("commands: 3"), HasSubstr("commands = 3: expected a list of maps"));
  EXPECT_THAT(scenario_error("commands: [3]"), HasSubstr("commands[0] = 3: expected a map"));
  EXPECT_THAT(scenario_error("controller: 5"), HasSubstr("controller = 5: expected a map"));
  EXPECT_THAT(scenario_error("duration: \"5\""), HasSubstr("duration = \"5\": expected a number"));
  EXPECT_THAT(scenario_error("duration:\n"), HasSubstr("walk.yaml:1:1: duration = null"));
  EXPECT_THAT(scenario_error("controller: {steps_in_horizon: 99999999999}"),
              HasSubstr("controller.steps_in_horizon = 99999999999: expected an integer"));
}

// A choice setting (core/choice.hpp) takes only its names; the reader's message lists them, and
// validate() rejects another name set in code the same way.
TEST(ScenarioYaml, AChoiceTakesOnlyItsNames) {
  EXPECT_THAT(scenario_error("mujoco: {integrator: RK4}"),
              HasSubstr("mujoco.integrator = \"RK4\": expected one of model, implicit or Euler"));
  EXPECT_THAT(scenario_error("mujoco: {integrator: [Euler]}"),
              HasSubstr("expected one of model, implicit or Euler"));
  for (std::string_view name : MujocoSimSettings{}.integrator.names()) {
    const Scenario sc = parse_scenario("mujoco: {integrator: " + std::string(name) + "}", "a");
    EXPECT_EQ(sc.mujoco.integrator, name);
    EXPECT_EQ(parse_scenario(to_yaml(sc), "b"), sc);
  }
  Scenario sc;
  sc.mujoco.integrator = "euler";  // the names are case-sensitive, as MuJoCo's
  try {
    sc.validate();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("integrator = \"euler\": expected one of model, implicit or "
                                    "Euler"));
  }
}

struct Two {
  static constexpr std::array<std::string_view, 2> kNames{"a", "b"};
};
struct Three {
  static constexpr std::array<std::string_view, 3> kNames{"a", "b", "c"};
};

TEST(Choice, NamesAndChecks) {
  EXPECT_EQ(Choice<Two>{}, "a");
  EXPECT_EQ(Choice<Two>::names_text(), "a or b");
  EXPECT_EQ(Choice<Three>::names_text(), "a, b or c");
  Choice<Three> c{"c"};
  EXPECT_TRUE(c.valid());
  EXPECT_NO_THROW(c.check("f"));
  c = "d";
  EXPECT_FALSE(c.valid());
  EXPECT_FALSE(c == "c");
  EXPECT_THROW(c.check("f"), ConfigError);
  EXPECT_FALSE(Choice<Three>::allowed(""));
}

TEST(ScenarioYaml, EveryScalarFieldRejectsAMap) {
  for (const auto& k : key_paths<Scenario>()) {
    if (k.kind == Kind::kMap || k.kind == Kind::kStructList) continue;
    EXPECT_THAT(scenario_error(flow_yaml(k.path, "{a: 1}")),
                HasSubstr(": " + k.path + " = {a: 1}: expected"))
        << k.path;
  }
}

// ------------------------------------------------------------------ malformed input

TEST(ScenarioYaml, MalformedYamlNamesTheFile) {
  EXPECT_THAT(scenario_error("duration: 5\ncontroller: [1, 2\n"),
              HasSubstr("walk.yaml:3:1: malformed YAML"));
  EXPECT_THAT(scenario_error("a: b: c\n"), HasSubstr("walk.yaml:1:5: malformed YAML"));
}

TEST(ScenarioYaml, TopLevelMustBeAMap) {
  EXPECT_THAT(scenario_error("- 1\n- 2\n"),
              HasSubstr("walk.yaml:1:1: expected a map of settings at the top level, got a list"));
  EXPECT_THAT(scenario_error("42\n"), HasSubstr("walk.yaml:1:1: expected a map of settings"));
  EXPECT_THAT(scenario_error(""), HasSubstr("walk.yaml: empty document"));
  EXPECT_THAT(scenario_error("# only a comment\n"), HasSubstr("walk.yaml: empty document"));
  EXPECT_THAT(scenario_error("duration: 1\n---\nduration: 2\n"),
              HasSubstr("walk.yaml: 2 YAML documents"));
}

TEST(ScenarioYaml, MissingFileNamesTheFile) {
  EXPECT_THAT(error_of([] { load_scenario_file("/nonexistent/walk.yaml"); }),
              HasSubstr("/nonexistent/walk.yaml: cannot open the file"));
  EXPECT_THAT(error_of([] { load_controller_settings_file("/nonexistent/c.yaml"); }),
              HasSubstr("/nonexistent/c.yaml: cannot open"));
  EXPECT_THAT(error_of([] { load_scenario_file(std::filesystem::temp_directory_path()); }),
              HasSubstr("is a directory"));
}

// ------------------------------------------------------------------ NaN / inf

TEST(ScenarioYaml, NonFiniteNumbersAreRejectedWithTheFieldNamed) {
  for (const auto& k : key_paths<Scenario>()) {
    if (k.kind != Kind::kDouble) continue;
    for (const char* v : {".nan", ".inf", "-.inf", ".NaN", "+.Inf"}) {
      const std::string e = scenario_error(flow_yaml(k.path, v));
      EXPECT_THAT(e, HasSubstr("walk.yaml: " + k.path + " = ")) << k.path << " " << v;
    }
  }
  EXPECT_THAT(scenario_error("pushes: [{impulse: [0, .nan, 0]}]"),
              HasSubstr("walk.yaml: pushes[0].impulse[1] = nan: expected a finite number"));
  EXPECT_THAT(scenario_error("forces: [{torque: [0, 0, .inf]}]"),
              HasSubstr("walk.yaml: forces[0].torque[2] = inf"));
  EXPECT_THAT(scenario_error("robot: {sole_polygon: [[.nan, 1], [0, 1], [1, 1]]}"),
              HasSubstr("walk.yaml: robot.sole_polygon[0] = [nan, 1]: expected finite"));
}

// ------------------------------------------------------------------ validation through files

TEST(ScenarioYaml, ValidationErrorsArePrefixedWithFileAndPath) {
  EXPECT_THAT(scenario_error("controller:\n  step_duration: 0.5\n"),
              HasSubstr("walk.yaml: controller.step_duration = 0.5: expected a whole multiple of "
                        "sampling_time (0.04)"));
  EXPECT_THAT(scenario_error("duration: -1"), HasSubstr("walk.yaml: duration = -1: expected"));
  EXPECT_THAT(error_of([] { parse_robot_description("mass: 0", "r.yaml"); }),
              HasSubstr("r.yaml: mass = 0: expected"));
  EXPECT_THAT(error_of([] { parse_qp_settings("max_iterations: -1", "qp.yaml"); }),
              HasSubstr("qp.yaml: max_iterations = -1: expected"));
  EXPECT_THAT(error_of([] { parse_lipm_settings("time_step: 0", "l.yaml"); }),
              HasSubstr("l.yaml: time_step = 0: expected"));
  EXPECT_THAT(error_of([] { parse_controller_settings("qp: {time_limit: -1}", "c.yaml"); }),
              HasSubstr("c.yaml: qp.time_limit = -1: expected"));
}

// ------------------------------------------------------------------ validate() rules

template <class T>
std::string validate_error(const T& s) {
  return error_of([&] { s.validate(); });
}

TEST(ControllerSettingsValidate, DefaultsAreValid) {
  const WalkingControllerSettings s;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.samples_per_step(), 16);
  EXPECT_EQ(s.horizon_samples(), 64);
}

TEST(ControllerSettingsValidate, EachRule) {
  using W = WalkingControllerSettings;
  struct Case {
    const char* expect;
    std::function<void(W&)> change;
  };
  const std::vector<Case> cases = {
      {"sampling_time = 0: expected", [](W& s) { s.sampling_time = 0; }},
      {"sampling_time = -0.04: expected", [](W& s) { s.sampling_time = -0.04; }},
      {"step_duration = -1: expected", [](W& s) { s.step_duration = -1; }},
      {"step_duration = 0.5: expected a whole multiple of sampling_time (0.04)",
       [](W& s) { s.step_duration = 0.5; }},
      {"step_duration = 0.02: expected a whole multiple", [](W& s) { s.step_duration = 0.02; }},
      {"steps_in_horizon = 2: expected an integer in [3, 10]",
       [](W& s) { s.steps_in_horizon = 2; }},
      {"steps_in_horizon = 11: expected", [](W& s) { s.steps_in_horizon = 11; }},
      {"weights.cp_tracking = 0: expected", [](W& s) { s.weights.cp_tracking = 0; }},
      {"weights.com_velocity = 0: expected", [](W& s) { s.weights.com_velocity = 0; }},
      {"weights.zmp_variation = 0: expected", [](W& s) { s.weights.zmp_variation = 0; }},
      {"weights.yaw_rate = -1: expected", [](W& s) { s.weights.yaw_rate = -1; }},
      {"weights.yaw_rate_stride = -1: expected", [](W& s) { s.weights.yaw_rate_stride = -1; }},
      {"weights.yaw_jerk = 0: expected", [](W& s) { s.weights.yaw_jerk = 0; }},
      {"weights.foot_yaw = 0: expected", [](W& s) { s.weights.foot_yaw = 0; }},
      {"step_bounds.max_forward = 0: expected", [](W& s) { s.step_bounds.max_forward = 0; }},
      {"step_bounds.max_backward = 0: expected", [](W& s) { s.step_bounds.max_backward = 0; }},
      {"step_bounds.min_width = 0: expected", [](W& s) { s.step_bounds.min_width = 0; }},
      {"step_bounds.max_width = 0.15: expected a number > step_bounds.min_width (0.155)",
       [](W& s) { s.step_bounds.max_width = 0.15; }},
      {"step_bounds.max_turn = 0: expected", [](W& s) { s.step_bounds.max_turn = 0; }},
      {"step_bounds.sole_clearance = -0.01: expected",
       [](W& s) { s.step_bounds.sole_clearance = -0.01; }},
      {"step_bounds.max_turn = 1.6: expected a number in (0, pi/2]",
       [](W& s) { s.step_bounds.max_turn = 1.6; }},
      {"velocity_limits.vx = -0.1: expected", [](W& s) { s.velocity_limits.vx = -0.1; }},
      {"velocity_limits.vy = -0.1: expected", [](W& s) { s.velocity_limits.vy = -0.1; }},
      {"velocity_limits.wz = -0.1: expected", [](W& s) { s.velocity_limits.wz = -0.1; }},
      {"velocity_limits.vx = 0.3: expected vx * step_duration (0.192) <= step_bounds.max_forward",
       [](W& s) { s.velocity_limits.vx = 0.3; }},
      {"velocity_limits.vx = 0.22: expected vx * step_duration (0.1408) <= "
       "step_bounds.max_backward (0.1)",
       [](W& s) { s.step_bounds.max_backward = 0.1; }},
      {"velocity_limits.vy = 0.05: expected vy * 2 * step_duration",
       [](W& s) { s.velocity_limits.vy = 0.05; }},
      {"velocity_limits.wz = 1: expected wz * step_duration (0.64) <= step_bounds.max_turn",
       [](W& s) { s.velocity_limits.wz = 1; }},
      {"cop_margin = -0.001: expected", [](W& s) { s.cop_margin = -0.001; }},
      {"swing_apex = -0.01: expected", [](W& s) { s.swing_apex = -0.01; }},
      {"landing_freeze_time = -0.01: expected", [](W& s) { s.landing_freeze_time = -0.01; }},
      {"landing_freeze_time = 0.64: expected a number < step_duration (0.64)",
       [](W& s) { s.landing_freeze_time = 0.64; }},
      {"swing_max_speed = 0: expected", [](W& s) { s.swing_max_speed = 0; }},
      {"early_touchdown_window = -0.04: expected a number in [0, step_duration / 2 (0.32)]",
       [](W& s) { s.early_touchdown_window = -0.04; }},
      {"early_touchdown_window = 0.4: expected", [](W& s) { s.early_touchdown_window = 0.4; }},
      {"early_touchdown_window = nan: expected", [](W& s) { s.early_touchdown_window = kNaN; }},
      {"late_touchdown_max_cycles = -1: expected", [](W& s) { s.late_touchdown_max_cycles = -1; }},
      {"late_touchdown_max_cycles = 26: expected", [](W& s) { s.late_touchdown_max_cycles = 26; }},
      {"standing_cp_gain = 0: expected", [](W& s) { s.standing_cp_gain = 0; }},
      {"qp.max_iterations = -1: expected an integer >= 0", [](W& s) { s.qp.max_iterations = -1; }},
      {"qp.time_limit = -1: expected", [](W& s) { s.qp.time_limit = -1; }},
      {"qp.feasibility_tolerance = 0: expected", [](W& s) { s.qp.feasibility_tolerance = 0; }},
      {"qp.dependency_tolerance = 1: expected a number in (0, 1)",
       [](W& s) { s.qp.dependency_tolerance = 1; }},
      {"weights.cp_tracking = nan: expected", [](W& s) { s.weights.cp_tracking = kNaN; }},
  };
  for (const auto& c : cases) {
    W s;
    c.change(s);
    EXPECT_THAT(validate_error(s), HasSubstr(c.expect));
  }
  W zero_stride;
  zero_stride.weights.yaw_rate_stride = 0;  // allowed
  EXPECT_NO_THROW(zero_stride.validate());
  W standing_only;
  standing_only.velocity_limits = {0, 0, 0};
  EXPECT_NO_THROW(standing_only.validate());
}

TEST(RobotDescriptionValidate, DefaultsAreValid) {
  const RobotDescription r;
  EXPECT_NO_THROW(r.validate());
  EXPECT_DOUBLE_EQ(r.omega(), std::sqrt(9.81 / 0.53));
}

TEST(RobotDescriptionValidate, EachRule) {
  using R = RobotDescription;
  struct Case {
    const char* expect;
    std::function<void(R&)> change;
  };
  const std::vector<Case> cases = {
      {"mass = 0: expected", [](R& r) { r.mass = 0; }},
      {"com_height = -0.5: expected", [](R& r) { r.com_height = -0.5; }},
      {"gravity = 0: expected", [](R& r) { r.gravity = 0; }},
      {"sole_polygon = 2 vertices: expected at least 3 vertices",
       [](R& r) {
         r.sole_polygon = {{0.1, 0}, {-0.1, 0}};
       }},
      {"sole_polygon[1] = [inf, 0.036]: expected finite coordinates",
       [](R& r) { r.sole_polygon[1].x() = kInf; }},
      {"sole_polygon[0] = [-0.08, -0.036]: expected a vertex of a convex counter-clockwise "
       "polygon (the boundary turns clockwise here)",
       [](R& r) { std::reverse(r.sole_polygon.begin(), r.sole_polygon.end()); }},
      {"sole_polygon[1] = [0, -0.01]: expected a vertex of a convex",  // dent in the sole
       [](R& r) {
         r.sole_polygon = {
             {0.08, -0.036}, {0, -0.01}, {0.08, 0.036}, {-0.08, 0.036}, {-0.08, -0.036}};
       }},
      {"sole_polygon = a polygon winding 2 times: expected a simple convex",  // pentagram
       [](R& r) {
         r.sole_polygon.clear();
         for (int k = 0; k < 5; ++k) {
           const double a = 4.0 * M_PI * k / 5.0;
           r.sole_polygon.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a));
         }
       }},
      {"expected the sole origin [0, 0] strictly inside",
       [](R& r) {
         for (auto& v : r.sole_polygon) v.x() += 0.1;
       }},
      {"expected the sole origin [0, 0] strictly inside",  // origin on an edge
       [](R& r) {
         for (auto& v : r.sole_polygon) v.y() += 0.036;
       }},
      {"foot_separation = 0: expected", [](R& r) { r.foot_separation = 0; }},
      {"foot_separation = 0.05: expected a number >= the sole's lateral extent (0.072)",
       [](R& r) { r.foot_separation = 0.05; }},
  };
  for (const auto& c : cases) {
    R r;
    c.change(r);
    EXPECT_THAT(validate_error(r), HasSubstr(c.expect));
  }
  R triangle;
  triangle.sole_polygon = {{0.1, -0.03}, {0.1, 0.03}, {-0.1, 0}};
  EXPECT_NO_THROW(triangle.validate());
}

TEST(LipmSimSettingsValidate, EachRule) {
  using L = LipmSimSettings;
  EXPECT_NO_THROW(L{}.validate());
  struct Case {
    const char* expect;
    std::function<void(L&)> change;
  };
  const std::vector<Case> cases = {
      {"time_step = 0: expected", [](L& s) { s.time_step = 0; }},
      {"mass_scale = 0: expected", [](L& s) { s.mass_scale = 0; }},
      {"com_height_scale = -1: expected", [](L& s) { s.com_height_scale = -1; }},
      {"noise_com_position = -1: expected", [](L& s) { s.noise_com_position = -1; }},
      {"noise_com_velocity = -1: expected", [](L& s) { s.noise_com_velocity = -1; }},
      {"noise_zmp = -1: expected", [](L& s) { s.noise_zmp = -1; }},
      {"delay_cycles = -1: expected", [](L& s) { s.delay_cycles = -1; }},
      {"fall_com_distance = 0: expected", [](L& s) { s.fall_com_distance = 0; }},
  };
  for (const auto& c : cases) {
    L s;
    c.change(s);
    EXPECT_THAT(validate_error(s), HasSubstr(c.expect));
  }
}

TEST(QpSettingsValidate, EachRule) {
  EXPECT_NO_THROW(qp::validate_settings(qp::QpSettings{}));
  qp::QpSettings s;
  s.max_iterations = -1;
  EXPECT_THAT(error_of([&] { qp::validate_settings(s); }), HasSubstr("max_iterations = -1"));
  s = {};
  s.time_limit = -1;
  EXPECT_THAT(error_of([&] { qp::validate_settings(s); }), HasSubstr("time_limit = -1"));
  s = {};
  s.feasibility_tolerance = kNaN;
  EXPECT_THAT(error_of([&] { qp::validate_settings(s); }),
              HasSubstr("feasibility_tolerance = nan"));
}

TEST(ScenarioValidate, EachRule) {
  using S = Scenario;
  EXPECT_NO_THROW(S{}.validate());
  struct Case {
    const char* expect;
    std::function<void(S&)> change;
  };
  const std::vector<Case> cases = {
      {"duration = 0: expected", [](S& s) { s.duration = 0; }},
      {"duration = inf: expected", [](S& s) { s.duration = kInf; }},
      {"start_stepping = -1: expected", [](S& s) { s.start_stepping = -1; }},
      {"commands[1].vx = nan: expected a finite number",
       [](S& s) {
         s.commands = {{0, 0.1, 0, 0}, {1, kNaN, 0, 0}};
       }},
      {"commands[1].t = 1: expected a time >= commands[0].t (2)",
       [](S& s) {
         s.commands = {{2, 0.1, 0, 0}, {1, 0, 0, 0}};
       }},
      {"pushes[0].t = -1: expected",
       [](S& s) {
         s.pushes = {{-1, {1, 0, 0}, 0}};
       }},
      {"pushes[0].impulse[2] = nan: expected",
       [](S& s) {
         s.pushes = {{1, {1, 0, kNaN}, 0}};
       }},
      {"pushes[0].duration = -0.1: expected",
       [](S& s) {
         s.pushes = {{1, {1, 0, 0}, -0.1}};
       }},
      {"forces[0].t = -1: expected",
       [](S& s) {
         s.forces.resize(1);
         s.forces[0].t = -1;
       }},
      {"forces[0].duration = -1: expected",
       [](S& s) {
         s.forces.resize(1);
         s.forces[0].duration = -1;
       }},
      {"forces[0].target = \"\": expected com, hands or a body name",
       [](S& s) {
         s.forces.resize(1);
         s.forces[0].target = "";
       }},
      {"forces[0].force[0] = inf: expected",
       [](S& s) {
         s.forces.resize(1);
         s.forces[0].force[0] = kInf;
       }},
      {"forces[0].torque[1] = nan: expected",
       [](S& s) {
         s.forces.resize(1);
         s.forces[0].torque[1] = kNaN;
       }},
      {"controller.step_duration = 0.5: expected", [](S& s) { s.controller.step_duration = 0.5; }},
      {"robot.mass = 0: expected", [](S& s) { s.robot.mass = 0; }},
      {"lipm.time_step = 0: expected", [](S& s) { s.lipm.time_step = 0; }},
      {"lipm.time_step = 0.003: expected a divisor of controller.sampling_time (0.04)",
       [](S& s) { s.lipm.time_step = 0.003; }},
  };
  for (const auto& c : cases) {
    S s;
    c.change(s);
    EXPECT_THAT(validate_error(s), HasSubstr(c.expect));
  }
  S equal_times;
  equal_times.commands = {{1, 0.1, 0, 0}, {1, 0.2, 0, 0}};  // non-decreasing is enough
  EXPECT_NO_THROW(equal_times.validate());
}

TEST(ScenarioCommand, PiecewiseConstantFromT) {
  Scenario s;
  EXPECT_EQ(s.command_at(3.0), CommandSegment{});
  s.commands = {{1.0, 0.1, 0.0, 0.0}, {2.0, 0.2, 0.01, 0.1}, {2.0, 0.15, 0, 0}, {4.0, 0, 0, 0}};
  EXPECT_EQ(s.command_at(0.5).vx, 0.0);
  EXPECT_EQ(s.command_at(1.0).vx, 0.1);
  EXPECT_EQ(s.command_at(1.999).vx, 0.1);
  EXPECT_EQ(s.command_at(2.0).vx, 0.15);  // the last of equal times wins
  EXPECT_EQ(s.command_at(3.9).vx, 0.15);
  EXPECT_EQ(s.command_at(100.0).vx, 0.0);
}

// ------------------------------------------------------------------ repository files

TEST(ScenarioFiles, EveryRepositoryScenarioLoads) {
  const std::filesystem::path dir = CPWALK_SOURCE_DIR "/scenarios";
  int count = 0;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".yaml" && ext != ".yml")) continue;
      ++count;
      EXPECT_NO_THROW(load_scenario_file(entry.path().string())) << entry.path();
      try {
        load_scenario_file(entry.path().string());
      } catch (const ConfigError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
  EXPECT_GE(count, 8) << "the shipped scenarios/*.yaml";
}

TEST(SettingsReference, TableListsEveryKeyPath) {
  const std::string md = settings_reference_markdown();
  for (const auto& k : key_paths<Scenario>())
    EXPECT_THAT(md, HasSubstr("| `" + k.doc_path + "` |")) << k.doc_path;
}

TEST(SettingsReference, ScenariosDocExampleLoads) {
  const std::string text = read_text(CPWALK_SOURCE_DIR "/docs/scenarios.md");
  const auto b = text.find("```yaml\n");
  ASSERT_NE(b, std::string::npos);
  const auto e = text.find("```", b + 8);
  ASSERT_NE(e, std::string::npos);
  Scenario s;
  ASSERT_NO_THROW(s = parse_scenario(text.substr(b + 8, e - b - 8), "docs/scenarios.md"));
  EXPECT_EQ(s.commands.size(), 3u);
  EXPECT_EQ(s.forces.at(0).target, "com");
}

// The table in docs/scenarios.md is generated: run with CPWALK_UPDATE_DOCS=1 to rewrite it.
TEST(SettingsReference, ScenariosDocCoversEveryKeyPath) {
  const std::filesystem::path doc = CPWALK_SOURCE_DIR "/docs/scenarios.md";
  std::string text = read_text(doc);
  ASSERT_FALSE(text.empty()) << doc;
  const std::string begin = "<!-- BEGIN GENERATED settings_reference_markdown() -->\n";
  const std::string end = "<!-- END GENERATED -->";
  auto b = text.find(begin), e = text.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const char* update = std::getenv("CPWALK_UPDATE_DOCS");
  if (update != nullptr && std::string(update) == "1") {
    text = text.substr(0, b + begin.size()) + settings_reference_markdown() + text.substr(e);
    std::ofstream(doc, std::ios::binary) << text;
    e = text.find(end);
  }
  for (const auto& k : key_paths<Scenario>())
    EXPECT_THAT(text, HasSubstr("`" + k.doc_path + "`")) << k.doc_path << " missing from " << doc;
  EXPECT_EQ(text.substr(b + begin.size(), e - b - begin.size()), settings_reference_markdown())
      << "docs/scenarios.md is out of date: rerun with CPWALK_UPDATE_DOCS=1";
}

}  // namespace
}  // namespace cpwalk
