// control/blend_trajectory.hpp: straight line with parabolic blends.
#include "control/blend_trajectory.hpp"

#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

TEST(BlendTrajectory, PeakSpeedIsLengthOverTfMinusTbAndTheEndsAreReached) {
  const BlendTrajectory tr(Vector2(0.3, 0.0), Vector2(0.3, 0.1), 10.0, 0.5);
  EXPECT_NEAR(tr.cruise_speed_m_s(), 0.1 / 9.5, 1e-15);
  double peak = 0.0;
  for (double t = 0.0; t <= 10.0; t += 0.001) peak = std::max(peak, tr.sample(t).v_m_s.norm());
  EXPECT_NEAR(peak, 0.1 / 9.5, 1e-12);
  EXPECT_NEAR((tr.sample(0.0).p_m - Vector2(0.3, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((tr.sample(10.0).p_m - Vector2(0.3, 0.1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((tr.sample(12.0).p_m - Vector2(0.3, 0.1)).norm(), 0.0, 1e-15);
  EXPECT_EQ(tr.sample(12.0).v_m_s.norm(), 0.0);
  EXPECT_EQ(tr.sample(-1.0).v_m_s.norm(), 0.0);
  // The experiment: 40 mm at 0.005 m/s needs t_f = 8.5 s with t_b = 0.5 s.
  EXPECT_NEAR(BlendTrajectory(Vector2(0.28, 0.22), Vector2(0.28, 0.26), 8.5, 0.5).cruise_speed_m_s(), 0.005, 1e-15);
}

TEST(BlendTrajectory, PositionAndVelocityAreContinuousAndDerivativesMatch) {
  const BlendTrajectory tr(Vector2(0.1, 0.2), Vector2(0.4, -0.1), 3.0, 0.7);
  const double h = 1e-6;
  for (double tk : {0.0, 0.7, 2.3, 3.0}) {
    const BlendSample lo = tr.sample(tk - h), hi = tr.sample(tk + h);
    // One-sided limits at the knot, extrapolated from either side (error ~ a h²).
    EXPECT_NEAR(((lo.p_m + h * lo.v_m_s) - (hi.p_m - h * hi.v_m_s)).norm(), 0.0, 1e-10) << tk;
    EXPECT_NEAR((lo.v_m_s - hi.v_m_s).norm(), 0.0, 1e-6) << tk;
  }
  for (double t : {0.3, 1.0, 1.9, 2.6, 2.95}) {
    const BlendSample s = tr.sample(t);
    const Vector2 v = (tr.sample(t + h).p_m - tr.sample(t - h).p_m) / (2 * h);
    const Vector2 a = (tr.sample(t + h).v_m_s - tr.sample(t - h).v_m_s) / (2 * h);
    EXPECT_NEAR((s.v_m_s - v).norm(), 0.0, 1e-8) << t;
    EXPECT_NEAR((s.a_m_s2 - a).norm(), 0.0, 1e-6) << t;
    // Along the line.
    const Vector2 d = s.p_m - Vector2(0.1, 0.2);
    EXPECT_NEAR(d[0] * tr.direction()[1] - d[1] * tr.direction()[0], 0.0, 1e-15);
  }
}

TEST(BlendTrajectory, RefusesABlendLongerThanHalfTheMotion) {
  EXPECT_THROW(BlendTrajectory(Vector2(0, 0), Vector2(1, 0), 1.0, 0.6), ConfigError);
  EXPECT_THROW(BlendTrajectory(Vector2(0, 0), Vector2(1, 0), 0.0, 0.0), ConfigError);
}

}  // namespace
}  // namespace hil::control
