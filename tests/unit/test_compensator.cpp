// The interaction stage's filters (issue 4 §1): step responses against the exact solution, DC
// gains, dead-zones, saturation, switching on at a time, non-finite inputs, bad settings.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/core/check.hpp"

using namespace cpwalk;

namespace {

constexpr double kT = 0.04;

TEST(DeadZone, ContinuousWithTheThresholdSubtracted) {
  EXPECT_EQ(dead_zone(0.01, 0.02), 0.0);
  EXPECT_EQ(dead_zone(-0.02, 0.02), 0.0);
  EXPECT_NEAR(dead_zone(0.05, 0.02), 0.03, 1e-15);
  EXPECT_NEAR(dead_zone(-0.05, 0.02), -0.03, 1e-15);
  for (double x = -0.1; x <= 0.1; x += 0.001)  // continuous and odd
    EXPECT_NEAR(dead_zone(x, 0.02), -dead_zone(-x, 0.02), 1e-15);
}

TEST(Compensator, StepResponseAndDcGainOfTheDefaults) {
  CompensatorSettings s;
  s.dead_zone = s.yaw_dead_zone = 0.0;
  s.enable_time = 0.0;
  const double mass = 33.1, omega = 4.3;
  VelocityLimits lim;
  lim.vx = lim.vy = lim.wz = 10.0;
  Compensator c(s, lim, mass, omega, kT);
  // A ZMP error of 2 mm is a force of m ω² · 0.002 = 1.22 N; a moment error of 0.5 N·m.
  const Vec2 e(0.002, -0.001);
  const double force_x = mass * omega * omega * e.x(), force_y = mass * omega * omega * e.y();
  EXPECT_NEAR(s.gain / s.rate, 0.05, 1e-15);         // (m/s)/N, notes §2
  EXPECT_NEAR(s.yaw_gain / s.yaw_rate, 0.1, 1e-15);  // (rad/s)/(N·m)
  for (int k = 1; k <= 100; ++k) {
    const VelocityCommand v = c.update(k * kT, e, 0.5);
    const double shape = 1.0 - std::exp(-s.rate * k * kT);  // exact first-order response
    const double shape_yaw = 1.0 - std::exp(-s.yaw_rate * k * kT);
    EXPECT_NEAR(v.vx, 0.05 * force_x * shape, 1e-12) << k;
    EXPECT_NEAR(v.vy, 0.05 * force_y * shape, 1e-12) << k;
    EXPECT_NEAR(v.wz, 0.1 * 0.5 * shape_yaw, 1e-12) << k;
  }
}

TEST(Compensator, DeadZoneSaturationEnableTimeAndBadInput) {
  CompensatorSettings s;  // dead-zone 0.02 m/s, closed after 4 s
  VelocityLimits lim;
  Compensator c(s, lim, 33.1, 4.3, kT);
  // Before enable_time: nothing, whatever the error.
  EXPECT_EQ(c.update(1.0, Vec2(0.05, 0.05), 5.0), VelocityCommand{});
  // A steady small error whose filtered velocity stays inside the dead-zone: no command.
  const Vec2 small(0.0005, 0.0);  // 0.3 N → 0.015 m/s steady state < 0.02
  VelocityCommand v;
  for (int k = 0; k < 100; ++k) v = c.update(4.0 + k * kT, small, 0.0);
  EXPECT_EQ(v.vx, 0.0);
  EXPECT_NEAR(c.filtered().x(), 0.05 * 33.1 * 4.3 * 4.3 * 0.0005, 1e-9);
  // A large error saturates at the velocity limits.
  for (int k = 0; k < 100; ++k) v = c.update(10.0 + k * kT, Vec2(0.05, -0.05), 50.0);
  EXPECT_DOUBLE_EQ(v.vx, lim.vx);
  EXPECT_DOUBLE_EQ(v.vy, -lim.vy);
  EXPECT_DOUBLE_EQ(v.wz, lim.wz);
  // Non-finite input keeps the state (and the output finite).
  const Vec3 before = c.filtered();
  v = c.update(20.0, Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0), 0.0);
  EXPECT_EQ(c.filtered(), before);
  EXPECT_TRUE(std::isfinite(v.vx) && std::isfinite(v.vy) && std::isfinite(v.wz));
}

