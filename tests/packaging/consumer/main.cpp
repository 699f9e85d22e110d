// Downstream use of the installed cpwalk: construct the walking controller with default settings,
// feed it a standing state for a few cycles, and check the outputs are finite and ok.
// With --data-file REL it prints cpwalk::find_data_file(REL) instead (the packaging test runs it
// from PREFIX/bin to check that an installed program finds PREFIX/share/cpwalk first).
// Built twice by the packaging test: with CMake (find_package) and with pkg-config.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/io/data_paths.hpp"

namespace {

bool finite(double v) { return std::isfinite(v); }

bool outputs_finite(const cpwalk::ControllerOutput& o) {
  return finite(o.zmp_ref.x()) && finite(o.zmp_ref.y()) && finite(o.com_ref.x()) &&
         finite(o.com_ref.y()) && finite(o.com_ref.z()) && finite(o.com_velocity_ref.x()) &&
         finite(o.com_velocity_ref.y()) && finite(o.cp_ref.x()) && finite(o.cp_ref.y()) &&
         finite(o.yaw_ref) && finite(o.yaw_rate_ref) && finite(o.landing.x) &&
         finite(o.landing.y) && finite(o.landing.yaw) && finite(o.stance_foot.x) &&
         finite(o.stance_foot.y) && finite(o.phase);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--data-file") == 0) {
    const std::string path = cpwalk::find_data_file(argv[2]);
    std::printf("%s\n", path.c_str());
    return path.empty() ? 1 : 0;
  }
  try {
    cpwalk::WalkingControllerSettings s;
    cpwalk::RobotDescription r;
    cpwalk::WalkingController c(s, r);

    cpwalk::ControllerInput in;
    in.com = cpwalk::Vec3(0.0, 0.0, 0.53);
    in.com_velocity = cpwalk::Vec2(0.0, 0.0);
    in.left_foot = cpwalk::Pose2{0.0, 0.075, 0.0};
    in.right_foot = cpwalk::Pose2{0.0, -0.075, 0.0};
    in.command = cpwalk::VelocityCommand{};
    in.walk = true;

    const int cycles = 5;
    for (int k = 0; k < cycles; ++k) {
      in.time = k * s.sampling_time;
      const cpwalk::ControllerOutput& out = c.step(in);
      if (out.status != cpwalk::CycleStatus::kOk) {
        std::fprintf(stderr, "cycle %d: status %d (%.*s), expected kOk\n", k,
                     static_cast<int>(out.status), static_cast<int>(to_string(out.status).size()),
                     to_string(out.status).data());
        return 1;
      }
      if (!outputs_finite(out)) {
        std::fprintf(stderr, "cycle %d: non-finite output\n", k);
        return 1;
      }
    }
    const cpwalk::ControllerOutput& o = c.output();
    std::printf("cpwalk consumer: %d cycles ok; zmp_ref = (%.4f, %.4f), com_ref = (%.4f, %.4f)\n",
                cycles, o.zmp_ref.x(), o.zmp_ref.y(), o.com_ref.x(), o.com_ref.y());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpwalk consumer: exception: %s\n", e.what());
    return 1;
  }
}
