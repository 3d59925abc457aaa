// control/elastic_gain_preconditions.hpp: Eq. 22–23 and 30–38 of Barasuol et al.
#include "control/elastic_gain_preconditions.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

Matrix2 coupling() { return coupling_matrix(ElasticArmModel{}, Vector2(0.3, 1.6)); }

TEST(ElasticGainPreconditions, CuttingMatrixGivesTheForceOfEq21) {
  const CuttingProcess p;
  // Feed along +x (β = 0) at 20 mm/s, δ = 9 mm: F_c = c_A δ v = 40 N (Eq. 41),
  // concordant h = F_c (cos α, sin α) = (34.6, 20.0) N (Eq. 42).
  const Vector2 h = cutting_matrix(p, 0.009, 0.0, CuttingMotion::kConcordant) * Vector2(0.02, 0.0);
  EXPECT_NEAR(h[0], 34.64, 0.01);
  EXPECT_NEAR(h[1], 20.0, 0.01);
  const Vector2 hd = cutting_matrix(p, 0.009, 0.0, CuttingMotion::kDiscordant) * Vector2(0.02, 0.0);
  EXPECT_LT((hd + h).norm(), 1e-12);
}

TEST(ElasticGainPreconditions, AIsBlockTriangularSoItsEigenvaluesIgnoreTheCoupling) {
  const Matrix2 c_a = cutting_matrix(CuttingProcess{}, 0.009, 0.7, CuttingMotion::kDiscordant);
  const Matrix8 A1 = closed_loop_matrix({}, {}, c_a, coupling());
  const Matrix8 A0 = closed_loop_matrix({}, {}, c_a, Matrix2::Zero());
  EXPECT_TRUE((A1.block<4, 4>(4, 0).array() == 0.0).all());
  auto sorted = [](const Matrix8& A) {
    Eigen::VectorXcd e = Eigen::EigenSolver<Matrix8>(A, false).eigenvalues();
    std::sort(e.data(), e.data() + 8, [](auto a, auto b) { return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag()); });
    return e;
  };
  EXPECT_LT((sorted(A1) - sorted(A0)).norm(), 1e-3);
}

TEST(ElasticGainPreconditions, ClosedFormsOfEq37MatchTheEigenvaluesOfA) {
  const CuttingProcess p;
  const ImpedanceGains g;
  const double beta = -p.alpha_rad;  // the resultant force along x
  const Matrix8 A = closed_loop_matrix(g, {}, cutting_matrix(p, p.depth_max_m, beta, CuttingMotion::kDiscordant), coupling());
  const Eigen::VectorXcd e = Eigen::EigenSolver<Matrix8>(A, false).eigenvalues();
  const PreconditionReport rep = check_gain_preconditions(g, {}, p, coupling());
  int matched = 0;
  for (const auto& c : rep.checks) {
    if (std::string(c.equation) != "Eq. 37" || c.motion != CuttingMotion::kDiscordant || std::abs(c.beta_rad - beta) > 1e-12) continue;
    for (const Complex& l : c.lambda)
      for (int i = 0; i < 8; ++i)
        if (std::abs(e[i] - l) < 1e-6 * std::abs(l)) ++matched;
  }
  EXPECT_EQ(matched, 2);
}

TEST(ElasticGainPreconditions, Table5GainsAreStable) {
  const PreconditionReport rep = check_gain_preconditions({}, {}, CuttingProcess{}, coupling());
  EXPECT_TRUE(rep.stable) << rep.verdict();
  EXPECT_EQ(rep.checks.size(), 8u);
  for (const auto& c : rep.checks) EXPECT_TRUE(c.ok) << c.equation;
  // Isotropic gains: C_A has the eigenvalues 0 and ±f_c cos α for every β,
  // so the slowest pole is the concordant s² B + (D + c_A δ̄ cos α) s + K root.
  const double d = 2500.0 + 2.2222e5 * 0.009 * std::cos(kPi / 6);
  const double slow = (-d + std::sqrt(d * d - 4.0 * 10.0 * 20000.0)) / 20.0;
  EXPECT_NEAR(rep.max_real_part, slow, 1e-6 * std::abs(slow));
  EXPECT_EQ(rep.worst_motion, CuttingMotion::kConcordant);
  EXPECT_NE(rep.verdict().find("stable: yes"), std::string::npos) << rep.verdict();
  for (const Complex& l : rep.rotor_eigenvalues) EXPECT_NEAR(l.real(), -200.0, 1e-9);  // Eq. 32, critically damped
}

TEST(ElasticGainPreconditions, TooLittleDampingIsUnstableInDiscordantMotionAndNamesTheEigenvalue) {
  ImpedanceGains g;
  g.d_m_n_s_m = Vector2(1500.0, 1500.0);  // below c_A δ̄ cos α = 1732 N·s/m: Eq. 37–38 fail
  const PreconditionReport rep = check_gain_preconditions(g, {}, CuttingProcess{}, coupling());
  EXPECT_FALSE(rep.stable);
  EXPECT_EQ(rep.worst_motion, CuttingMotion::kDiscordant);
  // s² 10 + (1500 − 1732.1) s + 20000: Re λ = 232.1 / 20 = +11.6 1/s.
  const double d = 1500.0 - 2.2222e5 * 0.009 * std::cos(kPi / 6);
  EXPECT_NEAR(rep.max_real_part, -d / 20.0, 1e-6);
  int failed = 0;
  for (const auto& c : rep.checks) failed += c.ok ? 0 : 1;
  EXPECT_EQ(failed, 4);  // the four discordant directions; concordant motion adds damping
  const std::string v = rep.verdict();
  EXPECT_NE(v.find("stable: no (max real part 11.6"), std::string::npos) << v;
  EXPECT_NE(v.find("discordant"), std::string::npos) << v;
  EXPECT_NE(v.find("Eq. 37 violated"), std::string::npos) << v;
  EXPECT_NE(v.find("Eq. 38 violated"), std::string::npos) << v;
}

TEST(ElasticGainPreconditions, TheRotorGainsAsPrintedHaveASlowPole) {
  RotorGains printed;
  printed.k_d_1_s = Vector2(40000.0, 40000.0);
  printed.k_p_1_s2 = Vector2(400.0, 400.0);
  const PreconditionReport rep = check_gain_preconditions({}, printed, CuttingProcess{}, coupling());
  // s² + 40000 s + 400: λ ≈ −0.01 1/s (2 % settling ≈ 400 s), stable but far
  // from t_r = 0.02 s; the critically damped pair is K_D = 400, K_P = 40000.
  EXPECT_NEAR(rep.max_real_part, -0.01, 1e-5);
  EXPECT_TRUE(rep.stable);
}

TEST(ElasticGainPreconditions, RejectsBadGainsByName) {
  ImpedanceGains g;
  g.k_m_n_m[1] = 0.0;
  try {
    check_gain_preconditions(g, {}, CuttingProcess{}, coupling());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ImpedanceGains.k_m_n_m[1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::control
