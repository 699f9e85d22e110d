#include "cpwalk/controller/gait_clock.hpp"

namespace cpwalk {

void GaitClock::start_stepping(bool left_swings_first) {
  mode_ = GaitMode::kStepping;
  step0_ = Support::kDouble;
  j_ = 0;
  elapsed_ = 0;
  ++step_id_;
  first_stance_ = left_swings_first ? Support::kRight : Support::kLeft;
}

void GaitClock::stop() {
  mode_ = GaitMode::kStanding;
  step0_ = Support::kDouble;
  j_ = 0;
  late_wait_ = 0;
  extend_wait_ = 0;
  elapsed_ = 0;
}

bool GaitClock::apply_contact(SwingContact contact, double T, double early_window,
                              int late_max_cycles, double switch_window) {
  // Touch-down measured (docs/mujoco.md): a swing foot that carries load late in the step has
  // landed early: within `switch_window` the step ends now (the support follows the contact),
  // within `early_window` the support still switches on time. At the end of the step, a foot not
  // in contact yet (late) may hold the switch for a few cycles.
  contact_switch_ = false;
  if (ds() || contact == SwingContact::kUnknown) return false;
  const double left = (td_ - j_) * T;  // to the planned touch-down
  if (contact == SwingContact::kLoaded && j_ < td_ && switch_window > 0 &&
      left <= switch_window + 1e-9) {
    contact_switch_ = true;
    j_ = td_;  // the single support ends at the measured touch-down (switch_due() when d = 0)
    return false;
  }
  if (contact == SwingContact::kLoaded && j_ < td_ && early_window > 0 &&
      left <= early_window + 1e-9)
    return true;
  if (contact == SwingContact::kNoContact && j_ == td_ && late_wait_ < late_max_cycles) {
    ++late_wait_;
    j_ = td_ - 1;  // the last sample of the single support again
  }
  return false;
}

void GaitClock::switch_support() {
  late_wait_ = 0;
  extend_wait_ = 0;
  step0_ = next_support();
  j_ = 0;
  elapsed_ = 0;
  ++step_id_;
}

void GaitClock::extend_step() {
  ++extend_wait_;
  --j_;
}

std::array<Support, kMaxSteps> GaitClock::horizon_feet(int steps) const {
  std::array<Support, kMaxSteps> feet{};
  feet[0] = step0_;
  feet[1] = next_support();
  for (int q = 2; q < steps; ++q) feet[q] = other_foot(feet[q - 1]);
  return feet;
}

}  // namespace cpwalk
