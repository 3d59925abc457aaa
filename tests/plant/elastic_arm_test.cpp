// The elastic-joint arm's ODE model (plant/elastic_arm.hpp) against Eq. 1–3
// of Barasuol et al., with the controller's pure-math model
// (control/elastic_arm_model.hpp) as the independent reference.
#include "plant/elastic_arm.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/elastic_arm_model.hpp"
#include "plant/ode_runtime.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

constexpr double kStep = 1e-4;  // the plant's default internal step

ElasticArmParams frictionless(double gravity = 9.81) {
  ElasticArmParams p;
  p.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  p.coulomb_friction_nm = {0.0, 0.0};
  p.gravity_m_s2 = gravity;
  return p;
}

control::ElasticArmModel reference(const ElasticArmParams& p) {
  control::ElasticArmParams c;
  c.stiffness_nm_rad = Eigen::Vector2d(p.stiffness_nm_per_rad[0], p.stiffness_nm_per_rad[1]);
  c.gravity_m_s2 = p.gravity_m_s2;
  return control::ElasticArmModel(c);  // Table 1 otherwise: the same defaults
}

TEST(ElasticArm, LinkInertiaCoriolisAndGravityAreTheControllersEq1) {
  const ElasticArmParams p;
  const auto model = reference(p);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0.3, 1.2), Eigen::Vector2d(-0.7, -2.0), Eigen::Vector2d(2.0, 0.1)}) {
    const Eigen::Vector2d qd(0.7, -1.3);
    EXPECT_LT((elastic_link_inertia(p, q) - model.link_inertia(q)).norm(), 1e-12);
    EXPECT_LT((elastic_coriolis_torque(p, q, qd) - model.coriolis(q, qd) * qd).norm(), 1e-12);
    EXPECT_LT((elastic_gravity_torque(p, q) - model.gravity(q)).norm(), 1e-12);
    EXPECT_LT((elastic_jacobian(p, q) - model.kinematics().jacobian(q)).norm(), 1e-15);
  }
  EXPECT_DOUBLE_EQ(p.rotor_inertia_link_side(), 4.5);  // 0.00045 · 100²
}

// One tiny step from rest with a deflection and torques: the ODE links'
// acceleration is Eq. 1's q̈1, the deflection's Eq. 2–3's z̈ with u = N τ_m
// (the drive's motor torque through the reduction). At rest: ODE's hinges
// are velocity-level constraints, which bring the centripetal terms in
// over the following steps, not within one; C q̇1 is checked over a motion
// against the rigid arm below.
TEST(ElasticArm, OneStepAccelerationsAreEq1AndEq2) {
  const ElasticArmParams p = frictionless();
  const auto model = reference(p);
  OdeWorld ode;
  ElasticArm arm(ode.world(), p);
  const Eigen::Vector2d q1(0.4, 1.1), q1d(0.0, 0.0), z(2e-3, -1e-3), zd(0.0, 0.0);
  arm.set_elastic_state(q1, q1d, q1 + z, q1d + zd);
  const std::array<double, 2> tau_m{0.6, -0.25};  // motor side
  arm.set_joint_torques(tau_m);
  // The plant's step: ODE's hinge stabilisation (ERP) turns rounding-level
  // anchor gaps into velocities ∝ 1/h, which a much shorter step would amplify.
  const double h = kStep;
  arm.step(h);
  const Eigen::Vector2d q1dd = (arm.link_rates() - q1d) / h;
  const Eigen::Vector2d zdd = ((arm.rotor_rates() - arm.link_rates()) - zd) / h;
  const Eigen::Vector2d u(100.0 * tau_m[0], 100.0 * tau_m[1]);
  const Eigen::Vector2d q1dd_ref = model.link_acceleration(q1, q1d, z);
  const Eigen::Vector2d zdd_ref = model.deflection_acceleration(q1, q1d, z, u);
  EXPECT_LT((q1dd - q1dd_ref).norm(), 1e-4 * q1dd_ref.norm()) << q1dd.transpose() << " vs " << q1dd_ref.transpose();
  EXPECT_LT((zdd - zdd_ref).norm(), 1e-4 * zdd_ref.norm()) << zdd.transpose() << " vs " << zdd_ref.transpose();
  // The drives see the motors: θ = N q2; the load side the links.
  EXPECT_NEAR(arm.joint_positions()[0], 100.0 * arm.rotor_angles()(0), 1e-12);
  EXPECT_NEAR(arm.joint_velocities()[1], 100.0 * arm.rotor_rates()(1), 1e-12);
  EXPECT_EQ(arm.load_positions()[0], arm.link_angles()(0));
  EXPECT_EQ(arm.load_velocities()[1], arm.link_rates()(1));
}

