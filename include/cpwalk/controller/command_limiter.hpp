#pragma once
/// @file
/// @brief The walking controller's command limiter (state, changes every cycle): the velocity
/// command clipped to the velocity limits and rate-limited from the last applied one.

#include "cpwalk/core/types.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk {

/// @brief The command limiter (see the file comment); the applied command starts at zero.
class CommandLimiter {
 public:
  /// @brief The command applied this cycle: each component clipped to ±its limit, then moved from
  /// the last applied one by at most rate·T (rate 0: no rate limit). `saturated`: it differs from
  /// `want`.
  VelocityCommand limit(const VelocityCommand& want, const VelocityLimits& limits, double T,
                        bool& saturated);
  /// @brief The last applied command.
  const VelocityCommand& applied() const { return applied_; }

 private:
  VelocityCommand applied_{0, 0, 0};
};

/// @brief The velocity limits raised by `margin` (each component's magnitude), each at most the
/// speed its step bound allows (the bounds of WalkingControllerSettings::validate(): vx by
/// min(max_forward, max_backward) / T_sp, vy by (max_width − min_width) / (2 T_sp), wz by
/// max_turn / T_sp) and never below the limit itself; the rate limits unchanged. A zero margin
/// returns `s.velocity_limits` (ControllerInput::command_limit_margin).
VelocityLimits command_limits_with_margin(const WalkingControllerSettings& s,
                                          const VelocityCommand& margin);

}  // namespace cpwalk
