// control/fivebar_dynamics.hpp: Uddin & Nasu Eq. 6–8 with rotors, end mass,
// friction and the balancer's joint torque.
#include "control/fivebar_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

const Vector2 kPoses[] = {Vector2(1.48, 2.39), Vector2(1.96, 3.08), Vector2(0.3, 1.9), Vector2(2.5, 4.0)};

TEST(FivebarDynamics, MassMatrixIsSymmetricPositiveDefiniteAndEqualsEq6WithoutExtras) {
  FivebarMassParams p;
  const FivebarDynamics dyn(p);
  for (const Vector2& q : kPoses) {
    const Matrix2 M = dyn.mass_matrix(q);
    EXPECT_EQ(M(0, 1), M(1, 0));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix2>(M).eigenvalues().minCoeff(), 1e-3);
  }
  p.rotor1_kgm2 = p.rotor2_kgm2 = p.end_mass_kg = 0.0;
  const FivebarDynamics bare(p);
  const Vector2 q(1.2, 2.9);
  // Eq. 6 with Table 1 typed in by hand.
  const double m11 = 0.005 + 0.43 * 0.154 * 0.154 + 0.010 + 0.72 * 0.130 * 0.130 + 1.413 * 0.26 * 0.26;
  const double m22 = 0.002 + 0.60 * 0.038 * 0.038 + 0.0231 + 1.413 * 0.074 * 0.074 + 0.72 * 0.12 * 0.12;
  const double m12 = (0.72 * 0.12 * 0.130 - 1.413 * 0.26 * 0.074) * std::cos(q[1] - q[0]);
  const Matrix2 M = bare.mass_matrix(q);
  EXPECT_NEAR(M(0, 0), m11, 1e-15);
  EXPECT_NEAR(M(1, 1), m22, 1e-15);
  EXPECT_NEAR(M(0, 1), m12, 1e-15);
}

TEST(FivebarDynamics, GravityIsTheGradientOfThePotentialEnergy) {
  const FivebarDynamics dyn;
  const double h = 1e-6;
  for (const Vector2& q : kPoses)
    for (int j = 0; j < 2; ++j) {
      Vector2 dq = Vector2::Zero();
      dq[j] = h;
      const double dV = (dyn.potential_energy(q + dq) - dyn.potential_energy(q - dq)) / (2 * h);
      EXPECT_NEAR(dyn.gravity(q)[j], dV, 1e-7);
    }
}

TEST(FivebarDynamics, CoriolisTermsAreTheChristoffelSymbolsOfM) {
  // H_i = Σ_jk (∂M_ij/∂q_k − ½ ∂M_jk/∂q_i) q̇_j q̇_k, derivatives of M by differences.
  const FivebarDynamics dyn;
  const double h = 1e-6;
  const Vector2 qd(0.8, -1.7);
  for (const Vector2& q : kPoses) {
    Matrix2 dM[2];
    for (int k = 0; k < 2; ++k) {
      Vector2 dq = Vector2::Zero();
      dq[k] = h;
      dM[k] = (dyn.mass_matrix(q + dq) - dyn.mass_matrix(q - dq)) / (2 * h);
    }
    Vector2 H = Vector2::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) H[i] += (dM[k](i, j) - 0.5 * dM[i](j, k)) * qd[j] * qd[k];
    EXPECT_NEAR((dyn.coriolis(q, qd) - H).norm(), 0.0, 1e-8);
  }
}

TEST(FivebarDynamics, BalancerTorqueIsTheVirtualWorkOfAnUpwardLiftAtTheEndPoint) {
  const FivebarDynamics dyn;
  const double h = 1e-6, lift = 12.0;
  for (const Vector2& q : kPoses)
    for (int j = 0; j < 2; ++j) {
      Vector2 dq = Vector2::Zero();
      dq[j] = h;
      const double dy = (dyn.kinematics().forward(q + dq)[1] - dyn.kinematics().forward(q - dq)[1]) / (2 * h);
      EXPECT_NEAR(dyn.balancer_torque(q, lift)[j], lift * dy, 1e-7);
    }
}

TEST(FivebarDynamics, FrictionIsCoulombPlusViscousAndOpposesMotion) {
  FivebarMassParams p;
  p.coulomb_nm = Vector2(0.05, 0.1);
  p.viscous_nms = Vector2(0.01, 0.02);
  const FivebarDynamics dyn(p);
  const Vector2 f = dyn.friction(Vector2(1.0, -2.0));
  EXPECT_NEAR(f[0], 0.05 + 0.01, 1e-9);
  EXPECT_NEAR(f[1], -0.1 - 0.04, 1e-9);
  EXPECT_EQ(dyn.friction(Vector2::Zero()).norm(), 0.0);
  p.m4_kg = -1.0;
  EXPECT_THROW(FivebarDynamics{p}, ConfigError);
}

}  // namespace
}  // namespace hil::control
