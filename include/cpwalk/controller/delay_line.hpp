#pragma once
/// @file
/// @brief The walking controller's delay line (state, changes every cycle): the ZMP references of
/// the last kMaxDelayCompensation cycles, and the measurement-delay compensation that predicts a
/// measured CoM/CP state forward through the LIPM under them (eq. 3).

#include <array>

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk {

/// @brief The delay line (see the file comment).
class DelayLine {
 public:
  /// @brief Records this cycle's ZMP reference (the oldest one drops out when full).
  void push(const Vec2& zmp);
  /// @brief ZMP references held, at most kMaxDelayCompensation.
  int size() const { return count_; }
  /// @brief The ZMP reference of `age` cycles ago (0: the newest), age < size().
  const Vec2& zmp(int age) const {
    return zmp_[(head_ - age + kMaxDelayCompensation) % kMaxDelayCompensation];
  }
  /// @brief A measurement of `cycles` cycles ago brought to now: [c; ξ] ← A [c; ξ] + B p per axis
  /// (eq. 3) under the ZMP references of the last min(cycles, size()) cycles, oldest first.
  /// Returns the number of cycles predicted.
  int predict(const LipmDiscrete& lipm, int cycles, Vec2& com, Vec2& cp) const;

 private:
  std::array<Vec2, kMaxDelayCompensation> zmp_{};  // newest at head_
  int head_ = 0, count_ = 0;
};

}  // namespace cpwalk
