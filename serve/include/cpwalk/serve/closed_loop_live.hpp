#pragma once
/// @file
/// @brief LiveSimulation over ClosedLoop (cpwalk/sim/closed_loop.hpp), for any Plant.

#include <functional>
#include <memory>
#include <vector>

#include "cpwalk/serve/live_simulation.hpp"
#include "cpwalk/sim/plant.hpp"

namespace cpwalk::serve {

/// @brief How a plant shows its shapes: once (describe) and after every cycle (poses: 7 numbers
/// per shape into a vector of that size). Empty: the page draws the ideal robot.
struct GeomHook {
  std::function<void(std::vector<GeomInfo>&)> describe;  ///< appends the shapes
  std::function<void(std::vector<double>&)> poses;       ///< x y z qw qx qy qz per shape
};

/// @brief `plant` driven by a ClosedLoop on `scenario` (validated; throws ConfigError).
std::unique_ptr<LiveSimulation> make_closed_loop_live(const Scenario& scenario,
                                                      std::unique_ptr<Plant> plant,
                                                      GeomHook hook = {});

}  // namespace cpwalk::serve