TEST(Admittance, MassDamperStepResponse) {
  AdmittanceSettings s;
  s.dead_zone = s.yaw_dead_zone = 0.0;
  VelocityLimits lim;
  lim.vx = lim.vy = lim.wz = 10.0;
  Admittance a(s, lim, kT);
  const Vec2 f(3.0, -1.5);
  for (int k = 1; k <= 200; ++k) {
    const VelocityCommand v = a.update(f, 0.6);
    const double shape = 1.0 - std::exp(-s.damping / s.mass * k * kT);
    const double shape_yaw = 1.0 - std::exp(-s.yaw_damping / s.inertia * k * kT);
    EXPECT_NEAR(v.vx, f.x() / s.damping * shape, 1e-12);  // DC gain 1/D
    EXPECT_NEAR(v.vy, f.y() / s.damping * shape, 1e-12);
    EXPECT_NEAR(v.wz, 0.6 / s.yaw_damping * shape_yaw, 1e-12);
  }
}

TEST(Admittance, SpringReturnsToRestAndLimitsHold) {
  AdmittanceSettings s;
  s.stiffness = 0.5;
  s.dead_zone = 0.0;
  VelocityLimits lim;
  Admittance a(s, lim, kT);
  VelocityCommand v;
  for (int k = 0; k < 2000; ++k) v = a.update(Vec2(0.5, 0.0), 0.0);  // 80 s: settled
  EXPECT_NEAR(v.vx, 0.0, 1e-4);  // with a spring a constant force gives a displacement, no drift
  // Saturation and dead-zone.
  AdmittanceSettings s2;
  Admittance b(s2, lim, kT);
  for (int k = 0; k < 200; ++k) v = b.update(Vec2(100.0, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(v.vx, lim.vx);
  EXPECT_EQ(v.vy, 0.0);  // 0.01 N / 3 N·s/m = 3 mm/s, inside the dead-zone
}

TEST(Interaction, BadSettingsNameTheField) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CompensatorSettings c;
  c.rate = 0.0;
  EXPECT_NE(message([&] { Compensator(c, VelocityLimits{}, 33.1, 4.3, kT); }).find("rate"),
            std::string::npos);
  c = {};
  c.dead_zone = -1;
  EXPECT_NE(message([&] { Compensator(c, VelocityLimits{}, 33.1, 4.3, kT); }).find("dead_zone"),
            std::string::npos);
  AdmittanceSettings a;
  a.mass = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&] { Admittance(a, VelocityLimits{}, kT); }).find("mass"), std::string::npos);
  a = {};
  a.damping = 0.0;
  EXPECT_NE(message([&] { Admittance(a, VelocityLimits{}, kT); }).find("damping"),
            std::string::npos);
}

}  // namespace

namespace {

TEST(Compensator, MovingAverageCancelsTheStepOscillationAndKeepsTheDcGain) {
  CompensatorSettings s;
  s.dead_zone = s.yaw_dead_zone = 0.0;
  s.enable_time = 0.0;
  s.average_time = 1.28;  // a stride of 2 × 0.64 s
  const double m = 33.1, w = 4.3, T = 0.04;
  VelocityLimits lim;
  lim.vx = lim.vy = lim.wz = 1e9;
  Compensator osc(s, lim, m, w, T), dc(s, lim, m, w, T);
  // ZMP error alternating ±5 cm with the steps (period 1.28 s) on x; a constant 1 mm on y.
  VelocityCommand a{}, b{};
  for (int k = 0; k < 400; ++k) {
    const double e = (k / 16) % 2 == 0 ? 0.05 : -0.05;
    a = osc.update(k * T, Vec2(e, 0.0), e * 10.0);
    b = dc.update(k * T, Vec2(0.0, 0.001), 0.0);
  }
  EXPECT_LT(std::abs(a.vx), 1e-9);  // the oscillation averages out exactly over the window
  EXPECT_LT(std::abs(a.wz), 1e-9);
  EXPECT_NEAR(b.vy, s.gain / s.rate * m * w * w * 0.001, 1e-9);  // DC gain unchanged
}

}  // namespace

