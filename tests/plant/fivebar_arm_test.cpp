// The ODE five-bar against Uddin & Nasu's Eq. 1–8, written here again from
// Table 1 (independently of plant/fivebar_arm.cpp).
#include "plant/fivebar_arm.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "plant/ode_runtime.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

constexpr double g = 9.81;
constexpr double l1 = 0.26, l2 = 0.12, l4 = 0.38;
constexpr double m1 = 0.43, m2 = 0.60, m3 = 0.72, m4 = 1.413;
constexpr double lc1 = 0.154, lc2 = 0.038, lc3 = 0.130, lc4 = 0.074;
constexpr double I1 = 0.005, I2 = 0.002, I3 = 0.010, I4 = 0.0231, Ir = 2.0e-3;

// Link 4 with a point mass me at its tip (0.38 m from A): parallel-axis theorem.
struct Link4 {
  double m, lc, I;
};
Link4 link4(double me) {
  const double m = m4 + me, lc = (m4 * lc4 + me * l4) / m;
  return {m, lc, I4 + m4 * (lc - lc4) * (lc - lc4) + me * (l4 - lc) * (l4 - lc)};
}

Eigen::Vector2d end_point(const Eigen::Vector2d& q) {  // Eq. 1–2
  return {l1 * std::cos(q(0)) - l4 * std::cos(q(1)), l1 * std::sin(q(0)) - l4 * std::sin(q(1))};
}
Eigen::Matrix2d M_paper(const Eigen::Vector2d& q, double me) {  // Eq. 6 + rotors
  const Link4 L = link4(me);
  const double c = (m3 * l2 * lc3 - L.m * l1 * L.lc) * std::cos(q(1) - q(0));
  Eigen::Matrix2d M;
  M << I1 + m1 * lc1 * lc1 + I3 + m3 * lc3 * lc3 + L.m * l1 * l1 + Ir, c, c,
      I2 + m2 * lc2 * lc2 + L.I + L.m * L.lc * L.lc + m3 * l2 * l2 + Ir;
  return M;
}
Eigen::Vector2d H_paper(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, double me) {  // Eq. 7
  const Link4 L = link4(me);
  const double s = std::sin(q(1) - q(0));
  return {(L.m * l1 * L.lc - m3 * l2 * lc3) * s * qd(1) * qd(1), (m3 * l2 * lc3 - L.m * l1 * L.lc) * s * qd(0) * qd(0)};
}
Eigen::Vector2d G_paper(const Eigen::Vector2d& q, double me) {  // Eq. 8
  const Link4 L = link4(me);
  return {(m1 * lc1 + m3 * lc3 + L.m * l1) * g * std::cos(q(0)), (m2 * lc2 + m3 * l2 - L.m * L.lc) * g * std::cos(q(1))};
}
Eigen::Matrix2d J_paper(const Eigen::Vector2d& q) {  // Eq. 5
  Eigen::Matrix2d J;
  J << -l1 * std::sin(q(0)), l4 * std::sin(q(1)), l1 * std::cos(q(0)), -l4 * std::cos(q(1));
  return J;
}
// Potential energy [J]: the CoM heights of the four links, from the geometry.
double potential(const Eigen::Vector2d& q, double me) {
  const double s1 = std::sin(q(0)), s2 = std::sin(q(1));
  const Link4 L = link4(me);
  return g * (m1 * lc1 * s1 + m2 * lc2 * s2 + m3 * (l2 * s2 + lc3 * s1) + L.m * (l1 * s1 - L.lc * s2));
}

Eigen::Vector2d vec(std::span<const double> s) { return Eigen::Vector2d(s[0], s[1]); }
Eigen::Vector2d xy(const Eigen::Vector3d& p) { return p.head<2>(); }

FivebarArmParams frictionless(double lift_force_n = 0.0) {
  FivebarArmParams p;
  p.coulomb_friction_nm = {0.0, 0.0};
  p.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  p.balancer.lift_force_n = lift_force_n;
  return p;
}

