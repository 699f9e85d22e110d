// The stabilizer: the six laws in the order of docs/stabilizer.md's block diagram
// (stabilizer/stabilizer.hpp).

#include "cpwalk/stabilizer/stabilizer.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {

Polygon2 polygon_of(const std::vector<Vec2>& vertices) {
  Polygon2 p;
  p.count = static_cast<int>(vertices.size());
  for (int i = 0; i < p.count; ++i) p.v[i] = vertices[i];
  return p;
}

bool finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

bool finite(const FootMeasurement& f, double min_force) {
  return std::isfinite(f.normal_force) && (f.normal_force <= min_force || f.cop.allFinite());
}

// CoP of the world frame → the sole frame of `pose`.
Vec2 to_sole(const Pose2& pose, const Vec2& p) {
  return rotation2(pose.yaw).transpose() * (p - pose.position());
}

}  // namespace

const char* to_string(StabilizerStatus s) {
  switch (s) {
    case StabilizerStatus::kOk:
      return "ok";
    case StabilizerStatus::kDisabled:
      return "disabled";
    case StabilizerStatus::kInvalidInput:
      return "invalid_input";
    case StabilizerStatus::kContactLost:
      return "contact_lost";
  }
  return "unknown";
}

Stabilizer::Stabilizer(const StabilizerSettings& settings, const RobotDescription& robot,
                       double period)
    : s_((settings.validate(), settings)),
      omega_((robot.validate(), robot.omega())),
      dt_(period),
      sole_(shrink_polygon(polygon_of(robot.sole_polygon), settings.zmp_margin)),
      dcm_(settings, omega_, period),
      ankle_{AnkleAdmittance(settings, period), AnkleAdmittance(settings, period)},
      force_difference_(settings, period),
      com_(settings, period),
      contact_(settings.contact, period) {
  require_positive("period", period);
  sole_vertices_.assign(sole_.v.begin(), sole_.v.begin() + sole_.count);
}

void Stabilizer::reset() {
  dcm_.reset();
  ankle_[0].reset();
  ankle_[1].reset();
  force_difference_.reset();
  com_.reset();
  contact_.reset();
  result_ = StabilizerResult{};
}

bool Stabilizer::valid(const StabilizerInput& in) const {
  return std::isfinite(in.time) && in.zmp_ref.allFinite() && in.cp_ref.allFinite() &&
         in.cp_ref_rate.allFinite() && in.cp_measured.allFinite() && finite(in.left_sole) &&
         finite(in.right_sole) && finite(in.left, s_.cop_min_force) &&
         finite(in.right, s_.cop_min_force) &&
         (in.support == Support::kLeft || in.support == Support::kRight ||
          in.support == Support::kDouble);
}

Polygon2 Stabilizer::support_polygon(const StabilizerInput& in) const {
  const Polygon2 l = place_polygon(sole_vertices_, in.left_sole);
  const Polygon2 r = place_polygon(sole_vertices_, in.right_sole);
  if (in.support == Support::kLeft) return l;
  if (in.support == Support::kRight) return r;
  return hull_of(l, r);
}

const StabilizerResult& Stabilizer::update(const StabilizerInput& in) {
  if (!valid(in)) {
    result_.status = StabilizerStatus::kInvalidInput;  // hold the previous outputs
    return result_;
  }
  StabilizerResult& r = result_;
  r.contact =
      contact_.update(in.time, in.left.normal_force, in.right.normal_force, in.planned_touchdown);
  const bool lost = r.contact.contact_lost;
  const Vec2 zmp_ff =
      s_.cp_rate_feedforward ? Vec2(in.cp_ref - in.cp_ref_rate / omega_) : in.zmp_ref;
  const Polygon2 polygon = support_polygon(in);
  if (lost) dcm_.reset();
  const Vec2 cp_error = lost ? Vec2::Zero() : Vec2(in.cp_measured - in.cp_ref);
  const DcmTracker::Output d = dcm_.update(zmp_ff, cp_error, polygon);
  if (lost) dcm_.reset();
  r.zmp_desired = d.zmp_desired;
  r.zmp_feedback = d.zmp_feedback;
  r.cp_error = in.cp_measured - in.cp_ref;
  r.dcm_integral = dcm_.integral();
  r.zmp_saturated = d.saturated;

  const WrenchDistribution w =
      distribute_wrench(r.zmp_desired, in.left_sole, in.right_sole, sole_, in.support);
  const bool active = s_.enabled && !lost;
  update_feet(in, w, active && in.left.normal_force > s_.cop_min_force,
              active && in.right.normal_force > s_.cop_min_force);
  const bool loaded =
      in.left.normal_force > s_.cop_min_force || in.right.normal_force > s_.cop_min_force;
  r.com_offset = active && loaded && in.zmp_measured.allFinite()
                     ? com_.update(in.zmp_measured, r.zmp_desired)
                     : com_.relax();
  r.status = !s_.enabled ? StabilizerStatus::kDisabled
             : lost      ? StabilizerStatus::kContactLost
                         : StabilizerStatus::kOk;
  return r;
}

void Stabilizer::update_feet(const StabilizerInput& in, const WrenchDistribution& w, bool loaded_l,
                             bool loaded_r) {
  StabilizerResult& r = result_;
  const double total = std::max(in.left.normal_force, 0.0) + std::max(in.right.normal_force, 0.0);
  FootStabilization* feet[2] = {&r.left, &r.right};
  const FootMeasurement* meas[2] = {&in.left, &in.right};
  const Pose2* poses[2] = {&in.left_sole, &in.right_sole};
  const Vec2 cops[2] = {w.left_cop, w.right_cop};
  const double fraction[2] = {1.0 - w.right_fraction, w.right_fraction};
  const bool loaded[2] = {loaded_l, loaded_r};
  const bool down[2] = {in.support != Support::kRight, in.support != Support::kLeft};
  for (int f = 0; f < 2; ++f) {
    FootStabilization& out = *feet[f];
    out.cop_desired = cops[f];
    out.cop_measured = meas[f]->normal_force > s_.cop_min_force ? meas[f]->cop : cops[f];
    out.force_desired = fraction[f] * total;
    out.force_measured = meas[f]->normal_force;
    out.ankle_offset = down[f] && loaded[f] ? ankle_[f].update(to_sole(*poses[f], out.cop_desired),
                                                               to_sole(*poses[f], out.cop_measured),
                                                               meas[f]->normal_force)
                                            : ankle_[f].relax();
  }
  // Kajita 2010 eq. 27 in double support: the left sole rises by z/2, the right sinks by z/2.
  const double z = in.support == Support::kDouble && loaded_l && loaded_r
                       ? force_difference_.update(in.left.normal_force - in.right.normal_force,
                                                  r.left.force_desired - r.right.force_desired)
                       : force_difference_.relax();
  r.left.height_offset = 0.5 * z;
  r.right.height_offset = -0.5 * z;
}

}  // namespace cpwalk
