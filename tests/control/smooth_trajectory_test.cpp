// control/smooth_trajectory.hpp: the C4 reference of Hypothesis 2.1.
#include "control/smooth_trajectory.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

std::array<Vector2, 5> derivs(const SmoothTrajectory& tr, double t) {
  const SmoothSample s = tr.sample(t);
  return {s.p_m, s.v_m_s, s.a_m_s2, s.jerk_m_s3, s.snap_m_s4};
}

TEST(SmoothTrajectory, SmoothStepEndsWithFourVanishingDerivatives) {
  double d0[5], d1[5];
  smooth_step_9(0.0, d0);
  smooth_step_9(1.0, d1);
  EXPECT_DOUBLE_EQ(d0[0], 0.0);
  EXPECT_NEAR(d1[0], 1.0, 1e-12);
  for (int k = 1; k < 5; ++k) {
    EXPECT_NEAR(d0[k], 0.0, 1e-9) << "derivative " << k;
    EXPECT_NEAR(d1[k], 0.0, 1e-9) << "derivative " << k;
  }
}

TEST(SmoothTrajectory, EachDerivativeIsTheSlopeOfThePreviousOne) {
  const SmoothTrajectory tr(Vector2(0.15, 0.10), Vector2(0.40, 0.10), 0.02, 0.5);
  const double h = 1e-5;
  for (double t = 0.01; t < tr.duration_s(); t += 0.0731) {
    const auto a = derivs(tr, t - h), b = derivs(tr, t + h), c = derivs(tr, t);
    for (int k = 1; k < 5; ++k) {
      const double scale = 1.0 + c[k].norm();
      EXPECT_LT(((b[k - 1] - a[k - 1]) / (2 * h) - c[k]).norm(), 1e-5 * scale) << "t = " << t << ", k = " << k;
    }
  }
}

TEST(SmoothTrajectory, DerivativesUpToTheFourthAreContinuousAtTheJoints) {
  const SmoothTrajectory tr(Vector2(0.15, 0.10), Vector2(0.40, 0.10), 0.02, 0.5);
  const double e = 1e-9;
  for (double tj : {0.0, tr.ramp_s(), tr.duration_s() - tr.ramp_s(), tr.duration_s()}) {
    const auto l = derivs(tr, tj - e), r = derivs(tr, tj + e);
    for (int k = 0; k < 5; ++k) EXPECT_LT((l[k] - r[k]).norm(), 1e-6) << "t = " << tj << ", derivative " << k;
  }
}

TEST(SmoothTrajectory, CruisesAtTheFeedAndEndsAtRest) {
  const Vector2 a(0.15, 0.10), b(0.40, 0.10);
  const SmoothTrajectory tr(a, b, 0.02, 0.5);
  EXPECT_NEAR(tr.duration_s(), 0.25 / 0.02 + 0.5, 1e-12);
  EXPECT_NEAR(tr.sample(6.0).v_m_s[0], 0.02, 1e-15);
  EXPECT_NEAR(tr.sample(6.0).v_m_s[1], 0.0, 1e-15);
  EXPECT_LT((tr.sample(tr.duration_s()).p_m - b).norm(), 1e-12);
  EXPECT_LT((tr.sample(-1.0).p_m - a).norm(), 1e-15);
  EXPECT_EQ(tr.sample(100.0).v_m_s, Vector2::Zero());
}

TEST(SmoothTrajectory, RestToRestHasNoCruise) {
  const Vector2 a(0.30, 0.20), b(0.40, 0.15);
  const SmoothTrajectory tr = SmoothTrajectory::rest_to_rest(a, b, 1.2);
  EXPECT_NEAR(tr.duration_s(), 1.2, 1e-12);
  EXPECT_LT((tr.sample(0.6).p_m - 0.5 * (a + b)).norm(), 1e-12);
  EXPECT_LT((tr.sample(1.2).p_m - b).norm(), 1e-12);
  EXPECT_LT(tr.sample(1.2 - 1e-9).v_m_s.norm(), 1e-9);
}

TEST(SmoothTrajectory, RejectsRampsThatDoNotFit) {
  EXPECT_THROW(SmoothTrajectory(Vector2(0, 0), Vector2(0.01, 0), 0.02, 1.0), ConfigError);
  EXPECT_THROW(SmoothTrajectory(Vector2(0, 0), Vector2(0, 0), 0.02, 0.1), ConfigError);
  EXPECT_THROW(SmoothTrajectory(Vector2(0, 0), Vector2(1, 0), -0.02, 0.1), ConfigError);
}

}  // namespace
}  // namespace hil::control
