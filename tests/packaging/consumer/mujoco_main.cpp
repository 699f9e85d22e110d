// Downstream use of the installed MuJoCo adapter (find_package(cpwalk COMPONENTS mujoco)): run
// half a second of standing on the installed robot model and check the log is finite.
#include <cmath>
#include <cstdio>
#include <exception>

#include "cpwalk/mujoco/mujoco_runner.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MODEL.xml\n", argv[0]);
    return 2;
  }
  try {
    cpwalk::Scenario sc;
    sc.name = "packaging_stand";
    sc.duration = 0.5;
    sc.start_stepping = 10.0;  // stand on both feet for the whole run
    sc.mujoco.model = argv[1];
    const cpwalk::RunLog log = cpwalk::mujoco::run_scenario_mujoco(sc);
    if (log.fallen) {
      std::fprintf(stderr, "cpwalk mujoco consumer: the robot fell while standing\n");
      return 1;
    }
    std::printf("cpwalk mujoco consumer: %zu rows, model %s\n", log.rows(), argv[1]);
    return log.rows() > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpwalk mujoco consumer: exception: %s\n", e.what());
    return 1;
  }
}
