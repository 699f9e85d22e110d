// The stabilizer's laws on models with known answers (stabilizer/stabilizer.hpp,
// docs/stabilizer.md).

#include "cpwalk/stabilizer/stabilizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/allocation_counter.hpp"
#include "cpwalk/core/check.hpp"

namespace cpwalk {
namespace {

constexpr double kDt = 0.005;  // the IK period of the full robot

double omega_of(const RobotDescription& r) { return r.omega(); }

Polygon2 big_square() {
  Polygon2 p;
  p.count = 4;
  p.v = {Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1)};
  return p;
}

// The LIPM's CP under a ZMP held over dt (exact, eq. 1): ξ⁺ = e^{ω dt} (ξ − p) + p.
Vec2 lipm_cp_step(const Vec2& cp, const Vec2& zmp, double omega) {
  return std::exp(omega * kDt) * (cp - zmp) + zmp;
}

TEST(Stabilizer, SettingsValidateNameTheField) {
  StabilizerSettings s;
  EXPECT_NO_THROW(s.validate());
  s.dcm_gain = 0.9;  // ≤ 1 does not stabilise the CP error
  try {
    s.validate();
    FAIL() << "dcm_gain 0.9 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dcm_gain"), std::string::npos) << e.what();
  }
  s = StabilizerSettings{};
  s.contact.off_force = s.contact.on_force + 1;  // no hysteresis
  try {
    s.validate();
    FAIL() << "off_force above on_force accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.off_force"), std::string::npos) << e.what();
  }
}

// Known answer: on the LIPM, ė = −(k_p − 1) ω e; exactly, per step of dt with the ZMP held,
// e⁺ = (k_p − (k_p − 1) e^{ω dt}) e.
TEST(Stabilizer, DcmErrorDecaysAtTheDerivedRate) {
  const double omega = omega_of(RobotDescription{});
  for (const double kp : {1.5, 2.0, 3.0}) {
    StabilizerSettings s;
    s.dcm_gain = kp;
    DcmTracker tracker(s, omega, kDt);
    // A moving reference: the LIPM's CP under a constant MPC ZMP, from 3 cm ahead of it.
    const Vec2 zmp_ref(0.02, -0.01);
    Vec2 cp_ref(0.05, 0.0), cp = cp_ref + Vec2(0.01, -0.004);
    const Vec2 e0 = cp - cp_ref;
    const double factor = kp - (kp - 1.0) * std::exp(omega * kDt);
    for (int k = 1; k <= 100; ++k) {
      const Vec2 before = cp - cp_ref;
      const auto out = tracker.update(zmp_ref, before, big_square());
      ASSERT_FALSE(out.saturated);
      cp = lipm_cp_step(cp, out.zmp_desired, omega);
      cp_ref = lipm_cp_step(cp_ref, zmp_ref, omega);
      EXPECT_NEAR((cp - cp_ref).x(), factor * before.x(), 1e-12);
      EXPECT_NEAR((cp - cp_ref).y(), factor * before.y(), 1e-12);
    }
    // The decay rate over 0.5 s is the continuous one, (k_p − 1) ω, within the discretisation's
    // O((k_p − 1) ω dt) (5 %).
    const double t = 100 * kDt;
    const double rate = -std::log((cp - cp_ref).norm() / e0.norm()) / t;
    EXPECT_NEAR(rate, (kp - 1.0) * omega, 0.05 * (kp - 1.0) * omega) << kp;
  }
}

// With a constant ZMP offset δ (the robot realises p_d + δ) the proportional law leaves
// e = −δ/(k_p − 1); the integral removes it.
TEST(Stabilizer, DcmIntegralRemovesAConstantOffset) {
  const double omega = omega_of(RobotDescription{});
  const Vec2 delta(0.01, 0.0);
  auto final_error = [&](double ki) {
    StabilizerSettings s;
    s.dcm_gain = 2.0;
    s.dcm_integral_gain = ki;
    s.dcm_integral_limit = 1.0;
    s.dcm_integral_leak = 1e6;
    DcmTracker tracker(s, omega, kDt);
    Vec2 cp = Vec2::Zero();
    for (int k = 0; k < 2000; ++k)
      cp = lipm_cp_step(cp, tracker.update(Vec2::Zero(), cp, big_square()).zmp_desired + delta,
                        omega);
    return cp.x();
  };
  EXPECT_NEAR(final_error(0.0), -delta.x() / (2.0 - 1.0), 1e-6);
  EXPECT_LT(std::abs(final_error(5.0)), 1e-4);
}

