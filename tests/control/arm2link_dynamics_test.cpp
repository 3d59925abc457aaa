#include "control/arm2link_dynamics.hpp"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

const Vector3 kTrueBeta(3.25, 0.12, 0.20);

TEST(Arm2LinkDynamics, CellLinkParametersGiveThePaperInertialParameters) {
  const Vector3 p = inertial_parameters(Arm2LinkGeometry{}, Arm2LinkInertia{});
  EXPECT_NEAR(p(0), 3.25, 1e-12);
  EXPECT_NEAR(p(1), 0.12, 1e-12);
  EXPECT_NEAR(p(2), 0.20, 1e-12);
}

TEST(Arm2LinkDynamics, InvalidLinkMassThrowsNamingIt) {
  Arm2LinkInertia in;
  in.m2_kg = 0.0;
  try {
    inertial_parameters(Arm2LinkGeometry{}, in);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m2_kg"), std::string::npos);
  }
}

TEST(Arm2LinkDynamics, MassMatrixIsEq41AndPositiveDefinite) {
  for (double q2 = -3.1; q2 <= 3.1; q2 += 0.2) {
    const Matrix2 M = mass_matrix({0.3, q2}, kTrueBeta);
    const double c2 = std::cos(q2);
    EXPECT_NEAR(M(0, 0), 3.25 + 0.4 * c2, 1e-14);
    EXPECT_NEAR(M(0, 1), 0.12 + 0.2 * c2, 1e-14);
    EXPECT_NEAR(M(1, 0), M(0, 1), 0.0);
    EXPECT_NEAR(M(1, 1), 0.12, 1e-14);
    Eigen::SelfAdjointEigenSolver<Matrix2> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
}

// Coriolis/centripetal vector from the Lagrangian, independently:
// c(q, q̇) = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, by central finite differences of M.
Vector2 lagrangian_coriolis(const Vector2& q, const Vector2& qd) {
  const double h = 1e-6;
  const Matrix2 Mdot = (mass_matrix(q + h * qd, kTrueBeta) - mass_matrix(q - h * qd, kTrueBeta)) / (2 * h);
  Vector2 grad;
  for (int j = 0; j < 2; ++j) {
    Vector2 dq = Vector2::Zero();
    dq(j) = h;
    grad(j) = (qd.dot(mass_matrix(q + dq, kTrueBeta) * qd) - qd.dot(mass_matrix(q - dq, kTrueBeta) * qd)) / (2 * h);
  }
  return Mdot * qd - 0.5 * grad;
}

TEST(Arm2LinkDynamics, Eq42TimesQdotIsTheLagrangianCoriolisVector) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 50; ++i) {
    const Vector2 q(u(rng), u(rng)), qd(u(rng), u(rng));
    const Vector2 c = lagrangian_coriolis(q, qd);
    EXPECT_LT((coriolis_matrix(q, qd, kTrueBeta, CoriolisForm::kPaperEq42) * qd - c).norm(), 1e-7);
    EXPECT_LT((coriolis_matrix(q, qd, kTrueBeta, CoriolisForm::kChristoffel) * qd - c).norm(), 1e-7);
  }
}

TEST(Arm2LinkDynamics, Eq42IsAsPrinted) {
  const Vector2 q(0.1, 0.7), qd(0.9, -1.1);
  const double s2 = std::sin(0.7);
  const Matrix2 C = coriolis_matrix(q, qd, kTrueBeta);
  EXPECT_NEAR(C(0, 0), -2 * qd(1) * 0.2 * s2, 1e-15);
  EXPECT_NEAR(C(0, 1), -qd(1) * 0.2 * s2, 1e-15);
  EXPECT_NEAR(C(1, 0), qd(0) * 0.2 * s2, 1e-15);
  EXPECT_EQ(C(1, 1), 0.0);
}

TEST(Arm2LinkDynamics, ChristoffelFormMakesMdotMinusTwoCSkewSymmetric) {
  const double h = 1e-6;
  const Vector2 q(0.5, 1.1), qd(0.7, -1.4);
  const Matrix2 Mdot = (mass_matrix(q + h * qd, kTrueBeta) - mass_matrix(q - h * qd, kTrueBeta)) / (2 * h);
  const Matrix2 N = Mdot - 2.0 * coriolis_matrix(q, qd, kTrueBeta, CoriolisForm::kChristoffel);
  EXPECT_LT((N + N.transpose()).norm(), 1e-8);
  // Eq. 42 as printed is not skew in this sense (documented in docs/control.md).
  const Matrix2 N42 = Mdot - 2.0 * coriolis_matrix(q, qd, kTrueBeta, CoriolisForm::kPaperEq42);
  EXPECT_GT((N42 + N42.transpose()).norm(), 1e-2);
}

TEST(Arm2LinkDynamics, RegressorTimesBetaEqualsMqddrPlusCqdr) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0), p(0.05, 4.0);
  for (const CoriolisForm form : {CoriolisForm::kPaperEq42, CoriolisForm::kChristoffel}) {
    for (int i = 0; i < 100; ++i) {
      const Vector2 q(u(rng), u(rng)), qd(u(rng), u(rng)), qdr(u(rng), u(rng)), qddr(u(rng), u(rng));
      const Vector3 beta(p(rng), p(rng), p(rng));
      const Vector2 lhs = regressor(q, qd, qdr, qddr, form) * beta;
      const Vector2 rhs = mass_matrix(q, beta) * qddr + coriolis_matrix(q, qd, beta, form) * qdr;
      EXPECT_LT((lhs - rhs).norm(), 1e-12);
    }
  }
}

TEST(Arm2LinkDynamics, RegressorWithQdotREqualQdotIsThePrintedMatrix) {
  const Vector2 q(0.2, -0.9), qd(1.3, -0.4), qdd(-2.0, 0.6);
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  Matrix23 printed;
  printed << qdd(0), qdd(1), c2 * (2 * qdd(0) + qdd(1)) - qd(1) * (2 * qd(0) + qd(1)) * s2,  //
      0.0, qdd(0) + qdd(1), qdd(0) * c2 + qd(0) * qd(0) * s2;
  EXPECT_LT((regressor(q, qd, qd, qdd) - printed).norm(), 1e-14);
}

}  // namespace
}  // namespace hil::control
