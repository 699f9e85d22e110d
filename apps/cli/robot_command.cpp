#include "robot_command.hpp"

#include <iostream>

#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/robot_import.hpp"

namespace cpwalk::cli {

CLI::App* add_robot_command(CLI::App& app, RobotCommandOptions& o) {
  CLI::App* robot = app.add_subcommand("robot", "Import a humanoid (URDF/MJCF) and check it");
  robot->require_subcommand(1);
  o.import = robot->add_subcommand(
      "import", "Write the MJCF cpwalk simulates and its derived settings (docs/porting.md)");
  o.import->add_option("source", o.source, "ROBOT.urdf or ROBOT.xml (MJCF)")->required();
  o.import->add_option("--config", o.config, "Import config YAML (docs/porting.md)")->required();
  o.import->add_option("--out", o.out_dir, "Output directory")->required();
  o.check = robot->add_subcommand("check", "Print an imported robot's derived settings, warnings");
  o.check->add_option("dir", o.out_dir, "Import directory (model.xml, robot.yaml)")->required();
  o.list = robot->add_subcommand("list", "Print the shipped robots (models/robots.yaml)");
  return robot;
}

int run_robot_command(const RobotCommandOptions& o) {
  if (o.list->parsed()) {
    for (const ShippedRobot& r : shipped_robots()) std::cout << r.name << "  " << r.model << "\n";
    return 0;
  }
  if (o.import->parsed()) {
    const mujoco::ImportResult r =
        mujoco::import_robot(o.source, load_robot_import_file(o.config), o.out_dir);
    std::cout << "wrote " << r.model_path << "\n      " << r.robot_path << "\n      "
              << r.controller_path << "\n";
  }
  std::cout << mujoco::format_check(mujoco::check_robot(o.out_dir));
  return 0;
}

}  // namespace cpwalk::cli
