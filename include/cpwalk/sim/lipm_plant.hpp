#pragma once
/// @file
/// @brief The ideal robot as a Plant: LipmSimulator with the scenario's pushes and forces, ideal
/// wrist sensors and the felt ZMP error a position-controlled robot measures.

#include <vector>

#include "cpwalk/sim/lipm_simulator.hpp"
#include "cpwalk/sim/plant.hpp"

namespace cpwalk {

/// @brief The ideal robot (lipm_simulator.hpp) driven by ClosedLoop.
class LipmPlant final : public Plant {
 public:
  /// @brief The scenario's robot, `lipm` settings, pushes and forces (validated by the caller).
  explicit LipmPlant(const Scenario& scenario);

  std::string name() const override { return "lipm"; }
  const RobotDescription& robot() const override { return robot_; }
  std::size_t log_column_count() const override { return kCommonColumnCount; }
  ControllerInput measure(double t, const ControllerOutput& last) override;
  InteractionSensing sense_interaction(double t, const ControllerInput& in) override;
  PlantStep advance(const ControllerInput& in, const ControllerOutput& out) override;
  bool supports_variable_period() const override { return true; }
  PlantStep advance_checked(const ControllerInput& in, const ControllerOutput& out, double period,
                            double check_interval, const WalkingController& ctrl,
                            double& elapsed) override;
  void write_log(LogRow& row) const override;
  void add_push(const Push& push) override;
  void add_force(const ExternalForce& force) override;

  /// @brief The simulator (true state).
  const LipmSimulator& simulator() const { return sim_; }

 private:
  RobotDescription robot_;
  LipmSimSettings settings_;
  double period_;
  double last_period_;  // s, the duration of the last cycle (the felt ZMP error)
  LipmSimulator sim_;
  std::vector<Push> pushes_;
  std::vector<ExternalForce> forces_;
  // the previous cycle's measured input and applied ZMP (the felt ZMP error)
  ControllerInput prev_in_;
  Vec2 prev_cop_ = Vec2::Zero();
  bool have_prev_ = false;
  // the cycle just advanced, for write_log()
  LipmState before_;
  Vec2 ext_force_ = Vec2::Zero();
  Support support_ = Support::kDouble;

  static Vec2 force_at(double t, const void* self);
  Vec2 external_force(double t) const;
};

}  // namespace cpwalk
