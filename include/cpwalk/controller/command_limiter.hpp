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

}  // namespace cpwalk
