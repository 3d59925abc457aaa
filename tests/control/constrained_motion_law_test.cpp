#include "control/constrained_motion_law.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/surface_finishing_controller.hpp"
#include "tests/control/cell_md_config.hpp"
#include "tests/control/rigid_arm_sim.hpp"

namespace hil::control {
namespace {

const Vector3 kTrueBeta(3.25, 0.12, 0.20);

TEST(ConstrainedMotionLaw, TorqueIsEq32AndXiUpdateIsTheRederivedEq33) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  ConstrainedGains g;
  g.xi_hat_0 = 0.3;
  g.adapt_xi = true;  // the option beyond the paper
  ConstrainedMotionLaw law(g);
  Measurement m;
  m.period_s = 0.004;
  ASSERT_TRUE(kin.inverse({-0.1, 0.5503}, Elbow::kPositive, m.q_rad));
  m.qdot_rad_s = Vector2(0.1, -0.2);
  m.f_n_n = 40.0;
  JointReference r;
  ASSERT_TRUE(kin.joint_reference({-0.1, 0.55}, {0.07, 0.0}, {0, 0}, Elbow::kPositive, r));
  const Vector3 beta(2.8, 0.15, 0.19);
  const LawOutput out = law.compute(m, r, beta, c);

  // Independent recomputation from the paper's definitions (text after Eq. 32).
  const Matrix2 J = kin.jacobian(m.q_rad);
  const Vector2 n(0, -1), t(1, 0);
  const Vector2 v = J.transpose() * n, vp = J.transpose() * t;
  const Vector2 vbar = v / v.squaredNorm();
  const Matrix2 P = v * v.transpose() / v.squaredNorm();  // same projector as with ∇φ = −n
  const Matrix2 Q = Matrix2::Identity() - P;
  const double h = 1e-7;  // derivatives of Q_φ and v̄ along q̇ by finite differences
  auto Qof = [&](const Vector2& q) {
    const Vector2 w = kin.jacobian(q).transpose() * n;
    return Matrix2(Matrix2::Identity() - w * w.transpose() / w.squaredNorm());
  };
  auto vbarof = [&](const Vector2& q) {
    const Vector2 w = kin.jacobian(q).transpose() * n;
    return Vector2(w / w.squaredNorm());
  };
  const Matrix2 Qdot = (Qof(m.q_rad + h * m.qdot_rad_s) - Qof(m.q_rad - h * m.qdot_rad_s)) / (2 * h);
  const Vector2 vbardot = (vbarof(m.q_rad + h * m.qdot_rad_s) - vbarof(m.q_rad - h * m.qdot_rad_s)) / (2 * h);
  const double e_fn = 40.0 - 45.0;
  const double e_vfn = 0.004 * e_fn;  // first Euler step
  const Matrix2 L = Vector2(20, 15).asDiagonal();
  const Vector2 e = m.q_rad - r.q_d_rad, edot = m.qdot_rad_s - r.qdot_d_rad_s;
  const Vector2 w = r.qdot_d_rad_s - L * e;
  const Vector2 qdr = Q * w + 0.01 * vbar * e_vfn;
  const Vector2 qddr = Q * (r.qddot_d_rad_s2 - L * edot) + Qdot * w + 0.01 * vbar * e_fn +
                       0.01 * vbardot * e_vfn;
  const Vector2 ev = m.qdot_rad_s - qdr;
  const Vector2 tau = mass_matrix(m.q_rad, beta) * qddr + coriolis_matrix(m.q_rad, m.qdot_rad_s, beta) * qdr -
                      10.0 * ev - v * 45.0 - vp * 0.3 * 40.0;
  EXPECT_LT((out.tau_nm - tau).norm(), 1e-6);
  EXPECT_NEAR(out.e_fn_n, -5.0, 1e-12);
  EXPECT_NEAR(out.e_vfn_n_s, -0.02, 1e-15);
  // ξ̂ ← ξ̂ + T Γ_f⁻¹ v'ᵀ e_v f_n with Γ_f = 5 J.
  EXPECT_NEAR(law.xi_hat(), 0.3 + 0.004 / 5.0 * vp.dot(out.e_v_rad_s) * 40.0, 1e-14);
}

// The paper's experiments used a constant grinding coefficient (Sec. 6):
// by default ξ̂ stays at ξ̂_0 whatever e_v and f_n are.
TEST(ConstrainedMotionLaw, ByDefaultXiHatIsTheConstantOfThePapersExperiments) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  ConstrainedGains g;
  g.xi_hat_0 = 1.5;
  ConstrainedMotionLaw law(g);
  Measurement m;
  m.period_s = 0.004;
  ASSERT_TRUE(kin.inverse({-0.1, 0.5503}, Elbow::kPositive, m.q_rad));
  m.qdot_rad_s = Vector2(0.1, -0.2);
  m.f_n_n = 40.0;
  JointReference r;
  ASSERT_TRUE(kin.joint_reference({-0.1, 0.55}, {0.07, 0.0}, {0, 0}, Elbow::kPositive, r));
  for (int k = 0; k < 10; ++k) {
    const LawOutput out = law.compute(m, r, kTrueBeta, c);
    ASSERT_GT(std::fabs(c.v_prime(m.q_rad).dot(out.e_v_rad_s)), 1e-3);  // Eq. 33 would move ξ̂
  }
  EXPECT_EQ(law.xi_hat(), 1.5);
}