// Rigid arm with the rotors on the links (z ≡ 0): (B + J) q̈ + C q̇ + g1 = u.
struct RigidArm {
  ElasticArmParams p;
  Eigen::Vector2d q, qd;
  Eigen::Vector2d acc(const Eigen::Vector2d& qq, const Eigen::Vector2d& qqd, const Eigen::Vector2d& u) const {
    const Eigen::Matrix2d M = elastic_link_inertia(p, qq) + p.rotor_inertia_link_side() * Eigen::Matrix2d::Identity();
    return M.lu().solve(u - elastic_coriolis_torque(p, qq, qqd) - elastic_gravity_torque(p, qq));
  }
  void rk4(double h, const Eigen::Vector2d& u) {
    const Eigen::Vector2d k1q = qd, k1v = acc(q, qd, u);
    const Eigen::Vector2d k2q = qd + 0.5 * h * k1v, k2v = acc(q + 0.5 * h * k1q, k2q, u);
    const Eigen::Vector2d k3q = qd + 0.5 * h * k2v, k3v = acc(q + 0.5 * h * k2q, k3q, u);
    const Eigen::Vector2d k4q = qd + h * k3v, k4v = acc(q + h * k3q, k4q, u);
    q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
};

// Largest link-angle gap [rad] over 0.5 s between the ODE arm of stiffness K
// and the rigid arm, both driven by u(t) = g1(q) + a sinusoid. At 10 µs:
// ODE's semi-implicit Euler has a first-order global error (4e-5 rad here
// at the plant's 0.1 ms, 4e-6 at 10 µs), which would hide the elasticity.
double gap_to_the_rigid_arm(double K) {
  constexpr double h = 1e-5;
  ElasticArmParams p = frictionless();
  p.stiffness_nm_per_rad = {K, K};
  OdeWorld ode;
  ElasticArm arm(ode.world(), p);
  const Eigen::Vector2d q0(0.2, 1.0);
  const Eigen::Vector2d theta0 = ElasticKinematics(p).motor_angles_for_links(q0);
  const std::array<double, 2> th{theta0(0), theta0(1)}, zero{0.0, 0.0};
  arm.set_joint_state(th, zero);
  RigidArm rigid{p, arm.link_angles(), Eigen::Vector2d::Zero()};
  double gap = 0.0;
  for (int k = 0; k < 50000; ++k) {
    const double t = k * h;
    const Eigen::Vector2d u = elastic_gravity_torque(p, rigid.q) +
                              Eigen::Vector2d(40.0 * std::sin(2.0 * M_PI * 2.0 * t), -25.0 * std::sin(2.0 * M_PI * 3.0 * t));
    const std::array<double, 2> tau_m{u(0) / p.reduction, u(1) / p.reduction};
    arm.set_joint_torques(tau_m);
    arm.step(h);
    rigid.rk4(h, u);
    gap = std::max(gap, (arm.link_angles() - rigid.q).cwiseAbs().maxCoeff());
  }
  EXPECT_GT((rigid.q - q0).cwiseAbs().maxCoeff(), 0.05) << "the arm moved";
  return gap;
}

TEST(ElasticArm, VeryStiffSpringsGiveTheRigidTwoLinkArm) {
  const double stiff = gap_to_the_rigid_arm(1.0e7);
  EXPECT_LT(stiff, 1e-5) << "K = 1e7 N·m/rad";
  // The Table 1 springs are visibly elastic at this load: the comparison can fail.
  const double table1 = gap_to_the_rigid_arm(1.0e5);
  EXPECT_GT(table1, 10.0 * stiff) << "K = 1e5: " << table1 << " rad";
  RecordProperty("gap_k1e7_rad", std::to_string(stiff));
  RecordProperty("gap_k1e5_rad", std::to_string(table1));
}

// Rotors held by their brakes, a little spring damping to settle: the links
// come to rest with K z = g1(q1) (Eq. 1 at rest).
TEST(ElasticArm, StaticDeflectionUnderGravityIsKInverseG) {
  ElasticArmParams p = frictionless();
  p.spring_damping_nm_s_per_rad = {300.0, 100.0};
  OdeWorld ode;
  ElasticArm arm(ode.world(), p);
  const Eigen::Vector2d q(0.1, 0.6);  // nearly stretched out: large load
  arm.set_elastic_state(q, Eigen::Vector2d::Zero(), q, Eigen::Vector2d::Zero());  // springs relaxed
  const std::array<bool, 2> brakes{true, true};
  arm.set_joint_brakes(brakes);
  for (int k = 0; k < 20000; ++k) arm.step(kStep);  // 2 s
  EXPECT_LT(arm.link_rates().norm(), 1e-6);
  EXPECT_LT((arm.rotor_angles() - q).norm(), 1e-15) << "the brakes held the rotors";
  const Eigen::Vector2d g = reference(p).gravity(arm.link_angles());
  const Eigen::Vector2d z_expected(g(0) / 1e5, g(1) / 1e5);
  EXPECT_GT(z_expected(0), 5e-4);
  EXPECT_LT((arm.deflection() - z_expected).cwiseAbs().maxCoeff(), 1e-9)
      << arm.deflection().transpose() << " vs " << z_expected.transpose();
  EXPECT_LT((elastic_static_links(p, q) - arm.link_angles()).norm(), 1e-9);
  RecordProperty("z1_rad", std::to_string(arm.deflection()(0)));
}

// Free arm, no gravity, no friction: the deflection obeys
// z̈ = −(B⁻¹ + J⁻¹) K z (Eq. 2–3 at rest), modes ω² = eig((B⁻¹ + J⁻¹) K),
// the two-joint form of sqrt(K / J_eff), 1/J_eff = 1/J + 1/B.
TEST(ElasticArm, SpringModesHaveTheNaturalFrequenciesOfEq2) {
  const ElasticArmParams p = frictionless(0.0);
  const Eigen::Vector2d q(0.0, 1.2);
  const Eigen::Matrix2d A =
      (elastic_link_inertia(p, q).inverse() + Eigen::Matrix2d::Identity() / p.rotor_inertia_link_side()) * 1e5;
  Eigen::EigenSolver<Eigen::Matrix2d> es(A);
  const Eigen::Matrix2d V = es.eigenvectors().real();
  const Eigen::Matrix2d W = V.inverse();  // row k: the modal coordinate of mode k
  for (int mode = 0; mode < 2; ++mode) {
    const double omega = std::sqrt(es.eigenvalues()(mode).real());
    const Eigen::Vector2d w = W.row(mode).transpose();
    OdeWorld ode;
    ElasticArm arm(ode.world(), p);
    // The rotors displaced by 1e-4 along the mode, everything at rest.
    const Eigen::Vector2d z0 = 1e-4 * V.col(mode).normalized();
    arm.set_elastic_state(q, Eigen::Vector2d::Zero(), q + z0, Eigen::Vector2d::Zero());
    std::vector<double> crossings;
    double prev = w.dot(arm.deflection());
    for (int k = 1; k <= 5000; ++k) {
      arm.step(kStep);
      const double y = w.dot(arm.deflection());
      if ((prev < 0.0) != (y < 0.0)) crossings.push_back(kStep * (k - 1 + prev / (prev - y)));
      prev = y;
    }
    ASSERT_GE(crossings.size(), 20u);
    const double period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    const double measured = 2.0 * M_PI / period;
    EXPECT_NEAR(measured, omega, 2e-3 * omega) << "mode " << mode;
    RecordProperty("omega_mode" + std::to_string(mode) + "_rad_s", std::to_string(measured));
  }
}

// Largest |E(t) − E(0)| [J] over 1 s at step h, and the largest kinetic
// energy [J] (links and rotors) the motion reached.
std::pair<double, double> energy_error(double h) {
  const ElasticArmParams p = frictionless();
  OdeWorld ode;
  ElasticArm arm(ode.world(), p);
  // Springs nearly relaxed in a pose far from equilibrium: the arm swings
  // under gravity and the springs ring.
  const Eigen::Vector2d q(0.3, 0.9);
  arm.set_elastic_state(q, Eigen::Vector2d(0.5, -0.5), q + Eigen::Vector2d(1e-3, -1e-3), Eigen::Vector2d::Zero());
  const double e0 = arm.energy_j();
  double drift = 0.0, kinetic = 0.0;
  const auto n = static_cast<int>(std::lround(1.0 / h));
  for (int k = 0; k < n; ++k) {
    arm.step(h);
    drift = std::max(drift, std::abs(arm.energy_j() - e0));
    const Eigen::Vector2d w = arm.link_rates(), r = arm.rotor_rates();
    kinetic = std::max(kinetic, 0.5 * w.dot(elastic_link_inertia(p, arm.link_angles()) * w) +
                                    0.5 * p.rotor_inertia_link_side() * r.squaredNorm());
  }
  return {drift, kinetic};
}

// No torque, damping or friction: the energy (links, rotors, springs,
// gravity) stays; its error is the integrator's, first order in h and
// oscillating (semi-implicit Euler), not a drift of the model.
TEST(ElasticArm, EnergyIsConservedWithoutTorqueDampingOrFriction) {
  const auto [drift, kinetic] = energy_error(kStep);
  EXPECT_GT(kinetic, 1.0) << "the arm moved";
  EXPECT_LT(drift, 2e-3 * kinetic) << drift << " J of " << kinetic << " J";
  const auto [fine, kinetic_fine] = energy_error(kStep / 10.0);
  EXPECT_NEAR(kinetic_fine, kinetic, 0.01 * kinetic);
  EXPECT_LT(fine, 0.15 * drift) << "first order in h: " << fine << " J at 10 µs";
  RecordProperty("energy_error_j", std::to_string(drift));
  RecordProperty("kinetic_max_j", std::to_string(kinetic));
}

TEST(ElasticArm, CoulombFrictionAndTheBrakeHoldTheRotorUpToTheirTorque) {
  ElasticArmParams p = frictionless(0.0);
  p.coulomb_friction_nm = {0.01, 0.01};
  OdeWorld ode;
  ElasticArm arm(ode.world(), p);
  const std::array<double, 2> below{0.009, -0.009};
  arm.set_joint_torques(below);
  for (int k = 0; k < 1000; ++k) arm.step(kStep);
  EXPECT_EQ(arm.rotor_angles().norm(), 0.0) << "stiction holds below 0.01 N·m";
  const std::array<double, 2> above{0.05, 0.0};
  arm.set_joint_torques(above);
  for (int k = 0; k < 1000; ++k) arm.step(kStep);
  EXPECT_GT(arm.rotor_angles()(0), 1e-6);
  const std::array<bool, 2> brakes{true, false};
  arm.set_joint_brakes(brakes);
  const std::array<double, 2> strong{1.5, 0.0};  // below the 2.0 N·m brake
  arm.set_joint_torques(strong);
  for (int k = 0; k < 300; ++k) arm.step(kStep);  // the brake stops the rotor ...
  const double held = arm.rotor_angles()(0);
  for (int k = 0; k < 1000; ++k) arm.step(kStep);
  EXPECT_EQ(arm.rotor_angles()(0), held) << "... and holds it";
}

TEST(ElasticArm, InvalidParametersAreRefused) {
  OdeWorld ode;
  ElasticArmParams p;
  p.stiffness_nm_per_rad[1] = 0.0;
  EXPECT_THROW(ElasticArm(ode.world(), p), PlantError);
  p = ElasticArmParams{};
  p.lc2_m = 0.3;
  EXPECT_THROW(ElasticArm(ode.world(), p), PlantError);
}

}  // namespace
}  // namespace hil::plant
