// The spring balancer against its stroke law and the trolley's rolling-
// friction dynamics, computed here independently (docs/fivebar.md, "Plant").
#include "plant/spring_balancer.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

// The defaults, written out: F_b = 12 N, k_s = 3 N/m at s_nom = 0.5 m,
// s_max = 1.3 m, rail at y = 0.75 m, m_t = 0.8 kg, μ_r = 0.01, b_t = 2 N·s/m.
constexpr double Fb = 12.0, ks = 3.0, s_nom = 0.5, s_max = 1.3, y_rail = 0.75;
constexpr double m_t = 0.8, mu = 0.01, b_t = 2.0, g = 9.81;

TEST(SpringBalancer, ForceFollowsTheStrokeLawTowardsTheTrolley) {
  SpringBalancer b{SpringBalancerParams{}};
  b.set_trolley(0.1, 0.0);
  for (double y : {0.6, 0.4, 0.25, 0.0, -0.3})
    for (double x : {0.1, 0.0, 0.3}) {
      const Eigen::Vector3d p(x, y, 0.0);
      const Eigen::Vector3d d = Eigen::Vector3d(0.1, y_rail, 0.0) - p;
      const double L = d.norm();
      const Eigen::Vector3d F = b.force_on_end_W(p);
      EXPECT_NEAR(F.norm(), Fb + ks * (L - s_nom), 1e-12) << "at (" << x << ", " << y << ")";
      EXPECT_LT((F.normalized() - d / L).norm(), 1e-12);
    }
  // Beyond the stroke the balancer sits on its stop: the force of s_max.
  EXPECT_NEAR(b.force_magnitude_n(2.0), Fb + ks * (s_max - s_nom), 1e-12);
}

TEST(SpringBalancer, ZeroLiftForceDisablesIt) {
  SpringBalancerParams p;
  p.lift_force_n = 0.0;
  SpringBalancer b(p);
  EXPECT_EQ(b.force_on_end_W({0.3, 0.2, 0.0}).norm(), 0.0);
  b.set_trolley(0.0, 0.0);
  b.step(1e-3, {0.3, 0.2, 0.0});
  EXPECT_EQ(b.trolley_x_m(), 0.0);
}

// The end point moves along x at v, then stops. While it moves the trolley
// lags by d = L (μ_r (m_t g + F cos θ) + b_t v) / F (its pull balances
// friction; θ the cable's lean); stopped, it creeps up to within the band
// where the pull no longer beats rolling friction.
TEST(SpringBalancer, TrolleyLagsAMovingEndPointThenCatchesUp) {
  SpringBalancer b{SpringBalancerParams{}};
  const double y = 0.25, v = 0.05, h = 1e-4;
  Eigen::Vector3d p(0.2, y, 0.0);
  b.place_above(p);
  double lag_moving = 0.0, lean_moving = 0.0;
  for (int k = 0; k < 80000; ++k) {  // 8 s moving (the trolley's swing, ζ ≈ 0.2 at 0.9 Hz, has died out)
    p.x() += v * h;
    b.step(h, p);
  }
  lag_moving = p.x() - b.trolley_x_m();
  lean_moving = std::abs(b.force_on_end_W(p).x());
  const double L = std::hypot(lag_moving, y_rail - y);
  const double F = Fb + ks * (L - s_nom), cos_theta = (y_rail - y) / L;
  const double expected_lag = L * (mu * (m_t * g + F * cos_theta) + b_t * v) / F;
  EXPECT_NEAR(b.trolley_velocity_m_s(), v, 1e-3 * v);  // steady
  EXPECT_NEAR(lag_moving, expected_lag, 1e-3 * expected_lag);
  EXPECT_GT(lean_moving, 0.1);  // N: the cable is not vertical while moving
  for (int k = 0; k < 50000; ++k) b.step(h, p);  // 5 s stopped
  const double lag_stopped = p.x() - b.trolley_x_m();
  const double band = L * mu * (m_t * g + F) / F;
  EXPECT_EQ(b.trolley_velocity_m_s(), 0.0);
  EXPECT_GE(lag_stopped, 0.0);
  EXPECT_LT(lag_stopped, band * 1.01);
  EXPECT_LT(lag_stopped, 0.8 * lag_moving);  // it caught up as far as friction lets it
}

TEST(SpringBalancer, TrolleySticksInsideTheFrictionBandAndRollsOutsideIt) {
  const Eigen::Vector3d p(0.3, 0.25, 0.0);
  const double L = y_rail - p.y(), band = L * mu * (m_t * g + Fb) / Fb;  // small-angle band
  SpringBalancer inside{SpringBalancerParams{}};
  inside.set_trolley(p.x() - 0.5 * band, 0.0);
  SpringBalancer outside{SpringBalancerParams{}};
  outside.set_trolley(p.x() - 3.0 * band, 0.0);
  for (int k = 0; k < 50000; ++k) {  // 5 s
    inside.step(1e-4, p);
    outside.step(1e-4, p);
  }
  EXPECT_EQ(inside.trolley_x_m(), p.x() - 0.5 * band);
  EXPECT_GT(outside.trolley_x_m(), p.x() - 1.01 * band);
  EXPECT_LT(outside.trolley_x_m(), p.x() + 1.01 * band);
}

TEST(SpringBalancerParams, RejectsBadValues) {
  SpringBalancerParams p;
  p.nominal_stroke_m = 2.0;  // beyond s_max
  EXPECT_THROW(p.validate(), PlantError);
  p = SpringBalancerParams{};
  p.trolley_mass_kg = 0.0;
  EXPECT_THROW(p.validate(), PlantError);
  p = SpringBalancerParams{};
  p.spring_rate_n_per_m = -1.0;
  EXPECT_THROW(p.validate(), PlantError);
}

}  // namespace
}  // namespace hil::plant
