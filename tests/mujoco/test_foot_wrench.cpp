// The ankle F/T sensors → the ground's wrench on the soles (mujoco/foot_wrench.hpp), checked
// against the simulator's contact forces.
#include "cpwalk/mujoco/foot_wrench.hpp"

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "../common/allocation_counter.hpp"
#include "cpwalk/core/check.hpp"
#include "shipped_model.hpp"

namespace cpwalk::mujoco {
namespace {

class FootWrenchTest : public testing::ShippedModelTest {
 protected:
  // Normal force and CoP of the floor's contacts on a sole geom (as the state estimator).
  std::pair<double, Vec2> contact_cop(const char* geom_name) const {
    const int geom = mj_name2id(m, mjOBJ_GEOM, geom_name);
    double fz = 0;
    Vec2 moment = Vec2::Zero();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.geom1 != geom && c.geom2 != geom) continue;
      mjtNum f6[6];
      mj_contactForce(m, d, i, f6);
      const double fn = std::abs(f6[0] * c.frame[2]);
      fz += fn;
      moment += fn * Vec2(c.pos[0], c.pos[1]);
    }
    return {fz, fz > 0 ? Vec2(moment / fz) : Vec2::Zero()};
  }
  double total_mass() const {
    double s = 0;
    for (int b = 0; b < m->nbody; ++b) s += m->body_mass[b];
    return s;
  }
  void settle(double seconds, double push_x = 0.0) {
    const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
    for (int k = 0; k < static_cast<int>(seconds / m->opt.timestep); ++k) {
      d->xfrc_applied[6 * pelvis] = push_x;
      mj_step(m, d);
    }
    mj_forward(m, d);  // sensors and contact forces of one state
  }
};

TEST_F(FootWrenchTest, StandingTheSolesCarryTheWeightAtTheContactCoP) {
  settle(2.0);
  const FootWrenchEstimator est(m);
  const FootWrenches w = est.measure(d);
  const double weight = total_mass() * 9.81;
  EXPECT_NEAR(w.left.normal_force + w.right.normal_force, weight, 0.01 * weight);
  const auto [fl, cl] = contact_cop("l_sole_geom");
  const auto [fr, cr] = contact_cop("r_sole_geom");
  EXPECT_NEAR(w.left.normal_force, fl, 0.01 * weight);
  EXPECT_NEAR(w.right.normal_force, fr, 0.01 * weight);
  EXPECT_LT((w.left.cop - cl).norm(), 1e-3) << w.left.cop.transpose() << " vs " << cl.transpose();
  EXPECT_LT((w.right.cop - cr).norm(), 1e-3);
  // Without the feet's own load the sensors carry the weight above the feet.
  FootWrenchSettings raw;
  raw.compensate_foot_inertia = false;
  const FootWrenches r = FootWrenchEstimator(m, raw).measure(d);
  const double feet = m->body_mass[mj_name2id(m, mjOBJ_BODY, "l_foot")] +
                      m->body_mass[mj_name2id(m, mjOBJ_BODY, "r_foot")];
  EXPECT_NEAR(r.left.normal_force + r.right.normal_force, (total_mass() - feet) * 9.81,
              0.01 * weight);
}

TEST_F(FootWrenchTest, LeaningUnderASustainedPushTheCoPsFollowTheContacts) {
  settle(1.0);
  settle(1.5, 40.0);  // 40 N forward on the pelvis: the CoPs move towards the toes
  const FootWrenchEstimator est(m);
  const long before = allocation_count();
  const FootWrenches w = est.measure(d);
  EXPECT_EQ(allocation_count(), before);
  const auto [fl, cl] = contact_cop("l_sole_geom");
  const auto [fr, cr] = contact_cop("r_sole_geom");
  const Vec2 sole_l(d->site_xpos[3 * mj_name2id(m, mjOBJ_SITE, "l_sole")],
                    d->site_xpos[3 * mj_name2id(m, mjOBJ_SITE, "l_sole") + 1]);
  EXPECT_GT(cl.x() - sole_l.x(), 0.01) << "the push did not move the CoP forward";
  EXPECT_LT((w.left.cop - cl).norm(), 2e-3);
  EXPECT_LT((w.right.cop - cr).norm(), 2e-3);
  EXPECT_NEAR(w.left.normal_force, fl, 3.0);
  EXPECT_NEAR(w.right.normal_force, fr, 3.0);
}

