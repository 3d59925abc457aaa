// control/elastic_arm_model.hpp: Eq. 1–3 with Table 1 against independent
// computations (energies of the point masses, the rotors' own equation).
#include "control/elastic_arm_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

// Positions of the bodies' centres for q1 (link 1, motor 2, link 2, tool).
struct Bodies {
  Vector2 c1, motor, c2, tool;
};

Bodies bodies(const ElasticArmParams& p, const Vector2& q) {
  const Vector2 e1(std::cos(q[0]), std::sin(q[0])), e2(std::cos(q[0] + q[1]), std::sin(q[0] + q[1]));
  return {p.lc1_m * e1, p.l1_m * e1, p.l1_m * e1 + p.lc2_m * e2, p.l1_m * e1 + p.l2_m * e2};
}

double potential(const ElasticArmParams& p, const Vector2& q) {
  const Bodies b = bodies(p, q);
  return p.gravity_m_s2 * (p.m1_kg * b.c1[1] + p.motor_mass_kg * b.motor[1] + p.m2_kg * b.c2[1] + p.tool_mass_kg * b.tool[1]);
}

double kinetic(const ElasticArmParams& p, const Vector2& q, const Vector2& qd) {
  const double h = 1e-6;
  const Bodies a = bodies(p, q - h * qd), b = bodies(p, q + h * qd);
  auto v2 = [&](const Vector2& x0, const Vector2& x1) { return ((x1 - x0) / (2 * h)).squaredNorm(); };
  const double w1 = qd[0], w2 = qd[0] + qd[1];
  return 0.5 * (p.m1_kg * v2(a.c1, b.c1) + p.motor_mass_kg * v2(a.motor, b.motor) + p.m2_kg * v2(a.c2, b.c2) +
                p.tool_mass_kg * v2(a.tool, b.tool) + p.I1_kgm2 * w1 * w1 + (p.I2_kgm2 + p.tool_inertia_kgm2) * w2 * w2);
}

TEST(ElasticArmModel, Table1RotorAndSpringAreLinkSideReferred) {
  const ElasticArmModel m;
  EXPECT_DOUBLE_EQ(m.rotor_inertia()(0, 0), 0.00045 * 100.0 * 100.0);  // J_rotor N² = 4.5 kg·m²
  EXPECT_DOUBLE_EQ(m.rotor_inertia()(1, 1), 4.5);
  EXPECT_DOUBLE_EQ(m.stiffness()(0, 0), 1.0e5);
  EXPECT_DOUBLE_EQ(m.spring_torque(Vector2(1e-3, -2e-3))[1], -200.0);
}

TEST(ElasticArmModel, InertiaMatchesTheBodiesKineticEnergy) {
  const ElasticArmModel m;
  for (const Vector2& q : {Vector2(0.3, 1.2), Vector2(-0.7, 2.4), Vector2(1.9, -0.5)}) {
    const Vector2 qd(0.8, -1.3);
    EXPECT_NEAR(0.5 * qd.dot(m.link_inertia(q) * qd), kinetic(m.params(), q, qd), 1e-7);
  }
}

TEST(ElasticArmModel, GravityIsTheGradientOfThePotential) {
  const ElasticArmModel m;
  const Vector2 q(0.4, 1.1);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Vector2 dq = Vector2::Zero();
    dq[i] = h;
    EXPECT_NEAR(m.gravity(q)[i], (potential(m.params(), q + dq) - potential(m.params(), q - dq)) / (2 * h), 1e-6);
  }
  ElasticArmParams flat;
  flat.gravity_m_s2 = 0.0;
  EXPECT_EQ(ElasticArmModel(flat).gravity(q), Vector2::Zero());
}

TEST(ElasticArmModel, CoriolisMakesBdotMinus2CSkew) {
  const ElasticArmModel m;
  const Vector2 q(0.2, 0.9), qd(1.1, -0.6);
  const double h = 1e-6;
  const Matrix2 Bdot = (m.link_inertia(q + h * qd) - m.link_inertia(q - h * qd)) / (2 * h);
  const Matrix2 S = Bdot - 2.0 * m.coriolis(q, qd);
  EXPECT_LT((S + S.transpose()).norm(), 1e-7);
}

TEST(ElasticArmModel, Eq2Eq3AreTheRotorEquationMinusTheLinkAcceleration) {
  const ElasticArmModel m;
  const Vector2 q1(0.5, 1.3), q1d(0.4, -0.9), z(1e-3, -4e-4), u(30.0, -12.0), f(5.0, -20.0);
  // Rotors: J q̈2 + K z = u; z̈ = q̈2 − q̈1.
  const Vector2 q2dd = (u - m.spring_torque(z)).cwiseQuotient(m.rotor_inertia().diagonal());
  const Vector2 zdd = q2dd - m.link_acceleration(q1, q1d, z, f);
  EXPECT_LT((m.deflection_acceleration(q1, q1d, z, u, f) - zdd).norm(), 1e-9 * zdd.norm());
  // Eq. 1 itself.
  const Vector2 q1dd = m.link_acceleration(q1, q1d, z, f);
  const Vector2 lhs = m.link_inertia(q1) * q1dd + m.coriolis(q1, q1d) * q1d + m.gravity(q1);
  EXPECT_LT((lhs - m.spring_torque(z) - m.kinematics().jacobian(q1).transpose() * f).norm(), 1e-9);
}

TEST(ElasticArmModel, RejectsABadValueByName) {
  ElasticArmParams p;
  p.stiffness_nm_rad[1] = -1.0;
  try {
    ElasticArmModel m(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stiffness_nm_rad[1]"), std::string::npos) << e.what();
  }
  p = {};
  p.reduction = 0.0;
  EXPECT_THROW(ElasticArmModel{p}, ConfigError);
}

}  // namespace
}  // namespace hil::control