namespace {

TEST(FeltZmpError, IsTheCopShiftAnExternalForceCausesWhateverTheCpMotion) {
  const double omega = std::sqrt(9.81 / 0.53), e = std::exp(omega * kT);
  // The CP moves as the LIPM does under an effective ZMP p_eff (the ZMP the CoM motion
  // explains); the measured CoP is p_eff shifted by d (an external force F: d = F h/(m g)).
  for (const Vec2& p_eff : {Vec2(0.0, 0.0), Vec2(0.31, -0.07), Vec2(-1.2, 2.5)})
    for (const Vec2& xi0 : {Vec2(0.0, 0.0), Vec2(0.35, -0.02), Vec2(-1.1, 2.4)})
      for (const Vec2& d : {Vec2(0.0, 0.0), Vec2(0.004, -0.002), Vec2(-0.03, 0.05)}) {
        const Vec2 xi1 = e * (xi0 - p_eff) + p_eff;
        const Vec2 got = felt_zmp_error(p_eff + d, xi0, xi1, omega, kT);
        EXPECT_NEAR(got.x(), d.x(), 1e-12);
        EXPECT_NEAR(got.y(), d.y(), 1e-12);
      }
  // Standing still on the CoP: nothing felt.
  EXPECT_NEAR(felt_zmp_error(Vec2(0.1, 0.2), Vec2(0.1, 0.2), Vec2(0.1, 0.2), omega, kT).norm(), 0.0,
              1e-12);
  // Non-finite in, non-finite out (the Compensator then holds its state): no silent zero.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(felt_zmp_error(Vec2(nan, 0), Vec2::Zero(), Vec2::Zero(), omega, kT).allFinite());
  EXPECT_FALSE(felt_zmp_error(Vec2::Zero(), Vec2::Zero(), Vec2(0, nan), omega, kT).allFinite());
}

TEST(FeltForce, IsWhatTheContactsDoNotExplainOfTheMomentumChange) {
  const double m = 33.1;
  // m dv/dt = contact force + external force: the external force is recovered exactly.
  for (const Vec2& v0 : {Vec2(0.0, 0.0), Vec2(0.12, -0.03)})
    for (const Vec2& contact : {Vec2(0.0, 0.0), Vec2(40.0, -25.0)})
      for (const Vec2& f : {Vec2(0.0, 0.0), Vec2(1.5, -0.8)}) {
        const Vec2 v1 = v0 + (contact + f) / m * kT;
        const Vec2 got = felt_force(m, v0, v1, contact, kT);
        EXPECT_NEAR(got.x(), f.x(), 1e-9);
        EXPECT_NEAR(got.y(), f.y(), 1e-9);
      }
  // Over a moving average the velocity terms telescope: an oscillating contact force that
  // returns the velocity to where it started reads as nothing.
  Vec2 v = Vec2(0.05, 0.0), sum = Vec2::Zero();
  for (int k = 0; k < 32; ++k) {
    const Vec2 contact(60.0 * std::sin(2 * M_PI * k / 32.0), -30.0 * std::cos(2 * M_PI * k / 32.0));
    const Vec2 v1 = v + contact / m * kT;
    sum += felt_force(m, v, v1, contact, kT);
    v = v1;
  }
  EXPECT_LT(sum.norm() / 32, 1e-9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(felt_force(m, Vec2(nan, 0), Vec2::Zero(), Vec2::Zero(), kT).allFinite());
  EXPECT_FALSE(felt_force(m, Vec2::Zero(), Vec2::Zero(), Vec2(0, nan), kT).allFinite());
}

}  // namespace