TEST(ConstrainedMotionLaw, ForceIntegralResetKeepsXiHat) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  ConstrainedMotionLaw law;
  Measurement m;
  ASSERT_TRUE(kin.inverse({-0.1, 0.55}, Elbow::kPositive, m.q_rad));
  m.qdot_rad_s = Vector2(0.05, 0.1);
  m.f_n_n = 30.0;
  JointReference r;
  r.q_d_rad = m.q_rad;
  law.compute(m, r, kTrueBeta, c);
  const double xi = law.xi_hat();
  EXPECT_NE(law.e_vfn_n_s(), 0.0);
  law.reset_force_integral();
  EXPECT_EQ(law.e_vfn_n_s(), 0.0);
  EXPECT_EQ(law.xi_hat(), xi);
}

struct FinishingCase {
  double f_nd_n;
  double xi;
};

class ConstrainedClosedLoop : public ::testing::TestWithParam<FinishingCase> {};

// The whole task through SurfaceFinishingController (free motion with
// adaptation from p̂0, transition, constrained), spring contact k = 1e5 N/m,
// c = 400 N·s/m, ζ = 0, in-test grinding force f_t = ξ f_n along the
// controller's tangent. The feed A–B is lengthened to 8 s (starting at
// x = −0.50 m so that it ends near the default B) so that the slow integral
// force loop (β_f = 0.01) settles; f_n is judged over the last 2 s. (Further
// right, x > 0.1 m, a tangential force of 0.8 f_n along the feed makes the
// contact unstable in this elbow-up posture: docs/control.md §Grinding sign.)
// The tangent is t = (−1, 0) (tangent_sign −1): then ξ > 0 opposes the feed,
// as the paper's mode 2 (docs/control.md §Grinding sign).
TEST_P(ConstrainedClosedLoop, RegulatesNormalForceAndLearnsGrindingCoefficient) {
  const FinishingCase fc = GetParam();
  ControllerConfig cfg = testing::cell_md_config();  // ε = 0; the tangent is set below
  cfg.trajectory.t_AB_s = 8.0;
  cfg.trajectory.start_A_x_m = -0.50;  // same end point x_B = 0.06 m as the 4 s default feed
  cfg.constrained.f_nd_n = fc.f_nd_n;
  cfg.constrained.adapt_xi = true;  // the option beyond the paper: ξ̂ learnt from 0
  cfg.tangent_sign = -1.0;
  SurfaceFinishingController ctl(cfg);
  testing::ContactModel cm;
  cm.enabled = true;
  cm.xi = fc.xi;
  cm.tangent = Vector2(-1.0, 0.0);
  testing::RigidArmSim sim(kTrueBeta, {}, cm);
  sim.q = ctl.home_joint_position_rad();
  const double t_B = ctl.trajectory().segment_start_s(Segment::kRetreatBC);
  double se = 0.0, peak = 0.0;
  int n = 0;
  bool saw_constrained = false;
  testing::run_closed_loop(sim, 0.004, static_cast<int>(16.0 / 0.004), [&](const Measurement& m) {
    const Output o = ctl.step(m);
    EXPECT_EQ(o.status, StepStatus::kOk);
    if (o.phase == Phase::kConstrained) saw_constrained = true;
    if (m.t_s > t_B - 2.0 && m.t_s < t_B) {
      se += (m.f_n_n - fc.f_nd_n) * (m.f_n_n - fc.f_nd_n);
      ++n;
    }
    peak = std::max(peak, m.f_n_n);
    return o.tau_nm;
  });
  ASSERT_TRUE(saw_constrained);
  const double rms = std::sqrt(se / n);
  std::printf("[ measured ] f_nd %.0f N, xi %.2f: f_n rms error (last 2 s of A-B) %.3f N, peak %.1f N, "
              "xi_hat %.4f\n", fc.f_nd_n, fc.xi, rms, peak, ctl.xi_hat());
  EXPECT_LT(rms, 0.10 * fc.f_nd_n);  // 10 % of f_nd (1.5 N at 15 N)
  EXPECT_NEAR(ctl.xi_hat(), fc.xi, 0.05 * std::fabs(fc.xi));
}

INSTANTIATE_TEST_SUITE_P(PaperCases, ConstrainedClosedLoop,
                         ::testing::Values(FinishingCase{45.0, -0.8}, FinishingCase{45.0, 1.5},
                                           FinishingCase{15.0, -0.8}, FinishingCase{15.0, 1.5}),
                         [](const auto& info) {
                           return "fnd" + std::to_string(static_cast<int>(info.param.f_nd_n)) +
                                  (info.param.xi < 0 ? "_xi_minus0p8" : "_xi_1p5");
                         });

// Surface following (ξ = 0) with the docs/cells/pagilla.md tangent, default 12 s task.
TEST(ConstrainedClosedLoopCell, RegulatesFortyFiveNewtonsOnTheDefaultTask) {
  SurfaceFinishingController ctl(testing::cell_md_config());
  testing::ContactModel cm;
  cm.enabled = true;
  testing::RigidArmSim sim(kTrueBeta, {}, cm);
  sim.q = ctl.home_joint_position_rad();
  double se = 0.0;
  int n = 0;
  testing::run_closed_loop(sim, 0.004, 3000, [&](const Measurement& m) {
    const Output o = ctl.step(m);
    if (m.t_s > 8.0 && m.t_s < 10.0) {
      se += (m.f_n_n - 45.0) * (m.f_n_n - 45.0);
      ++n;
    }
    return o.tau_nm;
  });
  const double rms = std::sqrt(se / n);
  std::printf("[ measured ] default task, f_nd 45 N, xi 0: f_n rms error 8-10 s = %.3f N\n", rms);
  EXPECT_LT(rms, 1.0);
}

}  // namespace
}  // namespace hil::control
