#pragma once
/// @file
/// @brief What `cpwalk serve` drives: a closed loop stepped one control cycle at a time, with
/// commands and pushes set between cycles, and the snapshot of its state that the viewer draws.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk::serve {

/// @brief A rigid shape of the robot, for the viewer (MuJoCo's geom types and sizes).
struct GeomInfo {
  std::string type;                        ///< "box", "sphere", "capsule", "cylinder", "ellipsoid"
  std::array<double, 3> size{0, 0, 0};     ///< MuJoCo's size: half-extents, radius, half-length (m)
  std::array<double, 4> rgba{1, 1, 1, 1};  ///< colour
};

/// @brief What does not change during a run: the plant, the period, the shapes and the sole.
struct Scene {
  std::string sim;              ///< "lipm" or "mujoco"
  double period = 0.04;         ///< s, control period T
  double step_duration = 0.64;  ///< s, T_sp
  double com_height = 0.53;     ///< m, z_c
  std::vector<GeomInfo> geoms;  ///< the robot's shapes (empty for the ideal robot)
  std::vector<Vec2> sole;       ///< m, the sole polygon in the sole frame
};

/// @brief The state after a control cycle (world frame unless stated).
struct LiveFrame {
  long cycle = 0;              ///< control cycles run
  double time = 0.0;           ///< s, simulated time at the end of the last cycle
  bool fallen = false;         ///< the robot has fallen (the run is over until a reset)
  int status = 0;              ///< CycleStatus of the last cycle
  int qp_status = 0;           ///< worst QpStatus of the two QPs
  int mode = 0;                ///< GaitMode
  int support = 2;             ///< Support: 0 left, 1 right, 2 double
  double cycle_us = 0.0;       ///< µs, the controller's cycle (both QPs)
  bool push_recovery = false;  ///< push recovery on
  Vec3 com{0, 0, 0};           ///< m, CoM (true state)
  Vec2 cp{0, 0};               ///< m, capture point
  Vec2 zmp{0, 0};              ///< m, ZMP applied
  Vec2 zmp_ref{0, 0};          ///< m, ZMP reference
  double yaw = 0.0;            ///< rad, trunk yaw
  /**@{*/
  Pose2 left_foot, right_foot, landing;  ///< feet on the ground and the planned landing
  /**@}*/
  Vec3 swing{0, 0, 0};                  ///< m, swing-foot reference
  std::array<Pose2, kMaxSteps> plan{};  ///< the next footsteps of the plan, after the landing
  int plan_count = 0;                   ///< valid entries of `plan`
  VelocityCommand requested;            ///< the command given to the controller
  VelocityCommand applied;              ///< after saturation and rate limiting
  Vec2 external_force{0, 0};            ///< N, external force this cycle
  std::vector<double> geom_poses;       ///< 7 per Scene::geoms entry: x y z qw qx qy qz
};

/// @brief A closed loop the server steps (docs/serve.md). Called from one thread only.
class LiveSimulation {
 public:
  virtual ~LiveSimulation() = default;
  /// @brief The shapes, period and sole.
  virtual const Scene& scene() const = 0;
  /// @brief From the next cycle on, this command (robot frame) replaces the scenario's.
  virtual void set_command(const VelocityCommand& command) = 0;
  /// @brief An impulse (N·s, world) on the CoM now, spread over `duration` s (0: instantaneous).
  virtual void push(const Vec2& impulse, double duration) = 0;
  /// @brief A horizontal force (N, world) on the hands from now for `duration` s.
  virtual void pull_hands(const Vec2& force, double duration) = 0;
  /// @brief One control cycle; false (nothing done) once the run is over (a fall, or its end).
  virtual bool step() = 0;
  /// @brief The state after the last cycle into `f` (its geom_poses sized by the caller).
  virtual void frame(LiveFrame& f) const = 0;
  /// @brief Ends the run and returns its log (log.csv and summary.json); nothing may follow.
  virtual RunLog finish() = 0;
};

/// @brief Makes a fresh run (the robot standing at the origin): the server's reset.
using LiveFactory = std::function<std::unique_ptr<LiveSimulation>()>;

}  // namespace cpwalk::serve
