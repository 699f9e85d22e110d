#pragma once
/// @file
/// @brief Contact loss → hold (docs/stabilizer.md, "Contact loss"): from the soles' measured
/// normal forces (law 6's ContactMonitor, with its thresholds and `loss_time`), whether a robot
/// may step. Both soles unloaded for `loss_time` (the robot lifted): no stepping, the posture is
/// held. Both soles in contact again (put down): standing, until the robot is balanced (the soles
/// carry `min_load_fraction` of its weight, the estimated CP is `cp_margin` inside the hull of
/// the soles and the CoM slower than `max_com_velocity`) for `settle_time`; then it steps again.
/// With `carried_acceleration` > 0 an unloading is a lift only if the robot is carried: the
/// IMU's upward specific force averaged since both soles unloaded is at least that (a harness:
/// about g; a flight phase between quick steps, ballistic: about 0).
///
/// Independent of whether the stabilizer's outputs are applied. No heap allocation in update(),
/// no throw after construction; non-finite measurements count as unloaded / not balanced (a
/// non-finite specific force as carried: the force-only rule).

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/settings/plant_settings.hpp"
#include "cpwalk/settings/stabilizer_settings.hpp"
#include "cpwalk/stabilizer/stabilizer.hpp"

namespace cpwalk {

/// @brief Whether the robot may step (log column `contact_hold` writes the integer value).
enum class HoldState : int {
  kContact = 0,   ///< on the ground: stepping as requested
  kLifted = 1,    ///< both soles unloaded for loss_time: no stepping, the posture held
  kSettling = 2,  ///< both soles in contact again: standing until balanced for settle_time
};

/// @brief One update's measurements (world frame).
struct ContactHoldInput {
  double left_force = 0.0;           ///< N, the left sole's measured normal force
  double right_force = 0.0;          ///< N, the right sole's
  Vec2 cp = Vec2::Zero();            ///< m, the estimated capture point
  Vec2 com_velocity = Vec2::Zero();  ///< m/s, the estimated CoM velocity
  Polygon2 support;                  ///< the hull of both soles
  /// @brief m/s², the IMU's upward specific force (world z of the accelerometer's reading) over
  /// the last period; read only with `carried_acceleration` > 0. Non-finite: counts as carried.
  double specific_force_z = kNaN;
};

/// @brief The contact-loss state machine (see the file comment).
class ContactHold {
 public:
  /// @brief Updated every `period` s for a robot of `weight` N. Throws ConfigError on bad
  /// settings or a non-positive period or weight.
  ContactHold(const ContactHoldSettings& settings, const ContactMonitorSettings& contact,
              double weight, double period);
  /// @brief One update; returns the new state. No heap, no throw.
  HoldState update(const ContactHoldInput& in);

  HoldState state() const { return state_; }  ///< the current state
  /// @brief On the ground (kContact), or the hold disabled.
  bool stepping_allowed() const { return state_ == HoldState::kContact; }
  const ContactEvents& contact() const { return monitor_.events(); }  ///< the last contact events
  double balanced_time() const { return balanced_; }  ///< s balanced since put down (kSettling)
  int losses() const { return losses_; }              ///< contact losses so far
  double held_time() const { return held_; }          ///< s spent not in kContact
  /// @brief s, the longest time from being put down (both soles in contact) to stepping allowed.
  double resume_delay_max() const { return resume_max_; }
  /// @brief m/s², the mean upward specific force since both soles unloaded (NaN while a sole is
  /// loaded, or with `carried_acceleration` 0).
  double unloaded_specific_force() const {
    return unloaded_n_ > 0 ? unloaded_sum_ / unloaded_n_ : kNaN;
  }
  int flights() const { return flights_; }  ///< unloadings for loss_time not carried (no hold)

 private:
  bool balanced(const ContactHoldInput& in) const;
  void settle(const ContactHoldInput& in, bool lifted);
  bool lifted(const ContactHoldInput& in);  // contact lost and carried

  ContactHoldSettings s_;
  ContactMonitor monitor_;
  double weight_, dt_;
  HoldState state_ = HoldState::kContact;
  double balanced_ = 0.0, since_down_ = 0.0, held_ = 0.0, resume_max_ = 0.0;
  int losses_ = 0, flights_ = 0;
  double unloaded_sum_ = 0.0;  // m/s², the specific force summed since both soles unloaded
  int unloaded_n_ = 0;         // its samples
  bool flight_counted_ = false;
};

}  // namespace cpwalk
