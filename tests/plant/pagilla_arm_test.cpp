// The ODE arm against the paper's joint-space model, Pagilla & Yu (2001)
// Eq. 40–42, written here independently of plant/pagilla_arm.cpp.
#include "plant/pagilla_arm.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "plant/ode_runtime.hpp"

namespace hil::plant {
namespace {

constexpr double p1 = 3.25, p2 = 0.12, p3 = 0.20;  // the paper's true values

Eigen::Matrix2d M_paper(const Eigen::Vector2d& q) {  // Eq. 41
  const double c2 = std::cos(q(1));
  Eigen::Matrix2d M;
  M << p1 + 2 * p3 * c2, p2 + p3 * c2, p2 + p3 * c2, p2;
  return M;
}

Eigen::Matrix2d C_paper(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {  // Eq. 42
  const double s2 = std::sin(q(1));
  Eigen::Matrix2d C;
  C << -2 * qd(1) * p3 * s2, -qd(1) * p3 * s2, qd(0) * p3 * s2, 0.0;
  return C;
}

Eigen::Vector2d vec(std::span<const double> s) { return Eigen::Vector2d(s[0], s[1]); }

TEST(PagillaArmParams, CellMdMassesGiveExactlyThePapersCoupledParameters) {
  const auto p = PagillaArmParams{}.coupled_parameters();
  EXPECT_NEAR(p[0], 3.25, 1e-12);
  EXPECT_NEAR(p[1], 0.12, 1e-12);
  EXPECT_NEAR(p[2], 0.20, 1e-12);
}

// Runs the arm under τ(t) and compares the finite-difference acceleration of
// each step with M(q)⁻¹ (τ − b q̇ − C(q, q̇) q̇).
void check_dynamics(const std::array<double, 2>& viscous, double h = 1e-4) {
  OdeWorld ode;
  PagillaArmParams params;
  params.coulomb_friction_nm = {0.0, 0.0};
  params.viscous_friction_nm_s_per_rad = viscous;
  PagillaArm arm(ode.world(), params);
  const std::array<double, 2> q0{0.3, 1.2}, qd0{0.5, -1.0};
  arm.set_joint_state(q0, qd0);
  double max_err = 0.0, max_acc = 0.0, max_speed = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(1.0 / h)); ++k) {  // 1 s
    const double t = k * h;
    const Eigen::Vector2d tau(30.0 * std::sin(2 * M_PI * 0.7 * t), 5.0 * std::cos(2 * M_PI * 1.3 * t));
    const Eigen::Vector2d q = vec(arm.joint_positions()), qd = vec(arm.joint_velocities());
    const Eigen::Vector2d b(viscous[0], viscous[1]);
    const Eigen::Vector2d qdd_model =
        M_paper(q).inverse() * (tau - b.cwiseProduct(qd) - C_paper(q, qd) * qd);
    const std::array<double, 2> tau_a{tau(0), tau(1)};
    arm.set_joint_torques(tau_a);
    arm.step(h);
    const Eigen::Vector2d qdd_ode = (vec(arm.joint_velocities()) - qd) / h;
    // The first steps after placing the arm carry ODE's velocity-level
    // constraint start-up (the hinge drift correction settles in ~10 steps).
    if (k >= 10) max_err = std::max(max_err, (qdd_ode - qdd_model).cwiseAbs().maxCoeff());
    max_acc = std::max(max_acc, qdd_model.cwiseAbs().maxCoeff());
    max_speed = std::max(max_speed, qd.cwiseAbs().maxCoeff());
  }
  // Tolerance: 0.1 % of the largest acceleration of the run (measured:
  // about 0.02 %; what is left is ODE's constraint stabilisation).
  EXPECT_GT(max_acc, 10.0);    // the trajectory is not trivial
  EXPECT_GT(max_speed, 2.0);   // and Coriolis/centripetal terms matter
  EXPECT_LT(max_err, 1e-3 * max_acc) << "max |q̈_ode − q̈_model| = " << max_err << " rad/s², max |q̈| = " << max_acc;
}

TEST(PagillaArm, AccelerationsMatchEq40to42WithoutFriction) { check_dynamics({0.0, 0.0}); }
TEST(PagillaArm, AccelerationsMatchEq40to42WithViscousFriction) { check_dynamics({0.8, 0.3}); }
TEST(PagillaArm, AccelerationsMatchEq40to42FineStep) { check_dynamics({0.0, 0.0}, 1e-5); }

TEST(PagillaArm, ToolIsAtTheForwardKinematicsOfTheJointState) {
  OdeWorld ode;
  PagillaArm arm(ode.world(), PagillaArmParams{});
  const std::array<double, 2> q{1.2791, 1.6843}, qd{0.3, -0.2};
  arm.set_joint_state(q, qd);
  const ToolState ts = arm.tool_state();
  const double x = 0.5 * std::cos(q[0]) + 0.4 * std::cos(q[0] + q[1]);
  const double y = 0.5 * std::sin(q[0]) + 0.4 * std::sin(q[0] + q[1]);
  EXPECT_NEAR(ts.p_WT_W.x(), x, 1e-12);
  EXPECT_NEAR(ts.p_WT_W.y(), y, 1e-12);
  const double vx = -0.5 * std::sin(q[0]) * qd[0] - 0.4 * std::sin(q[0] + q[1]) * (qd[0] + qd[1]);
  EXPECT_NEAR(ts.v_WT_W.x(), vx, 1e-12);
  EXPECT_NEAR(arm.joint_positions()[0], q[0], 1e-12);
  EXPECT_NEAR(arm.joint_positions()[1], q[1], 1e-12);
}

TEST(PagillaArm, EffectiveMassIsTheResponseToAToolImpulse) {
  OdeWorld ode;
  PagillaArmParams params;
  params.coulomb_friction_nm = {0.0, 0.0};
  params.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  PagillaArm arm(ode.world(), params);
  const std::array<double, 2> q{1.2791, 1.6843}, qd{0.0, 0.0};  // near A, elbow q2 > 0
  arm.set_joint_state(q, qd);
  const Eigen::Vector3d n(0.0, -1.0, 0.0);
  const double m = arm.tool_effective_mass_kg(n);
  const double F = 10.0, h = 1e-6;
  arm.add_tool_force(F * n, arm.tool_state().p_WT_W);
  arm.step(h);
  const double dv = arm.tool_state().v_WT_W.dot(n);
  EXPECT_NEAR(dv, F * h / m, 1e-4 * F * h / m);
  EXPECT_NEAR(m, 0.774, 0.01);  // docs/plant.md quotes it
}

TEST(PagillaArm, JointAnglesAreContinuousPastPi) {
  OdeWorld ode;
  PagillaArmParams params;
  params.coulomb_friction_nm = {0.0, 0.0};
  params.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  PagillaArm arm(ode.world(), params);
  const std::array<double, 2> q{3.0, 0.5}, qd{2.0, 0.0};
  arm.set_joint_state(q, qd);
  for (int k = 0; k < 2000; ++k) arm.step(1e-4);  // 0.2 s at about 2 rad/s
  EXPECT_GT(arm.joint_positions()[0], M_PI);
}

}  // namespace
}  // namespace hil::plant
