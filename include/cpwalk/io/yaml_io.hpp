#pragma once
/// @file
/// @brief YAML reading and writing of every settings struct (scenario, controller, robot,
/// simulator, QP).
///
/// Built on the structs' visit_fields(), so a field added there is read, written and documented
/// without touching this layer. yaml-cpp is a private dependency: it never appears here.
///
/// Reading rules (docs/scenarios.md, "Errors"):
///   - keys left out keep their defaults: a section overrides only the keys it names, at every
///     nesting level; lists (commands, pushes, forces, sole_polygon) are replaced as a whole and
///     each list element starts from the element's defaults;
///   - an unknown or duplicated key is an error naming the file, the line:column, the key path
///     and the known keys, e.g.
///     `walk.yaml:7:5: controller.weights.cp_trackin: unknown key (expected one of: ...)`
///   - a value of the wrong type is an error naming the file, line:column, key path and value,
///     `walk.yaml:4:9: commands[2].vx = "abc": expected a number`;
///     numbers, integers and booleans must be plain (unquoted) YAML scalars;
///   - malformed YAML, a missing file, an empty document or a top level that is not a map are
///     errors naming the file;
///   - after reading, the struct's validate() runs; its message is rethrown prefixed with the
///     file and the key path, e.g.
///     `walk.yaml: controller.step_duration = 0.5: expected a whole multiple of sampling_time`
///     (YAML's .nan / .inf are read as numbers and rejected here, with the field named).
///
/// Every error is a cpwalk::ConfigError (core/check.hpp).
///
/// Writing: to_yaml() emits every field (defaults included), doubles in the shortest form that
/// reads back bit-exactly, strings double-quoted, so that parse(to_yaml(s)) == s.

#include <string>
#include <string_view>

#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/settings/controller_settings.hpp"
#include "cpwalk/settings/plant_settings.hpp"
#include "cpwalk/settings/robot_import_settings.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/settings/sweep_settings.hpp"

namespace cpwalk {

// ---- Scenario (top level: name, duration, ..., controller:, robot:, lipm:) ----

/// @brief Reads, completes with defaults and validates a scenario file. `path` is used in messages.
Scenario load_scenario_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
Scenario parse_scenario(std::string_view yaml, std::string_view source_name = "<string>");
/// @brief The same over `base` instead of the defaults: what the YAML leaves out keeps `base`'s
/// value (lists the YAML gives replace `base`'s).
Scenario parse_scenario(std::string_view yaml, std::string_view source_name, const Scenario& base);
/// @brief A scenario file read over `base` (see the `parse_scenario` overload with a base).
Scenario load_scenario_file(const std::string& path, const Scenario& base);
/// @brief Every field of the scenario, nested settings included, as YAML.
std::string to_yaml(const Scenario& s);

// ---- Controller settings (the keys of a scenario's `controller:` section, at top level) ----

/// @brief Reads, completes with defaults and validates a controller settings file.
WalkingControllerSettings load_controller_settings_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
WalkingControllerSettings parse_controller_settings(std::string_view yaml,
                                                    std::string_view source_name = "<string>");
/// @brief Every field of the controller settings as YAML.
std::string to_yaml(const WalkingControllerSettings& s);

// ---- Robot description (the keys of a scenario's `robot:` section) ----

/// @brief Reads, completes with defaults and validates a robot description file.
RobotDescription load_robot_description_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
RobotDescription parse_robot_description(std::string_view yaml,
                                         std::string_view source_name = "<string>");
/// @brief Every field of the robot description as YAML.
std::string to_yaml(const RobotDescription& s);

// ---- Robot import config (`cpwalk robot import --config`, docs/porting.md) ----

/// @brief Reads and validates an import config file (errors name the file, the line and the key).
RobotImportSettings load_robot_import_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
RobotImportSettings parse_robot_import(std::string_view yaml,
                                       std::string_view source_name = "<string>");

// ---- Ideal-robot simulator settings (the keys of a scenario's `lipm:` section) ----

/// @brief Reads, completes with defaults and validates an ideal-robot simulator settings file.
LipmSimSettings load_lipm_settings_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
LipmSimSettings parse_lipm_settings(std::string_view yaml,
                                    std::string_view source_name = "<string>");
/// @brief Every field of the ideal-robot simulator settings as YAML.
std::string to_yaml(const LipmSimSettings& s);

// ---- QP solver settings (the keys of `controller.qp`) ----

/// @brief Reads, completes with defaults and validates a QP solver settings file.
qp::QpSettings load_qp_settings_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
qp::QpSettings parse_qp_settings(std::string_view yaml, std::string_view source_name = "<string>");
/// @brief Every field of the QP solver settings as YAML.
std::string to_yaml(const qp::QpSettings& s);

// ---- Push-recovery sweep settings (scenarios/sweep/, docs/sweep.md) ----

/// @brief Reads, completes with defaults and validates a sweep settings file (keys of
/// PushSweepSettings, `scenario:` a scenario map); ConfigError naming the file, the key path
/// ("sweep.phases") and the value.
PushSweepSettings load_sweep_settings_file(const std::string& path);
/// @brief Same from YAML text; `source_name` stands for the file name in messages.
PushSweepSettings parse_sweep_settings(std::string_view yaml,
                                       std::string_view source_name = "<string>");
/// @brief Every key of the sweep settings as YAML.
std::string to_yaml(const PushSweepSettings& s);

// ---- Files ----

/// @brief Writes `to_yaml(s)` to `path` (created or truncated). Throws ConfigError naming the
/// file when it cannot be written.
void save_yaml_file(const std::string& path, const Scenario& s);
/// @brief As save_yaml_file(const std::string&, const Scenario&), for controller settings.
void save_yaml_file(const std::string& path, const WalkingControllerSettings& s);
/// @brief As save_yaml_file(const std::string&, const Scenario&), for a robot description.
void save_yaml_file(const std::string& path, const RobotDescription& s);
/// @brief As save_yaml_file(const std::string&, const Scenario&), for ideal-robot settings.
void save_yaml_file(const std::string& path, const LipmSimSettings& s);
/// @brief As save_yaml_file(const std::string&, const Scenario&), for QP solver settings.
void save_yaml_file(const std::string& path, const qp::QpSettings& s);

// ---- Documentation ----

/// @brief The scenario key reference as a Markdown table (key path, type, unit, default, meaning),
/// one row per key, generated from visit_fields. List elements appear as `commands[].t`. This is
/// the table between the GENERATED markers of docs/scenarios.md.
std::string settings_reference_markdown();

}  // namespace cpwalk