TEST(FivebarKinematics, ForwardIsEq1to2AndJacobianIsItsDerivative) {
  const FivebarKinematics kin(FivebarArmParams{});
  for (double q1 = -0.5; q1 < 3.5; q1 += 0.37)
    for (double q2 = 0.1; q2 < 6.2; q2 += 0.41) {
      const std::array<double, 2> q{q1, q2};
      EXPECT_LT((xy(kin.tool_position_W(q)) - end_point({q1, q2})).norm(), 1e-15);
      const double h = 1e-6;
      Eigen::Matrix2d J_fd;
      J_fd.col(0) = (end_point({q1 + h, q2}) - end_point({q1 - h, q2})) / (2 * h);
      J_fd.col(1) = (end_point({q1, q2 + h}) - end_point({q1, q2 - h})) / (2 * h);
      EXPECT_LT((kin.tool_jacobian_W(q).topRows<2>() - J_fd).cwiseAbs().maxCoeff(), 1e-9);
      // Eq. 9 up to its sign: det J = l1 l4 sin(q1 − q2) (docs/fivebar.md)
      EXPECT_NEAR(J_paper({q1, q2}).determinant(), -l1 * l4 * std::sin(q2 - q1), 1e-12);
    }
}

TEST(FivebarKinematics, InverseReturnsToTheBranchOfNearQ) {
  const FivebarKinematics kin(FivebarArmParams{});
  for (double q1 = 0.2; q1 < 3.0; q1 += 0.3)
    for (double d = 0.3; d < 2.9; d += 0.3)
      for (double sign : {1.0, -1.0}) {
        const std::array<double, 2> q{q1, q1 + sign * d};  // sin(q2 − q1) has the sign of `sign`
        const std::array<double, 2> near{q[0] + 0.2, q[1] + 0.15};
        const auto back = kin.joints_for_tool(kin.tool_position_W(q), near);
        EXPECT_NEAR(back[0], q[0], 1e-9);
        EXPECT_NEAR(back[1], q[1], 1e-9);
      }
}

TEST(FivebarKinematics, OutOfReachThrowsPlantConfigError) {
  const FivebarKinematics kin(FivebarArmParams{});
  EXPECT_THROW(kin.joints_for_tool({0.7, 0.0, 0.0}, {}), PlantConfigError);   // > l1 + l4
  EXPECT_THROW(kin.joints_for_tool({0.05, 0.05, 0.0}, {}), PlantConfigError);  // < l4 − l1
  EXPECT_NO_THROW(kin.joints_for_tool({0.28, 0.22, 0.0}, {}));
}

TEST(FivebarArm, EndPointIsEq1to2OverTheWorkspace) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), FivebarArmParams{});
  for (double q1 = 0.0; q1 <= M_PI; q1 += M_PI / 12)
    for (double d = 0.2; d < 2 * M_PI - 0.1; d += 0.4) {
      const std::array<double, 2> q{q1, q1 + d}, qd{0.4, -0.7};
      arm.set_joint_state(q, qd);
      EXPECT_LT((xy(arm.tool_state().p_WT_W) - end_point({q[0], q[1]})).norm(), 1e-12);
      EXPECT_LT((xy(arm.tool_state().v_WT_W) - J_paper({q[0], q[1]}) * vec(qd)).norm(), 1e-12);
      EXPECT_LT(arm.closure_error_m(), 1e-12);
    }
}

