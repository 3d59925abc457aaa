// [robot] of robot.model = "elastic2link" through the catalog's reader, and
// the arm's kinematics in motor angles (plant/elastic_arm.hpp).
#include "plant/elastic_robot_config.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "control/elastic_arm_model.hpp"
#include "plant/elastic_arm.hpp"
#include "plant/ode_runtime.hpp"
#include "plant/plant_config.hpp"
#include "plant/robot_catalog.hpp"

namespace hil::plant {
namespace {

RobotConfig read(const std::string& text) { return read_robot_config(toml::parse(text), "s.toml"); }

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const PlantConfigError& e) {
    return e.what();
  }
  return "";
}

// The tool tip for link angles q1, written again.
Eigen::Vector2d tip(const Eigen::Vector2d& q1) {
  return {0.25 * std::cos(q1(0)) + 0.25 * std::cos(q1(0) + q1(1)),
          0.25 * std::sin(q1(0)) + 0.25 * std::sin(q1(0) + q1(1))};
}

TEST(ElasticRobotConfig, DefaultsAreTable1AndTheToolAtThePathStart) {
  const RobotConfig c = read("[robot]\nmodel = \"elastic2link\"\n");
  EXPECT_EQ(c.model, "elastic2link");
  EXPECT_DOUBLE_EQ(c.elastic.reduction, 100.0);
  EXPECT_DOUBLE_EQ(c.elastic.stiffness_nm_per_rad[0], 1.0e5);
  EXPECT_DOUBLE_EQ(c.elastic.rotor_inertia_kgm2, 0.00045);
  EXPECT_DOUBLE_EQ(c.elastic.m2_kg, 19.5);
  EXPECT_DOUBLE_EQ(c.elastic.gravity_m_s2, 9.81);
  ASSERT_EQ(c.q0_rad.size(), 2u);
  // q0_rad are motor angles: the links sag by K⁻¹ g1 from θ/N.
  const Eigen::Vector2d q1 = elastic_static_links(c.elastic, Eigen::Vector2d(c.q0_rad[0], c.q0_rad[1]) / 100.0);
  EXPECT_LT((tip(q1) - Eigen::Vector2d(0.25, 0.20)).norm(), 1e-12);
  EXPECT_GT(q1(1), 0.0) << "elbow positive";
  const Eigen::Vector2d g = elastic_gravity_torque(c.elastic, q1);
  EXPECT_NEAR(c.q0_rad[0], 100.0 * (q1(0) + g(0) / 1e5), 1e-10);
  EXPECT_NEAR(c.q0_rad[1], 100.0 * (q1(1) + g(1) / 1e5), 1e-10);
  EXPECT_EQ(c.qd0_rad_s, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(default_robot_config("elastic2link").q0_rad, c.q0_rad);
}

TEST(ElasticRobotConfig, ReadsTheKeys) {
  const RobotConfig c = read(
      "[robot]\nmodel = \"elastic2link\"\nstiffness_nm_per_rad = [1.03e5, 0.97e5]\n"
      "spring_damping_nm_s_per_rad = [5.0, 2.0]\ngravity_m_s2 = 0.0\nviscous_friction_nm_s_per_rad = [0, 1e-3]\n"
      "coulomb_friction_nm = [0.02, 0.0]\nbrake_torque_nm = 3.0\nstart_tool_m = [0.35, -0.1]\nelbow = \"negative\"\n"
      "qd0_link_rad_s = [0.1, -0.2]\n");
  EXPECT_DOUBLE_EQ(c.elastic.stiffness_nm_per_rad[1], 0.97e5);
  EXPECT_DOUBLE_EQ(c.elastic.spring_damping_nm_s_per_rad[0], 5.0);
  EXPECT_DOUBLE_EQ(c.elastic.gravity_m_s2, 0.0);
  EXPECT_DOUBLE_EQ(c.elastic.viscous_friction_nm_s_per_rad[1], 1e-3);
  EXPECT_DOUBLE_EQ(c.elastic.coulomb_friction_nm[0], 0.02);
  EXPECT_DOUBLE_EQ(c.elastic.brake_torque_nm, 3.0);
  // No gravity: no sag, θ = N q1.
  const Eigen::Vector2d q1(c.q0_rad[0] / 100.0, c.q0_rad[1] / 100.0);
  EXPECT_LT((tip(q1) - Eigen::Vector2d(0.35, -0.1)).norm(), 1e-12);
  EXPECT_LT(q1(1), 0.0);
  EXPECT_NEAR(c.qd0_rad_s[0], 10.0, 1e-12);  // N q̇1
  EXPECT_NEAR(c.qd0_rad_s[1], -20.0, 1e-12);
  const RobotConfig d = read("[robot]\nmodel = \"elastic2link\"\nq0_link_rad = [0.5, 1.0]\ngravity_m_s2 = 0\n");
  EXPECT_NEAR(d.q0_rad[0], 50.0, 1e-12);
  EXPECT_NEAR(d.q0_rad[1], 100.0, 1e-12);
}

TEST(ElasticRobotConfig, ErrorsNameTheKey) {
  const std::string m = "[robot]\nmodel = \"elastic2link\"\n";
  EXPECT_NE(error_of(m + "stiffness_nm_per_rad = [1e5, 0.0]\n").find("robot.stiffness_nm_per_rad: must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(error_of(m + "stiffness_nm_per_rad = [1e5]\n").find("robot.stiffness_nm_per_rad"), std::string::npos);
  EXPECT_NE(error_of(m + "spring_damping_nm_s_per_rad = [-1.0, 0.0]\n").find("robot.spring_damping_nm_s_per_rad"),
            std::string::npos);
  EXPECT_NE(error_of(m + "gravity_m_s2 = -9.81\n").find("robot.gravity_m_s2"), std::string::npos);
  EXPECT_NE(error_of(m + "gravity_m_s2 = 981\n").find("robot.gravity_m_s2"), std::string::npos);
  EXPECT_NE(error_of(m + "coulomb_friction_nm = [0.0, -0.1]\n").find("robot.coulomb_friction_nm"), std::string::npos);
  EXPECT_NE(error_of(m + "brake_torque_nm = -1\n").find("robot.brake_torque_nm"), std::string::npos);
  EXPECT_NE(error_of(m + "start_tool_m = [0.6, 0.0]\n").find("robot.start_tool_m"), std::string::npos);
  EXPECT_NE(error_of(m + "start_tool_m = [0.6, 0.0]\n").find("outside the reach"), std::string::npos);
  EXPECT_NE(error_of(m + "q0_link_rad = [1, 1]\nstart_tool_m = [0.3, 0.0]\n").find("not both"), std::string::npos);
  EXPECT_NE(error_of(m + "elbow = \"up\"\n").find("robot.elbow"), std::string::npos);
  // Table 1 is not a key; the motor-angle start is not either (q0_link_rad is).
  EXPECT_NE(error_of(m + "link1_length_m = 0.3\n").find("robot.link1_length_m"), std::string::npos);
  EXPECT_NE(error_of(m + "q0_rad = [0.5, 1.0]\n").find("robot.q0_rad"), std::string::npos);
  EXPECT_NE(error_of("[robot]\nmodel = \"elastic3link\"\n").find("elastic2link"), std::string::npos)
      << "the known models are listed";
}

TEST(ElasticRobotConfig, CatalogBuildsTheArmAtTheStartPoseAtRest) {
  const RobotConfig c = default_robot_config("elastic2link");
  OdeWorld ode;
  const auto robot = make_robot(ode.world(), c);
  const auto kin = make_kinematics(c);
  robot->set_joint_state(c.q0_rad, c.qd0_rad_s);
  EXPECT_EQ(robot->joint_count(), 2u);
  EXPECT_EQ(kin->joint_count(), 2u);
  EXPECT_LT((robot->tool_state().p_WT_W - kin->tool_position_W(c.q0_rad)).norm(), 1e-12);
  EXPECT_LT((robot->tool_state().p_WT_W - Eigen::Vector3d(0.25, 0.20, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(robot->joint_positions()[0], c.q0_rad[0], 1e-12);
  // Held by the motors at the springs' static torque, it stays.
  auto& arm = dynamic_cast<ElasticArm&>(*robot);
  const Eigen::Vector2d u = elastic_gravity_torque(c.elastic, arm.link_angles());  // = K z at rest
  EXPECT_LT((arm.deflection() * 1e5 - u).norm(), 1e-9);
  const std::array<double, 2> tau{u(0) / 100.0, u(1) / 100.0};
  robot->set_joint_torques(tau);
  for (int k = 0; k < 5000; ++k) robot->step(1e-4);
  EXPECT_LT((robot->tool_state().p_WT_W - Eigen::Vector3d(0.25, 0.20, 0.0)).norm(), 1e-9);
}

TEST(ElasticKinematics, MotorAnglesRoundTripAndTheJacobianIsTheStaticsMap) {
  const ElasticArmParams p;
  const ElasticKinematics kin(p);
  const Eigen::Vector3d target(0.32, 0.05, 0.0);
  const std::vector<double> near{0.0, 150.0};  // elbow positive, motor angles
  const auto theta = kin.joints_for_tool(target, near);
  EXPECT_LT((kin.tool_position_W(theta) - target).norm(), 1e-12);
  EXPECT_GT(theta[1], 0.0);
  const std::vector<double> near_negative{0.0, -150.0};
  const auto other = kin.joints_for_tool(target, near_negative);
  EXPECT_LT((kin.tool_position_W(other) - target).norm(), 1e-12);
  EXPECT_LT(other[1], 0.0);
  // The link angles stay within π of near's: a motor far round keeps its turns.
  const std::vector<double> turned{100.0 * 2.0 * M_PI + theta[0], theta[1]};
  const auto kept = kin.joints_for_tool(target, turned);
  EXPECT_NEAR((kept[0] - theta[0]) / 100.0, 2.0 * M_PI, 1e-9);
  // Jacobian: J_A(q1)/N; the numeric ∂p/∂θ differs by the sag term only.
  const Eigen::MatrixXd J = kin.tool_jacobian_W(theta);
  ASSERT_EQ(J.rows(), 3);
  ASSERT_EQ(J.cols(), 2);
  const Eigen::Vector2d q1 = elastic_static_links(p, Eigen::Vector2d(theta[0], theta[1]) / 100.0);
  const control::ElasticArmModel model;
  EXPECT_LT((J.topRows<2>() - model.kinematics().jacobian(q1) / 100.0).norm(), 1e-15);
  for (int j = 0; j < 2; ++j) {
    std::vector<double> a = theta, b = theta;
    a[j] += 1e-4;
    b[j] -= 1e-4;
    const Eigen::Vector3d d = (kin.tool_position_W(a) - kin.tool_position_W(b)) / 2e-4;
    EXPECT_LT((d - J.col(j)).norm(), 5e-3 * J.col(j).norm()) << "column " << j;
  }
}

}  // namespace
}  // namespace hil::plant
