#include "control/transition_law.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "tests/control/rigid_arm_sim.hpp"

namespace hil::control {
namespace {

const Vector3 kTrueBeta(3.25, 0.12, 0.20);

double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

// The paper's gains with its pure sgn (ε = 0; the default boundary layer is
// the controller program's 0.1 rad/s).
TransitionGains paper_gains() {
  TransitionGains g;
  g.sgn_boundary_rad_s = 0.0;
  return g;
}

TEST(TransitionLaw, TorqueIsEq25) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  const TransitionLaw law(paper_gains());
  Measurement m;
  ASSERT_TRUE(kin.inverse({-0.2, 0.549}, Elbow::kPositive, m.q_rad));
  m.qdot_rad_s = Vector2(0.2, -0.3);
  JointReference r;
  ASSERT_TRUE(kin.joint_reference({-0.2, 0.55}, {0.07, 0.0}, {0, 0}, Elbow::kPositive, r));
  const LawOutput out = law.compute(m, r, kTrueBeta, c);

  const Vector2 a = kin.jacobian(m.q_rad).transpose() * Vector2(0, 1);
  const Matrix2 P = a * a.transpose() / a.squaredNorm();
  const Matrix2 Q = Matrix2::Identity() - P;
  const Vector2 e = m.q_rad - r.q_d_rad;
  const Vector2 qdr = Q * r.qdot_d_rad_s - 15.0 * e;
  const Vector2 qddr = r.qddot_d_rad_s2 - 15.0 * (m.qdot_rad_s - r.qdot_d_rad_s);
  const Vector2 ev = m.qdot_rad_s - qdr;
  const Vector2 evn = P * ev;
  const Vector2 tau = mass_matrix(m.q_rad, kTrueBeta) * qddr +
                      coriolis_matrix(m.q_rad, m.qdot_rad_s, kTrueBeta) * qdr - 10.0 * ev -
                      0.6 * P * Vector2(sgn(evn(0)), sgn(evn(1)));
  EXPECT_LT((out.tau_nm - tau).norm(), 1e-12);
}

// The boundary layer (default ε = 0.1 rad/s, a deviation, docs/control.md):
// sgn(e_vn) of Eq. 25 becomes sat(e_vn/ε); ε = 0 is the paper's sgn. The two
// torques differ by −λ_in P_φ (sat(e_vn/ε) − sgn(e_vn)).
TEST(TransitionLaw, BoundaryLayerSaturatesAndZeroIsThePapersSgn) {
  const Arm2LinkKinematics kin;
  const StraightConstraint c(kin);
  EXPECT_DOUBLE_EQ(TransitionGains{}.sgn_boundary_rad_s, 0.1);
  const TransitionLaw layer{TransitionGains{}}, relay(paper_gains());
  Measurement m;
  ASSERT_TRUE(kin.inverse({-0.2, 0.5499}, Elbow::kPositive, m.q_rad));
  m.qdot_rad_s = Vector2(0.02, -0.01);  // slow: e_vn inside the layer
  JointReference r;
  ASSERT_TRUE(kin.joint_reference({-0.2, 0.55}, {0.01, 0.0}, {0, 0}, Elbow::kPositive, r));
  const LawOutput a = layer.compute(m, r, kTrueBeta, c), b = relay.compute(m, r, kTrueBeta, c);
  const Vector2 g = kin.jacobian(m.q_rad).transpose() * Vector2(0, 1);
  const Matrix2 P = g * g.transpose() / g.squaredNorm();
  const Vector2 evn = P * b.e_v_rad_s;
  ASSERT_LT(std::fabs(evn(0)), 0.1);  // at least one component inside the layer
  auto sat = [](double x) { return std::clamp(x / 0.1, -1.0, 1.0); };
  const Vector2 diff = -0.6 * P * (Vector2(sat(evn(0)), sat(evn(1))) - Vector2(sgn(evn(0)), sgn(evn(1))));
  EXPECT_GT(diff.norm(), 1e-3);
  EXPECT_LT(((a.tau_nm - b.tau_nm) - diff).norm(), 1e-12);
}

// Between impacts (tool off the surface, rebounding after an impact) with the
// parameters known, V = ½ e_vᵀ M e_v decreases (Eq. 27–28). Returns V at
// every control sample.
std::vector<double> rebound_lyapunov(double period_s, bool delay, double duration_s) {
  const Arm2LinkKinematics kin;
  StraightConstraint c(kin);
  c.set_surface_point({-0.2, 0.548});  // relocated by the first impact
  const TransitionLaw law(paper_gains());
  testing::RigidArmSim sim(kTrueBeta, {});  // no contact: between impacts
  // Rebound: 1 mm off the surface, leaving at 0.3 m/s while feeding at 0.07 m/s.
  EXPECT_TRUE(kin.inverse({-0.2, 0.547}, Elbow::kPositive, sim.q));
  sim.qdot = kin.jacobian(sim.q).inverse() * Vector2(0.07, -0.3);
  std::vector<double> V;
  testing::run_closed_loop(
      sim, period_s, static_cast<int>(std::lround(duration_s / period_s)),
      [&](const Measurement& m) {
        JointReference r;  // projected desired: on the relocated surface, tangential feed
        EXPECT_TRUE(kin.joint_reference({-0.2 + 0.07 * m.t_s, 0.548}, {0.07, 0.0}, {0, 0},
                                        Elbow::kPositive, r));
        const LawOutput o = law.compute(m, r, kTrueBeta, c);
        V.push_back(0.5 * o.e_v_rad_s.dot(mass_matrix(m.q_rad, kTrueBeta) * o.e_v_rad_s));
        return o.tau_nm;
      },
      {}, delay);
  return V;
}

// The continuous-time statement: with a fast loop and no transport delay V
// falls at every sample until it reaches the chattering floor of the sgn term.
TEST(TransitionLaw, LyapunovFunctionDecreasesBetweenImpactsFastLoop) {
  const std::vector<double> V = rebound_lyapunov(0.0005, false, 1.0);
  const double V0 = V.front();
  ASSERT_GT(V0, 1e-2);
  std::size_t k = 1;
  for (; k < V.size() && V[k - 1] > 1e-2 * V0; ++k) EXPECT_LT(V[k], V[k - 1]) << "sample " << k;
  EXPECT_LT(k, V.size()) << "V did not reach 1 % of V0";
  std::printf("[ measured ] 0.5 ms, no delay: V0 = %.4g J, monotone down to 1 %% in %.3f s\n", V0,
              0.0005 * static_cast<double>(k));
}

// The bench loop: 4 ms with one period of torque delay. The sgn term then
// chatters with a period of a few cycles, so V is judged on its envelope:
// the maximum of V over each 40 ms window falls window after window until
// V is below 3 % of V0 (the chattering floor is about 0.3 % of V0 here), and
// V stays below 5 % of V0 afterwards.
TEST(TransitionLaw, LyapunovFunctionDecreasesBetweenImpactsWithBusDelay) {
  const std::vector<double> V = rebound_lyapunov(0.004, true, 1.5);
  const double V0 = V.front();
  ASSERT_GT(V0, 1e-2);
  const std::size_t w = 10;  // 40 ms windows
  std::vector<double> env;
  for (std::size_t i = 0; i + w <= V.size(); i += w) {
    env.push_back(*std::max_element(V.begin() + static_cast<long>(i), V.begin() + static_cast<long>(i + w)));
  }
  std::size_t k = 1;
  for (; k < env.size() && env[k - 1] > 0.03 * V0; ++k) EXPECT_LT(env[k], env[k - 1]) << "window " << k;
  ASSERT_LT(k, env.size()) << "V did not fall to 3 % of V0";
  for (std::size_t j = k; j < env.size(); ++j) EXPECT_LT(env[j], 0.05 * V0) << "window " << j;
  std::printf("[ measured ] 4 ms + 1 period delay: V0 = %.4g J, envelope below 3 %% after %.3f s, "
              "final V = %.3g J\n", V0, 0.04 * static_cast<double>(k), V.back());
}

}  // namespace
}  // namespace hil::control