// Drives the arm with torques for 2 s and checks, every step, the end point
// against Eq. 1–2 of the measured q and the chain's closure.
TEST(FivebarArm, EndPointStaysOnEq1to2AndTheChainClosedUnderTorques) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), FivebarArmParams{});
  const std::array<double, 2> q0{1.9, 3.4}, qd0{0.0, 0.0};
  arm.set_joint_state(q0, qd0);
  const double h = 1e-4;
  double worst_end = 0.0, worst_closure = 0.0, travel = 0.0;
  Eigen::Vector2d start = xy(arm.tool_state().p_WT_W);
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    const Eigen::Vector2d G = G_paper(vec(arm.joint_positions()), 0.35);
    const std::array<double, 2> tau{G(0) - 0.26 * 12.0 * std::cos(arm.joint_positions()[0]) + 0.4 * std::sin(3 * t),
                                    G(1) + 0.38 * 12.0 * std::cos(arm.joint_positions()[1]) + 0.3 * std::cos(2 * t)};
    arm.set_joint_torques(tau);
    arm.step(h);
    worst_end = std::max(worst_end, (xy(arm.tool_state().p_WT_W) - end_point(vec(arm.joint_positions()))).norm());
    worst_closure = std::max(worst_closure, arm.closure_error_m());
    travel = std::max(travel, (xy(arm.tool_state().p_WT_W) - start).norm());
  }
  EXPECT_GT(travel, 0.02);  // the arm did move
  // The trolley followed E along the rail (within its lag of a few cm).
  EXPECT_GT(std::abs(arm.balancer().trolley_x_m() - start.x()), 0.01);
  EXPECT_LT(std::abs(arm.balancer().trolley_x_m() - arm.tool_state().p_WT_W.x()), 0.05);
  EXPECT_LT(worst_end, 1e-6) << "max |E_ode − Eq. 1–2(q)| [m]";
  EXPECT_LT(worst_closure, 1e-6) << "max hinge anchor gap [m]";
}

// Runs the arm under τ(t) (balancer off) and compares the finite-difference
// q̈ of each step with M⁻¹ (τ − b q̇ − H − G) of Eq. 6–8.
void check_dynamics(double end_mass_kg, const std::array<double, 2>& viscous, double h = 1e-4) {
  OdeWorld ode;
  FivebarArmParams params = frictionless();
  params.end_mass_kg = end_mass_kg;
  params.viscous_friction_nm_s_per_rad = viscous;
  FivebarArm arm(ode.world(), params);
  const std::array<double, 2> q0{1.6, 3.3}, qd0{1.5, 1.0};
  arm.set_joint_state(q0, qd0);
  double max_err = 0.0, max_acc = 0.0, max_speed = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(1.0 / h)); ++k) {  // 1 s
    const double t = k * h;
    const Eigen::Vector2d q = vec(arm.joint_positions()), qd = vec(arm.joint_velocities());
    // About the gravity load, so that the arm swings but stays away from sin(q2 − q1) = 0.
    const Eigen::Vector2d tau =
        G_paper(q, end_mass_kg) + Eigen::Vector2d(1.5 * std::sin(2 * M_PI * 0.9 * t), 1.0 * std::cos(2 * M_PI * 1.3 * t));
    const Eigen::Vector2d b(viscous[0], viscous[1]);
    const Eigen::Vector2d qdd_model =
        M_paper(q, end_mass_kg).inverse() * (tau - b.cwiseProduct(qd) - H_paper(q, qd, end_mass_kg) - G_paper(q, end_mass_kg));
    const std::array<double, 2> tau_a{tau(0), tau(1)};
    arm.set_joint_torques(tau_a);
    arm.step(h);
    const Eigen::Vector2d qdd_ode = (vec(arm.joint_velocities()) - qd) / h;
    if (k >= 10) max_err = std::max(max_err, (qdd_ode - qdd_model).cwiseAbs().maxCoeff());
    max_acc = std::max(max_acc, qdd_model.cwiseAbs().maxCoeff());
    max_speed = std::max(max_speed, qd.cwiseAbs().maxCoeff());
    ASSERT_GT(std::abs(std::sin(q(1) - q(0))), 0.2) << "the run came near the singularity at t = " << t;
  }
  EXPECT_GT(max_acc, 5.0);   // the trajectory is not trivial
  EXPECT_GT(max_speed, 1.0);  // and the Coriolis/centripetal terms matter
  // Tolerance: 0.3 % of the largest acceleration of the run (measured:
  // 0.08–0.11 %, the same at h = 1e-5: what is left is ODE's drift
  // correction of the closed loop, ERP·e/h² with the anchor gap e ∝ h²,
  // about 0.016 rad/s², i.e. under 2 mN·m of torque).
  EXPECT_LT(max_err, 3e-3 * max_acc) << "max |q̈_ode − q̈_model| = " << max_err << " rad/s², max |q̈| = " << max_acc;
}

