// The smallest closed loop: default settings, the walking controller, the ideal LIPM robot.
// Walks forward at 0.1 m/s for 10 s and prints where the CoM ended.
#include <cstdio>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

int main() {
  const cpwalk::WalkingControllerSettings settings;  // paper's values (docs/formulation.md)
  const cpwalk::RobotDescription robot;              // iCub-like: 33 kg, z_c = 0.53 m
  cpwalk::WalkingController controller(settings, robot);
  cpwalk::LipmSimulator robot_sim(robot, cpwalk::LipmSimSettings{});
  for (int k = 0; k < 250; ++k) {
    cpwalk::ControllerInput in = robot_sim.measure();  // CoM, velocity, yaw, feet
    in.time = k * settings.sampling_time;
    in.command = {0.1, 0.0, 0.0};  // vx, vy (m/s), yaw rate (rad/s), robot frame
    const cpwalk::ControllerOutput& out = controller.step(in);
    robot_sim.advance(out, settings.sampling_time);  // applies out.zmp_ref, places the feet
  }
  const auto& s = robot_sim.state();
  std::printf("CoM at (%.3f, %.3f) m after 10 s, %s\n", s.com.x(), s.com.y(),
              s.fallen ? "fell" : "walking");
  return s.fallen || s.com.x() < 0.7 ? 1 : 0;
}
