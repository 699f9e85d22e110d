// Contact loss → hold (stabilizer/contact_hold.hpp, docs/stabilizer.md "Contact loss").

#include "cpwalk/stabilizer/contact_hold.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

ContactHold::ContactHold(const ContactHoldSettings& settings, const ContactMonitorSettings& contact,
                         double weight, double period)
    : s_(settings), monitor_(contact, period), weight_(weight), dt_(period) {
  with_prefix("mujoco.", [&] { s_.validate(); });
  with_prefix("stabilizer.contact.", [&] { contact.validate(); });
  require_positive("weight", weight);
  require_positive("period", period);
}

bool ContactHold::balanced(const ContactHoldInput& in) const {
  const ContactEvents& ev = monitor_.events();
  if (!ev.left_contact || !ev.right_contact) return false;
  const double load = in.left_force + in.right_force;
  if (!(load >= s_.min_load_fraction * weight_)) return false;  // false for NaN
  if (!(in.cp.allFinite() && in.com_velocity.allFinite()) || in.support.count < 3) return false;
  return edge_distance(in.support, in.cp) <= -s_.cp_margin &&
         in.com_velocity.norm() <= s_.max_com_velocity;
}

// Both soles unloaded for loss_time, and (carried_acceleration > 0) the robot carried: the mean
// upward specific force since they unloaded at least carried_acceleration. Newton on the whole
// robot, m (c̈ + g) = Σ external forces: with no sole loaded, a harness's force / m (≈ g when
// it carries the robot) or 0 in a ballistic flight. The IMU at the pelvis reads the CoM's
// specific force plus the pelvis's acceleration relative to the CoM (the legs' motion), which
// the mean over the unloaded time keeps small against g. A non-finite sample makes the mean
// non-finite: counted as carried (the force-only rule).
bool ContactHold::lifted(const ContactHoldInput& in) {
  const ContactEvents& ev = monitor_.events();
  if (s_.carried_acceleration <= 0.0) return ev.contact_lost;
  if (ev.left_contact || ev.right_contact) {
    unloaded_sum_ = 0.0;
    unloaded_n_ = 0;
    flight_counted_ = false;
    return false;
  }
  unloaded_sum_ += in.specific_force_z;
  ++unloaded_n_;
  if (!ev.contact_lost) return false;
  const bool carried = !(unloaded_sum_ / unloaded_n_ < s_.carried_acceleration);
  if (!carried && !flight_counted_) {
    ++flights_;
    flight_counted_ = true;
  }
  return carried;
}

// Put down: standing until balanced for settle_time (again lifted: back to the hold).
void ContactHold::settle(const ContactHoldInput& in, bool lifted) {
  since_down_ += dt_;
  if (lifted) {
    state_ = HoldState::kLifted;
    return;
  }
  balanced_ = balanced(in) ? balanced_ + dt_ : 0.0;
  if (balanced_ >= s_.settle_time - 1e-12) {
    state_ = HoldState::kContact;
    resume_max_ = std::max(resume_max_, since_down_);
  }
}

HoldState ContactHold::update(const ContactHoldInput& in) {
  const ContactEvents& ev = monitor_.update(0.0, in.left_force, in.right_force, kNaN);
  if (!s_.enabled) return state_;  // always kContact
  const bool up = lifted(in);
  switch (state_) {
    case HoldState::kContact:
      if (up) {
        state_ = HoldState::kLifted;
        ++losses_;
      }
      break;
    case HoldState::kLifted:
      if (ev.left_contact && ev.right_contact) {
        state_ = HoldState::kSettling;
        balanced_ = since_down_ = 0.0;
      }
      break;
    case HoldState::kSettling:
      settle(in, up);
      break;
  }
  if (state_ != HoldState::kContact) held_ += dt_;
  return state_;
}

}  // namespace cpwalk