TEST(FivebarArm, AccelerationsMatchEq6to8WithTheExperimentsGrinder) { check_dynamics(0.35, {0.0, 0.0}); }
TEST(FivebarArm, AccelerationsMatchEq6to8WithTheChamferingGrinder) { check_dynamics(0.13, {0.0, 0.0}); }
TEST(FivebarArm, AccelerationsMatchEq6to8WithViscousFriction) { check_dynamics(0.35, {0.05, 0.03}); }
TEST(FivebarArm, AccelerationsMatchEq6to8FineStep) { check_dynamics(0.35, {0.0, 0.0}, 1e-5); }

TEST(FivebarArm, ModelFunctionsAreEq6to8) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), FivebarArmParams{});
  const Eigen::Vector2d q(1.1, 3.7), qd(0.8, -1.3);
  const std::array<double, 2> qa{q(0), q(1)}, qda{qd(0), qd(1)};
  arm.set_joint_state(qa, qda);
  EXPECT_LT((arm.mass_matrix() - M_paper(q, 0.35)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((arm.coriolis_torque(q, qd) - H_paper(q, qd, 0.35)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((arm.gravity_torque(q) - G_paper(q, 0.35)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(FivebarArm, GravityTorqueOfEq8HoldsTheArmStill) {
  for (const auto& q : {std::array<double, 2>{1.9, 3.4}, std::array<double, 2>{0.6, 2.9}, std::array<double, 2>{2.5, 4.9}}) {
    OdeWorld ode;
    FivebarArm arm(ode.world(), frictionless());
    const std::array<double, 2> qd{0.0, 0.0};
    arm.set_joint_state(q, qd);
    const Eigen::Vector2d G = G_paper({q[0], q[1]}, 0.35);
    const std::array<double, 2> tau{G(0), G(1)};
    arm.set_joint_torques(tau);
    for (int k = 0; k < 2000; ++k) arm.step(1e-4);  // 0.2 s
    // Unheld, the arm would fall by ½ q̈ t² with q̈ = M⁻¹ G: tens of mrad in 0.2 s.
    const Eigen::Vector2d fall = 0.5 * 0.04 * M_paper({q[0], q[1]}, 0.35).inverse() * G;
    EXPECT_GT(fall.cwiseAbs().maxCoeff(), 1e-2);
    EXPECT_LT((vec(arm.joint_positions()) - Eigen::Vector2d(q[0], q[1])).cwiseAbs().maxCoeff(), 1e-6);
  }
}

// Coulomb friction c at the motors: an unbalanced torque below c is held,
// one above it moves the joint.
TEST(FivebarArm, CoulombFrictionHoldsBelowItsLevelAndSlipsAboveIt) {
  const std::array<double, 2> q{1.9, 3.4}, qd{0.0, 0.0};
  const FivebarArmParams defaults;
  for (double factor : {0.5, 2.0}) {
    OdeWorld ode;
    FivebarArmParams params = frictionless();
    params.coulomb_friction_nm = defaults.coulomb_friction_nm;
    FivebarArm arm(ode.world(), params);
    arm.set_joint_state(q, qd);
    const Eigen::Vector2d G = G_paper({q[0], q[1]}, 0.35);
    const std::array<double, 2> tau{G(0) + factor * params.coulomb_friction_nm[0],
                                    G(1) - factor * params.coulomb_friction_nm[1]};
    arm.set_joint_torques(tau);
    for (int k = 0; k < 2000; ++k) arm.step(1e-4);  // 0.2 s
    const Eigen::Vector2d dq = vec(arm.joint_positions()) - Eigen::Vector2d(q[0], q[1]);
    if (factor < 1.0) {
      EXPECT_LT(dq.cwiseAbs().maxCoeff(), 1e-6);
    } else {
      EXPECT_GT(dq(0), 1e-3);  // rad: slipped in the direction of the excess torque
      EXPECT_LT(dq(1), -1e-3);
    }
  }
}

TEST(FivebarArm, FreeSwingKeepsTheChainClosedAndConservesEnergy) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), frictionless());
  const std::array<double, 2> q0{2.0, 3.3}, qd0{0.0, 0.0};  // released at rest: it swings under gravity
  arm.set_joint_state(q0, qd0);
  const auto energy = [&] {
    const Eigen::Vector2d q = vec(arm.joint_positions()), qd = vec(arm.joint_velocities());
    return 0.5 * qd.dot(M_paper(q, 0.35) * qd) + potential(q, 0.35);
  };
  const double E0 = energy();
  double worst_closure = 0.0, worst_drift = 0.0, max_kinetic = 0.0;
  for (int k = 0; k < 20000; ++k) {  // 2 s at 0.1 ms
    arm.step(1e-4);
    worst_closure = std::max(worst_closure, arm.closure_error_m());
    worst_drift = std::max(worst_drift, std::abs(energy() - E0));
    max_kinetic = std::max(max_kinetic, E0 - potential(vec(arm.joint_positions()), 0.35));
    if (std::abs(std::sin(arm.joint_positions()[1] - arm.joint_positions()[0])) < 0.05) break;  // (not expected)
  }
  EXPECT_GT(max_kinetic, 0.1);  // J: it swung
  EXPECT_LT(worst_closure, 1e-6);
  EXPECT_LT(worst_drift, 1e-3 * max_kinetic) << "energy drift [J]";
}

TEST(FivebarArm, BalancerLiftsTheEndPointByJMinvJtFb) {
  const std::array<double, 2> q{1.9, 3.4}, qd{0.0, 0.0};
  const double h = 1e-5;
  Eigen::Vector2d a[2];
  for (int on = 0; on < 2; ++on) {
    OdeWorld ode;
    FivebarArm arm(ode.world(), frictionless(on ? 12.0 : 0.0));
    arm.set_joint_state(q, qd);
    arm.step(h);
    a[on] = xy(arm.tool_state().v_WT_W) / h;
    if (on) {
      const Eigen::Vector3d F = arm.balancer_force_W();
      EXPECT_NEAR(F.x(), 0.0, 1e-12);  // the trolley starts above the end point
      EXPECT_NEAR(F.y(), 12.0 + 3.0 * (0.75 - end_point({q[0], q[1]}).y() - 0.50), 1e-9);  // stroke law
    }
  }
  const Eigen::Matrix2d J = J_paper({q[0], q[1]});
  const Eigen::Vector2d F(0.0, 12.0 + 3.0 * (0.75 - end_point({q[0], q[1]}).y() - 0.50));
  const Eigen::Vector2d expected = J * M_paper({q[0], q[1]}, 0.35).inverse() * J.transpose() * F;
  EXPECT_GT(expected.y(), 1.0);  // m/s²: up
  EXPECT_LT((a[1] - a[0] - expected).norm(), 1e-2 * expected.norm());
}

TEST(FivebarArm, HangsStillWhenMotorsCarryWhatTheBalancerDoesNot) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), frictionless(12.0));
  const std::array<double, 2> q{1.9, 3.4}, qd{0.0, 0.0};
  arm.set_joint_state(q, qd);
  const Eigen::Vector2d start = xy(arm.tool_state().p_WT_W);
  for (int k = 0; k < 10000; ++k) {  // 1 s, Eq. 12 with the motors making up the rest
    const Eigen::Vector2d qn = vec(arm.joint_positions());
    const Eigen::Vector2d tau = G_paper(qn, 0.35) - J_paper(qn).transpose() * xy(arm.balancer_force_W());
    const std::array<double, 2> t{tau(0), tau(1)};
    arm.set_joint_torques(t);
    arm.step(1e-4);
  }
  EXPECT_LT((xy(arm.tool_state().p_WT_W) - start).norm(), 1e-6);  // m (measured 6e-11)
}

