// The shipped robots' list and a scenario made for one robot (docs/robot_model.md, "Shipped
// robots").

#include "cpwalk/io/robots.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/yaml_io.hpp"

namespace cpwalk {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRobotList = "models/robots.yaml";

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

// `over`'s keys replace `base`'s; maps merge key by key, everything else is replaced.
void merge(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && base[key] && base[key].IsMap())
      merge(base[key], kv.second);
    else
      base[key] = kv.second;
  }
}

YAML::Node load_yaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail_field("robot file", in_quotes(path),
               std::string("a readable YAML file (") + e.what() + ")");
  }
}

}  // namespace

std::vector<ShippedRobot> parse_robot_list(std::string_view yaml, std::string_view source_name) {
  YAML::Node list;
  try {
    list = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    fail_field(std::string(source_name), "unreadable", std::string("YAML (") + e.what() + ")");
  }
  if (!list.IsSequence())
    fail_field(std::string(source_name), "not a list", "a YAML list of model paths");
  std::vector<ShippedRobot> out;
  for (const YAML::Node& n : list) {
    const std::string model = n.as<std::string>();
    out.push_back({fs::path(model).parent_path().filename().string(), model});
  }
  return out;
}

std::vector<ShippedRobot> shipped_robots() {
  const std::string path = find_data_file(kRobotList);
  if (path.empty()) fail_field("robot list", kRobotList, "a file found in the data directories");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<ShippedRobot> robots = parse_robot_list(text, path);
  for (ShippedRobot& r : robots) {
    const std::string found = find_data_file(r.model);
    if (found.empty())
      fail_field(path, in_quotes(r.model), "a model found in the data directories");
    r.model = found;
  }
  return robots;
}

ShippedRobot find_robot(const std::string& name_or_dir) {
  const fs::path p(name_or_dir);
  if (fs::is_directory(p) && fs::exists(p / "model.xml"))
    return {fs::absolute(p).filename().string(), (p / "model.xml").string()};
  if (fs::is_regular_file(p))
    return {fs::absolute(p).parent_path().filename().string(), p.string()};
  for (const ShippedRobot& r : shipped_robots())
    if (r.name == name_or_dir) return r;
  fail_field("--robot", in_quotes(name_or_dir),
             "a shipped robot (cpwalk robot list), an import directory or an MJCF file");
}

Scenario for_robot(const Scenario& sc, const std::string& model) {
  Scenario named = sc;
  named.mujoco.model = model;
  YAML::Node merged = YAML::Load(to_yaml(named));
  const fs::path dir = fs::path(model).parent_path();
  for (const char* file : {"controller.yaml", "overrides.yaml"})
    if (fs::exists(dir / file)) merge(merged, load_yaml((dir / file).string()));
  YAML::Emitter out;
  out << merged;
  return parse_scenario(out.c_str(), (dir / "controller.yaml").string());
}

OwnVelocityLimits own_velocity_limits(const std::string& model) {
  const fs::path file = fs::path(model).parent_path() / "overrides.yaml";
  if (!fs::exists(file)) return {};
  const YAML::Node limits = load_yaml(file.string())["controller"]["velocity_limits"];
  if (!limits.IsMap()) return {};
  return {static_cast<bool>(limits["vx"]), static_cast<bool>(limits["vy"])};
}

void scale_speeds(Scenario& sc, const WalkingControllerSettings& reference,
                  const OwnVelocityLimits& own) {
  auto forward = [](const WalkingControllerSettings& c) {
    return c.step_bounds.max_forward / c.step_duration;
  };
  auto lateral = [](const WalkingControllerSettings& c) {
    return (c.step_bounds.max_width - c.step_bounds.min_width) / c.step_duration;
  };
  const double kx = forward(sc.controller) / forward(reference);
  const double ky = lateral(sc.controller) / lateral(reference);
  VelocityLimits& limits = sc.controller.velocity_limits;
  if (!own.vx) limits.vx = reference.velocity_limits.vx * kx;
  if (!own.vy) limits.vy = reference.velocity_limits.vy * ky;
  for (CommandSegment& c : sc.commands) {
    c.vx = std::clamp(c.vx * kx, -limits.vx, limits.vx);
    c.vy = std::clamp(c.vy * ky, -limits.vy, limits.vy);
  }
}

}  // namespace cpwalk
