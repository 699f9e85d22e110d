#pragma once
/// @file
/// @brief The closed loops the server can drive, behind LiveSimulation.

#include <memory>

#include "cpwalk/serve/live_simulation.hpp"
#include "cpwalk/settings/scenario.hpp"

namespace cpwalk::serve {

/// @brief The ideal robot (LIPM) on `scenario` (validated here; throws ConfigError).
std::unique_ptr<LiveSimulation> make_lipm_live(const Scenario& scenario);

#ifdef CPWALK_SERVE_HAVE_MUJOCO
/// @brief The full robot (MuJoCo) on `scenario`, with its geoms (throws ConfigError).
std::unique_ptr<LiveSimulation> make_mujoco_live(const Scenario& scenario);
#endif

/// @brief The plan's footsteps after the landing (world), from the controller's last solve.
int plan_after_landing(const WalkingController& controller, std::array<Pose2, kMaxSteps>& plan);

/// @brief The frame fields every plant shares, from the controller's last output.
void controller_frame(const WalkingController& controller, LiveFrame& f);

}  // namespace cpwalk::serve