TEST(FivebarArm, EffectiveMassIsTheResponseToAnEndImpulse) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), frictionless());
  dWorldSetGravity(ode.world(), 0.0, 0.0, 0.0);  // the impulse alone
  const std::array<double, 2> q{1.9, 3.4}, qd{0.0, 0.0};
  arm.set_joint_state(q, qd);
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(0.0, -1.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0)}) {
    arm.set_joint_state(q, qd);
    const double m = arm.tool_effective_mass_kg(n);
    const double F = 10.0, h = 1e-6;
    arm.add_tool_force(F * n, arm.tool_state().p_WT_W);
    arm.step(h);
    EXPECT_NEAR(arm.tool_state().v_WT_W.dot(n), F * h / m, 1e-3 * F * h / m);
  }
}

TEST(FivebarArm, JointAnglesAreContinuousPastPi) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), frictionless());
  dWorldSetGravity(ode.world(), 0.0, 0.0, 0.0);
  const std::array<double, 2> q{3.0, 4.5}, qd{2.0, 2.0};
  arm.set_joint_state(q, qd);
  for (int k = 0; k < 2000; ++k) arm.step(1e-4);  // 0.2 s at about 2 rad/s
  EXPECT_GT(arm.joint_positions()[0], M_PI);
  EXPECT_GT(arm.joint_positions()[1], 4.5);
  EXPECT_LT((xy(arm.tool_state().p_WT_W) - end_point(vec(arm.joint_positions()))).norm(), 1e-6);
}