TEST(Stabilizer, DesiredZmpStaysInThePolygonAndTheIntegralDoesNotWindUp) {
  StabilizerSettings s;
  s.dcm_integral_gain = 5.0;
  DcmTracker tracker(s, 4.3, kDt);
  Polygon2 sole;
  sole.count = 4;
  sole.v = {Vec2(0.08, -0.036), Vec2(0.08, 0.036), Vec2(-0.08, 0.036), Vec2(-0.08, -0.036)};
  for (int k = 0; k < 200; ++k) {
    const auto out = tracker.update(Vec2::Zero(), Vec2(0.5, 0.0), sole);  // far outside
    EXPECT_TRUE(out.saturated);
    EXPECT_LE(edge_distance(sole, out.zmp_desired), 1e-12);
    EXPECT_NEAR(out.zmp_desired.x(), 0.08, 1e-12);
  }
  EXPECT_EQ(tracker.integral().norm(), 0.0);
}

TEST(Stabilizer, ShrunkSoleKeepsTheMargin) {
  Polygon2 sole;
  sole.count = 4;
  sole.v = {Vec2(0.08, -0.036), Vec2(0.08, 0.036), Vec2(-0.08, 0.036), Vec2(-0.08, -0.036)};
  const Polygon2 in = shrink_polygon(sole, 0.01);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(edge_distance(sole, in.v[i]), -0.01, 1e-12);
  EXPECT_THROW(shrink_polygon(sole, 0.05), ConfigError);
}

TEST(Stabilizer, WrenchDistributionSplitsTheZmp) {
  const RobotDescription robot;
  Polygon2 sole;
  sole.count = 4;
  for (int i = 0; i < 4; ++i) sole.v[i] = robot.sole_polygon[i];
  const Pose2 left{0.0, 0.075, 0.0}, right{0.02, -0.075, 0.1};
  // Midway: half the force on each sole, the CoPs at the centres.
  auto w = distribute_wrench(Vec2(0.01, 0.0), left, right, sole, Support::kDouble);
  EXPECT_NEAR(w.right_fraction, 0.5, 1e-12);
  EXPECT_NEAR((w.left_cop - left.position()).norm(), 0.0, 1e-12);
  // Anywhere between the soles: (1 − α) c_l + α c_r = p_d.
  for (const Vec2& p : {Vec2(0.03, 0.03), Vec2(-0.02, -0.05), Vec2(0.0, 0.07)}) {
    w = distribute_wrench(p, left, right, sole, Support::kDouble);
    EXPECT_GE(w.right_fraction, 0.0);
    EXPECT_LE(w.right_fraction, 1.0);
    const Vec2 back = (1.0 - w.right_fraction) * w.left_cop + w.right_fraction * w.right_cop;
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-12) << p.transpose();
  }
  // On the left sole's centre: all on the left.
  w = distribute_wrench(left.position(), left, right, sole, Support::kDouble);
  EXPECT_NEAR(w.right_fraction, 0.0, 1e-12);
  // Single support: everything on the stance sole, its CoP inside it.
  w = distribute_wrench(Vec2(0.3, 0.0), left, right, sole, Support::kRight);
  EXPECT_EQ(w.right_fraction, 1.0);
  Polygon2 placed;
  placed.count = 4;
  for (int i = 0; i < 4; ++i) placed.v[i] = rotation2(right.yaw) * sole.v[i] + right.position();
  EXPECT_LE(edge_distance(placed, w.right_cop), 1e-12);
}

// Known plant: pressing the toes (pitch θ) moves the measured CoP forward by κ θ, lowering the
// left edge (roll −φ) moves it left by κ φ. Closed loop θ̇ = A f (c_d − c0 − κ θ) − θ/T: the
// steady offset is A f (c_d − c0) / (A f κ + 1/T).
TEST(Stabilizer, AnkleAdmittanceConvergesToTheDerivedSteadyState) {
  StabilizerSettings s;
  s.ankle_admittance = 0.05;
  s.ankle_leak = 0.5;
  s.ankle_limit = 0.2;
  AnkleAdmittance ankle(s, kDt);
  const double kappa = 0.2, force = 150.0;  // m/rad, N
  const Vec2 c0(0.0, 0.0), cd(0.02, 0.01);
  Vec2 cm = c0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2& th = ankle.update(cd, cm, force);
    cm = c0 + Vec2(kappa * th.y(), -kappa * th.x());
  }
  const double gain = s.ankle_admittance * force;
  const double expected_pitch = gain * (cd.x() - c0.x()) / (gain * kappa + 1.0 / s.ankle_leak);
  EXPECT_NEAR(ankle.offset().y(), expected_pitch, 0.02 * std::abs(expected_pitch));
  EXPECT_NEAR(ankle.offset().x(), -expected_pitch * cd.y() / cd.x(), 0.02 * expected_pitch);
  EXPECT_GT(ankle.offset().y(), 0.0);  // a CoP wanted forward pitches the toes down
  // The CoP error left is (c_d − c_0) / (1 + A f κ T).
  EXPECT_NEAR((cd - cm).norm(), (cd - c0).norm() / (1.0 + gain * kappa * s.ankle_leak),
              0.02 * (cd - c0).norm());
  // Unloaded: back to zero with the leak's time constant.
  const double before = ankle.offset().y();
  for (int k = 0; k < 100; ++k) ankle.relax();
  EXPECT_NEAR(ankle.offset().y(), before * std::exp(-100 * kDt / s.ankle_leak), 1e-12);
  // Clamp.
  for (int k = 0; k < 1000; ++k) ankle.update(Vec2(1.0, 0.0), Vec2::Zero(), 1000.0);
  EXPECT_NEAR(ankle.offset().y(), s.ankle_limit, 1e-12);
}