// The IK's held setpoints (mujoco.servo_interpolation off): ankle setpoints moved in 5 ms stairs,
// as the IK moves them while walking, make the soles' CoPs ramp within each period. The
// stabilizer's measurement with mujoco.foot_wrench_period_mean, the mean of the period's samples,
// is the contact forces' CoP over the period (the oracle: mj_contactForce at every physics step,
// force-weighted over the period, in the sole frame and the world); the one sample at the tick,
// what the stabilizer read before, is millimetres off it (docs/stabilizer.md, "stop_and_go's
// 0.15 m/s segments at the candidate").
TEST_F(FootWrenchTest, ThePeriodMeanIsTheContactCoPOverTheIkPeriodTheTickSampleIsNot) {
  settle(1.0);
  const int pitch[2] = {mj_name2id(m, mjOBJ_ACTUATOR, "l_ankle_pitch"),
                        mj_name2id(m, mjOBJ_ACTUATOR, "r_ankle_pitch")};
  const int site = mj_name2id(m, mjOBJ_SITE, "l_sole");
  const FootWrenchEstimator est(m);
  FootWrenchMean mean;
  constexpr int kEvery = 5;  // physics steps per IK period (mujoco.ik_period 5 ms)
  double worst_mean = 0.0, worst_local = 0.0, worst_sample = 0.0;
  for (int period = 0; period < 40; ++period) {
    for (int a : pitch) d->ctrl[a] += 0.2 * kEvery * m->opt.timestep;  // 0.2 rad/s, in stairs
    mean.reset();
    double fz = 0.0;
    Vec2 fz_cop = Vec2::Zero(), fz_local = Vec2::Zero();
    FootWrenches sample;
    for (int s = 0; s < kEvery; ++s) {
      mj_step(m, d);  // d's sensors and contacts are of the step's start state: one instant
      sample = est.measure(d);
      mean.add(sample);
      const auto [f, c] = contact_cop("l_sole_geom");
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat +
                                                                             9 * site);
      const Vec3 rel =
          Vec3(c.x(), c.y(), 0.0) - Vec3(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], 0.0);
      fz += f;
      fz_cop += f * c;
      fz_local += f * (R.transpose() * rel).head<2>();
    }
    ASSERT_GT(fz, kEvery * 50.0) << "the left sole is not loaded";
    const FootWrench w = mean.mean().left;
    ASSERT_EQ(mean.samples(), kEvery);
    worst_mean = std::max(worst_mean, (w.cop - fz_cop / fz).norm());
    worst_local = std::max(worst_local, (w.local_cop - fz_local / fz).norm());
    worst_sample = std::max(worst_sample, (sample.left.local_cop - fz_local / fz).norm());
  }
  EXPECT_LT(worst_mean, 0.5e-3);
  EXPECT_LT(worst_local, 0.5e-3);
  EXPECT_GT(worst_sample, 3e-3) << "the stairs did not move the CoP within the periods";
  mean.reset();
  EXPECT_TRUE(std::isnan(mean.mean().left.local_cop.x()));
}

TEST_F(FootWrenchTest, LiftedSolesHaveNoCoPAndBadNamesAreConfigErrors) {
  // Lift the robot: put it 0.2 m above the floor and take one step.
  d->qpos[2] += 0.2;
  mj_forward(m, d);
  const FootWrenches w = FootWrenchEstimator(m).measure(d);
  EXPECT_LT(std::abs(w.left.normal_force), 1.0);
  EXPECT_TRUE(std::isnan(w.left.cop.x()));
  FootWrenchSettings bad;
  bad.left_force_sensor = "l_wrist_force";  // on the hand, not the foot
  EXPECT_THROW(FootWrenchEstimator(m, bad), ConfigError);
  bad = FootWrenchSettings{};
  bad.right_foot_body = "no_such_body";
  EXPECT_THROW(FootWrenchEstimator(m, bad), ConfigError);
}

}  // namespace
}  // namespace cpwalk::mujoco