TEST(FivebarArm, SetsTheWorldsGravityDownAlongY) {
  OdeWorld ode;
  FivebarArm arm(ode.world(), FivebarArmParams{});
  dVector3 gravity;
  dWorldGetGravity(ode.world(), gravity);
  EXPECT_EQ(gravity[0], 0.0);
  EXPECT_NEAR(gravity[1], -9.81, 1e-12);
  EXPECT_EQ(gravity[2], 0.0);
}

TEST(FivebarArmParams, RejectsANonParallelogramAndNegativeValues) {
  FivebarArmParams p;
  p.l3_m = 0.25;
  EXPECT_THROW(p.validate(), PlantError);
  p = FivebarArmParams{};
  p.end_mass_kg = -0.1;
  EXPECT_THROW(p.validate(), PlantError);
  p = FivebarArmParams{};
  p.balancer.lift_force_n = -1.0;
  EXPECT_THROW(p.validate(), PlantError);
  EXPECT_NO_THROW(FivebarArmParams{}.validate());
}

}  // namespace
}  // namespace hil::plant

namespace hil::plant {
namespace {

// The drives' holding brakes (engaged outside Operation enabled): with them
// on, the unbalanced arm (no balancer) stays where it is under gravity; with
// them off it falls.
TEST(FivebarArm, EngagedBrakesHoldTheArmAgainstGravity) {
  FivebarArmParams p;
  p.balancer.lift_force_n = 0.0;
  const std::array<double, 2> q0{1.96, 3.09}, qd0{0.0, 0.0};
  auto drift_after_half_a_second = [&](bool braked) {
    OdeWorld ode;
    FivebarArm arm(ode.world(), p);
    arm.set_joint_state(q0, qd0);
    const bool engaged[2] = {braked, braked};
    arm.set_joint_brakes(engaged);
    const Eigen::Vector3d start = arm.tool_state().p_WT_W;
    for (int i = 0; i < 5000; ++i) arm.step(1e-4);
    return (arm.tool_state().p_WT_W - start).norm();
  };
  EXPECT_LT(drift_after_half_a_second(true), 1e-4);   // held (the brake's 10 N·m exceeds G(q))
  EXPECT_GT(drift_after_half_a_second(false), 1e-2);  // falls freely
}

}  // namespace
}  // namespace hil::plant