// Known plant: two sole springs of stiffness k sharing the load; raising the left sole by z/2 and
// lowering the right by z/2 changes Δf = f_l − f_r by −k z. Steady state:
// z = K (Δf0 − Δf_d) / (K k + 1/T).
TEST(Stabilizer, ForceDifferenceControlConvergesToTheDerivedSteadyState) {
  StabilizerSettings s;
  s.force_difference_gain = 2e-4;
  s.force_difference_leak = 0.2;
  s.force_difference_limit = 0.05;
  ForceDifferenceControl fdc(s, kDt);
  const double k = 2e5, df0 = 60.0, dfd = 0.0;
  double df = df0;
  for (int i = 0; i < 2000; ++i) df = df0 - k * fdc.update(df, dfd);
  const double K = s.force_difference_gain;
  const double z = K * (df0 - dfd) / (K * k + 1.0 / s.force_difference_leak);
  EXPECT_NEAR(fdc.offset(), z, 0.02 * z);
  EXPECT_GT(fdc.offset(), 0.0);  // the left sole carried too much: it rises
  // The difference left is (Δf0 − Δf_d) / (1 + K k T).
  EXPECT_NEAR(df - dfd, (df0 - dfd) / (1.0 + K * k * s.force_difference_leak), 0.02 * df0);
}

// A constant ZMP error δ = p_m − p_d: Δc → A_c δ T (1 − e^{−t/T}) per axis, clamped.
TEST(Stabilizer, ComAdmittanceFollowsTheZmpError) {
  StabilizerSettings s;
  s.com_admittance = 0.5;
  s.com_leak = 0.4;
  s.com_limit = 0.05;
  ComAdmittance com(s, kDt);
  const Vec2 delta(0.02, -0.01);
  for (int i = 0; i < 2000; ++i) com.update(delta, Vec2::Zero());
  const double a = std::exp(-kDt / s.com_leak);
  const Vec2 steady = s.com_admittance * kDt / (1.0 - a) * delta;  // the discrete leak's limit
  EXPECT_NEAR((com.offset() - steady).norm(), 0.0, 1e-9);
  EXPECT_NEAR(steady.x(), s.com_admittance * s.com_leak * delta.x(), 0.01 * steady.x());
  s.com_limit = 0.001;
  ComAdmittance clamped(s, kDt);
  for (int i = 0; i < 2000; ++i) clamped.update(delta, Vec2::Zero());
  EXPECT_NEAR(clamped.offset().x(), 0.001, 1e-12);
  EXPECT_NEAR(clamped.offset().y(), -0.001, 1e-12);
}

TEST(Stabilizer, ContactMonitorHasHysteresisWindowAndLoss) {
  ContactMonitorSettings s;  // on 20 N, off 10 N, window 0.1 s, loss 0.05 s
  ContactMonitor m(s, kDt);
  double t = 0;
  auto step = [&](double l, double r, double planned = kNaN) {
    t += kDt;
    return m.update(t, l, r, planned);
  };
  EXPECT_TRUE(step(150, 150).left_contact);
  // Left lifts below 10 N; 15 N is between the thresholds: still out of contact.
  EXPECT_FALSE(step(5, 300).left_contact);
  EXPECT_FALSE(step(15, 300).left_contact);
  // Touch-down above 20 N, 0.05 s before the planned one: on time.
  const auto& e = step(25, 280, t + kDt + 0.05);
  EXPECT_TRUE(e.left_contact);
  EXPECT_TRUE(e.touchdown);
  EXPECT_TRUE(e.touchdown_in_window);
  EXPECT_TRUE(step(15, 280).left_contact);  // 15 N holds the contact (above off)
  EXPECT_FALSE(step(15, 280).touchdown);
  // Lifted: both soles below 10 N; lost after loss_time, not before.
  int lost_after = -1;
  for (int k = 1; k <= 20 && lost_after < 0; ++k)
    if (step(0, 2).contact_lost) lost_after = k;
  EXPECT_EQ(lost_after, static_cast<int>(std::lround(s.loss_time / kDt)));
  // Put down far from any planned touch-down: a touch-down, not in the window, no loss.
  const auto& back = step(200, 0, t + 1.0);
  EXPECT_TRUE(back.touchdown);
  EXPECT_FALSE(back.touchdown_in_window);
  EXPECT_FALSE(back.contact_lost);
}

