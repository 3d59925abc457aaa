#include "control/adaptive_free_motion_law.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/control_error.hpp"
#include "tests/control/rigid_arm_sim.hpp"

namespace hil::control {
namespace {

const Vector3 kTrueBeta(3.25, 0.12, 0.20);

// Persistently exciting joint trajectory: three incommensurate sinusoids.
JointReference exciting_reference(double t) {
  const double a = 0.5, w1 = 1.1, w2 = 2.3, w3 = 3.7;
  JointReference r;
  r.q_d_rad = Vector2(0.8 + a * (std::sin(w1 * t) + 0.5 * std::sin(w3 * t)),
                      1.5 + a * (std::sin(w2 * t) + 0.5 * std::cos(w1 * t)));
  r.qdot_d_rad_s = Vector2(a * (w1 * std::cos(w1 * t) + 0.5 * w3 * std::cos(w3 * t)),
                           a * (w2 * std::cos(w2 * t) - 0.5 * w1 * std::sin(w1 * t)));
  r.qddot_d_rad_s2 = Vector2(a * (-w1 * w1 * std::sin(w1 * t) - 0.5 * w3 * w3 * std::sin(w3 * t)),
                             a * (-w2 * w2 * std::sin(w2 * t) - 0.5 * w1 * w1 * std::cos(w1 * t)));
  return r;
}

TEST(AdaptiveFreeMotionLaw, TorqueAndUpdateAreEq22And23) {
  FreeMotionGains g;
  AdaptiveFreeMotionLaw law(g);
  Measurement m;
  m.period_s = 0.004;
  m.q_rad = Vector2(0.7, 1.4);
  m.qdot_rad_s = Vector2(0.3, -0.5);
  JointReference r;
  r.q_d_rad = Vector2(0.71, 1.38);
  r.qdot_d_rad_s = Vector2(0.25, -0.45);
  r.qddot_d_rad_s2 = Vector2(1.0, -2.0);
  const LawOutput out = law.compute(m, r);

  // Independent: τ = M̂ q̈_r + Ĉ q̇_r − F_v e_v with the paper's definitions.
  const Vector3 b0(1.0, 0.1, 0.1);
  const Vector2 e = m.q_rad - r.q_d_rad;
  const Vector2 qdr = r.qdot_d_rad_s - Vector2(20 * e(0), 15 * e(1));
  const Vector2 edot = m.qdot_rad_s - r.qdot_d_rad_s;
  const Vector2 qddr = r.qddot_d_rad_s2 - Vector2(20 * edot(0), 15 * edot(1));
  const Vector2 ev = m.qdot_rad_s - qdr;
  const Vector2 tau = mass_matrix(m.q_rad, b0) * qddr +
                      coriolis_matrix(m.q_rad, m.qdot_rad_s, b0) * qdr - 10.0 * ev;
  EXPECT_LT((out.tau_nm - tau).norm(), 1e-12);
  EXPECT_LT((out.e_v_rad_s - ev).norm(), 1e-15);
  // β̂ after one Euler step of Eq. 23 as printed: rate Γ⁻ᵀ = diag(1/2, 1/0.2, 1/0.2).
  const Matrix23 Y = regressor(m.q_rad, m.qdot_rad_s, qdr, qddr);
  const Vector3 expected = b0 - 0.004 * (Vector3(0.5, 5.0, 5.0).asDiagonal() * (Y.transpose() * ev));
  EXPECT_LT((law.beta_hat() - expected).norm(), 1e-14);
}

TEST(AdaptiveFreeMotionLaw, GammaAsTheRateIsAnOption) {
  FreeMotionGains g;
  g.Gamma_is_rate = true;
  AdaptiveFreeMotionLaw law(g);
  Measurement m;
  m.q_rad = Vector2(0.7, 1.4);
  m.qdot_rad_s = Vector2(0.3, -0.5);
  JointReference r;
  r.q_d_rad = m.q_rad;
  const LawOutput out = law.compute(m, r);
  const Matrix23 Y = regressor(m.q_rad, m.qdot_rad_s, out.qdot_r_rad_s, out.qddot_r_rad_s2);
  const Vector3 expected =
      g.beta_0 - m.period_s * (Vector3(2.0, 0.2, 0.2).asDiagonal() * (Y.transpose() * out.e_v_rad_s));
  EXPECT_LT((law.beta_hat() - expected).norm(), 1e-14);
}

TEST(AdaptiveFreeMotionLaw, NonFiniteInputGivesZeroTorqueAndNoUpdate) {
  AdaptiveFreeMotionLaw law;
  Measurement m;
  m.q_rad(0) = NAN;
  const LawOutput out = law.compute(m, JointReference{});
  EXPECT_EQ(out.tau_nm, Vector2::Zero());
  EXPECT_EQ(law.beta_hat(), Vector3(1.0, 0.1, 0.1));
}

TEST(AdaptiveFreeMotionLaw, NonPositiveDefiniteGainThrowsNamingIt) {
  FreeMotionGains g;
  g.Lambda_p(1, 1) = -1.0;
  try {
    AdaptiveFreeMotionLaw law(g);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("Lambda_p"), std::string::npos) << e.what();
  }
}

// Closed loop against the rigid model at 4 ms on the exciting trajectory,
// from the paper's p̂0 = (1.0, 0.1, 0.1); p̂ after 40 s, RMS joint error
// over the last 5 s.
struct ExcitingRun {
  Vector3 p_hat;
  double rms_e_rad;
};
ExcitingRun run_exciting(const FreeMotionGains& g, bool one_period_delay) {
  AdaptiveFreeMotionLaw law(g);
  testing::RigidArmSim sim(kTrueBeta, {});
  sim.q = exciting_reference(0).q_d_rad;
  sim.qdot = exciting_reference(0).qdot_d_rad_s;
  const double T = 0.004, duration = 40.0;
  double se = 0.0;
  int n = 0;
  testing::run_closed_loop(
      sim, T, static_cast<int>(duration / T),
      [&](const Measurement& m) {
        const LawOutput o = law.compute(m, exciting_reference(m.t_s));
        if (m.t_s > duration - 5.0) {
          se += o.e_rad.squaredNorm();
          ++n;
        }
        return o.tau_nm;
      },
      {}, one_period_delay);
  return {law.beta_hat(), std::sqrt(se / n)};
}

// Eq. 23 as printed (rate Γ⁻ᵀ = diag(0.5, 5, 5)) with the torque applied in
// the cycle it was computed in, as on the paper's servo DSP.
TEST(AdaptiveFreeMotionLaw, PrintedEq23EstimatesApproachTruthWithoutBusDelay) {
  const ExcitingRun r = run_exciting(FreeMotionGains{}, false);
  const Vector3& p = r.p_hat;
  std::printf("[ measured ] Eq. 23 as printed, no delay: p_hat final = (%.4f, %.4f, %.4f), |p_hat - p| = %.4f, "
              "rms joint error last 5 s = %.2e rad\n",
              p(0), p(1), p(2), (p - kTrueBeta).norm(), r.rms_e_rad);
  EXPECT_LT(r.rms_e_rad, 5e-3);
  EXPECT_LT((p - kTrueBeta).norm(), 0.2 * (Vector3(1.0, 0.1, 0.1) - kTrueBeta).norm());
}

// With one period of bus delay (the torque of sample k applied from SYNC
// k+1) the rate 5 of Eq. 23 on p̂2, p̂3 is too fast: the estimates run away
// (docs/control.md, "Eq. 23"). Measured, not a requirement: this documents
// why Gamma_is_rate exists.
TEST(AdaptiveFreeMotionLaw, PrintedEq23RunsAwayWithTheBusDelay) {
  const ExcitingRun r = run_exciting(FreeMotionGains{}, true);
  std::printf("[ measured ] Eq. 23 as printed, one period delay: p_hat final = (%.4g, %.4g, %.4g)\n", r.p_hat(0),
              r.p_hat(1), r.p_hat(2));
  EXPECT_GT((r.p_hat - kTrueBeta).norm(), 10.0 * (Vector3(1.0, 0.1, 0.1) - kTrueBeta).norm());
}

// The option: Γ as the rate, with the bus delay.
TEST(AdaptiveFreeMotionLaw, TracksExcitingTrajectoryWithBusDelayAndEstimatesApproachTruth) {
  FreeMotionGains g;
  g.Gamma_is_rate = true;
  const ExcitingRun run = run_exciting(g, true);
  const double rms_e = run.rms_e_rad;
  const Vector3 p = run.p_hat;
  std::printf("[ measured ] Gamma as the rate, one period delay: p_hat final = (%.4f, %.4f, %.4f), "
              "|p_hat - p| = %.4f (from %.4f), rms joint error last 5 s = %.2e rad\n",
              p(0), p(1), p(2), (p - kTrueBeta).norm(), (Vector3(1.0, 0.1, 0.1) - kTrueBeta).norm(),
              rms_e);
  EXPECT_LT(rms_e, 5e-3);
  // Parameter error shrinks to a fifth of the initial one, each parameter within 25 %.
  EXPECT_LT((p - kTrueBeta).norm(), 0.2 * (Vector3(1.0, 0.1, 0.1) - kTrueBeta).norm());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p(i), kTrueBeta(i), 0.25 * kTrueBeta(i)) << i;
}

}  // namespace
}  // namespace hil::control