StabilizerInput standing_input() {
  StabilizerInput in;
  in.left_sole = {0.0, 0.075, 0.0};
  in.right_sole = {0.0, -0.075, 0.0};
  in.support = Support::kDouble;
  in.left = {160.0, Vec2(0.0, 0.075)};
  in.right = {160.0, Vec2(0.0, -0.075)};
  return in;
}

TEST(Stabilizer, StageHoldsOnBadInputAndNeverAllocates) {
  StabilizerSettings s;
  s.enabled = true;
  s.dcm_gain = 2.0;
  s.ankle_admittance = 0.05;
  s.force_difference_gain = 1e-4;
  s.com_admittance = 0.5;
  Stabilizer stab(s, RobotDescription{}, kDt);
  StabilizerInput in = standing_input();
  in.cp_measured = Vec2(0.01, 0.0);
  in.left.cop = Vec2(-0.01, 0.07);  // behind the desired CoP
  stab.update(in);
  const long before = allocation_count();
  for (int k = 0; k < 100; ++k) stab.update(in);
  EXPECT_EQ(allocation_count(), before);
  const StabilizerResult held = stab.result();
  EXPECT_EQ(held.status, StabilizerStatus::kOk);
  EXPECT_GT(held.left.ankle_offset.y(), 0.0);      // the CoP should move forward: toes down
  EXPECT_NEAR(held.zmp_desired.x(), 0.02, 1e-12);  // k_p = 2 on a 1 cm CP error
  in.cp_measured.x() = kNaN;
  const auto& r = stab.update(in);
  EXPECT_EQ(r.status, StabilizerStatus::kInvalidInput);
  EXPECT_EQ(r.left.ankle_offset, held.left.ankle_offset);
  // An unloaded sole's CoP may be NaN (0/0); that is not an error.
  in = standing_input();
  in.right = {0.0, Vec2(kNaN, kNaN)};
  in.support = Support::kLeft;
  const auto& single = stab.update(in);
  EXPECT_EQ(single.status, StabilizerStatus::kOk);
  int nonfinite = 0;
  auto count = [&](const char*, double v) { nonfinite += std::isfinite(v) ? 0 : 1; };
  visit_log_values(count, single);
  EXPECT_EQ(nonfinite, 0);
}

TEST(Stabilizer, DisabledAndLiftedGiveZeroOffsets) {
  StabilizerSettings s;
  s.enabled = false;
  s.ankle_admittance = 0.05;
  s.com_admittance = 0.5;
  Stabilizer off(s, RobotDescription{}, kDt);
  StabilizerInput in = standing_input();
  in.left.cop = Vec2(-0.01, 0.07);
  in.zmp_measured = Vec2(0.01, 0.0);
  for (int k = 0; k < 50; ++k) off.update(in);
  EXPECT_EQ(off.result().status, StabilizerStatus::kDisabled);
  EXPECT_EQ(off.result().left.ankle_offset.norm(), 0.0);
  EXPECT_EQ(off.result().com_offset.norm(), 0.0);
  s.enabled = true;
  Stabilizer on(s, RobotDescription{}, kDt);
  for (int k = 0; k < 50; ++k) on.update(in);
  EXPECT_GT(on.result().com_offset.norm(), 0.0);
  in.left.normal_force = in.right.normal_force = 0.0;  // lifted
  for (int k = 0; k < 1000; ++k) on.update(in);
  EXPECT_EQ(on.result().status, StabilizerStatus::kContactLost);
  EXPECT_LT(on.result().com_offset.norm(), 1e-4);
  EXPECT_LT(on.result().left.ankle_offset.norm(), 1e-4);
  EXPECT_EQ(on.result().dcm_integral.norm(), 0.0);
}

}  // namespace
}  // namespace cpwalk
