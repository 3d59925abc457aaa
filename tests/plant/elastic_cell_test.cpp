// robot.model = "elastic2link" builds a Cell (like fivebar_cell_test): the
// drives report the motor encoders, the arm holds still under a gravity-
// compensating torque computed here from the controller's model, and the
// weld bead is the cell's stock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/elastic_arm_model.hpp"
#include "plant/cell.hpp"
#include "plant/elastic_arm.hpp"
#include "plant/plant_config.hpp"

namespace hil::plant {
namespace {

const char* kElasticToml = R"(
[robot]
model = "elastic2link"
coulomb_friction_nm = [0.0, 0.0]

[devices]
torque_time_constant_s = 0.0
sensor_noise_n = 0.0
sensor_noise_nm = 0.0
)";

// τ_m = g1(q1) / N: the motor torques that hold the links at q1 (Eq. 1 at rest, u = K z = g1).
std::array<double, 2> holding_torque(const Cell& cell) {
  const auto q1 = cell.robot().load_positions();
  const control::ElasticArmModel model;
  const Eigen::Vector2d g = model.gravity(Eigen::Vector2d(q1[0], q1[1]));
  return {g(0) / 100.0, g(1) / 100.0};
}

TEST(ElasticCell, TheCellHasTwoGearedDrivesOnTheMotorEncoders) {
  const PlantConfig c = parse_plant_config(kElasticToml, "elastic.toml");
  EXPECT_EQ(c.robot.model, "elastic2link");
  Cell cell(c);
  ASSERT_EQ(cell.joint_count(), 2u);
  EXPECT_DOUBLE_EQ(c.devices.list.drives[0].gear_ratio, 100.0);
  const auto& arm = dynamic_cast<const ElasticArm&>(cell.robot());
  for (std::size_t j = 0; j < 2; ++j) {
    const double theta = arm.joint_positions()[j];
    EXPECT_NEAR(theta, 100.0 * arm.rotor_angles()(static_cast<int>(j)), 1e-12);
    EXPECT_NEAR(cell.drive_sample(j).position_rad, theta, 2.0 * M_PI / 131072.0) << "2^17 counts per motor rev";
    EXPECT_NE(cell.robot().load_positions()[j], theta) << "the load side is the link angle";
  }
  const Eigen::Vector3d p = cell.robot().tool_state().p_WT_W;
  EXPECT_NEAR(p.x(), 0.25, 1e-12);
  EXPECT_NEAR(p.y(), 0.20, 1e-12);
  EXPECT_LT(cell.penetration_m(), -0.1) << "far from the default workpiece";
}

TEST(ElasticCell, HoldsStillUnderAGravityCompensatingTorque) {
  Cell cell(parse_plant_config(kElasticToml, "elastic.toml"));
  const Eigen::Vector3d p0 = cell.robot().tool_state().p_WT_W;
  const auto tau = holding_torque(cell);
  EXPECT_GT(tau[0], 0.3) << "a real load: " << tau[0] << " N·m at motor 1";
  EXPECT_LT(tau[0], 3.9) << "within the drive's limit";
  cell.set_torque_commands(tau);
  double worst = 0.0;
  for (int k = 0; k < 250; ++k) {  // 1 s of 4 ms periods
    ASSERT_EQ(cell.advance_period(), AdvanceStatus::kOk);
    worst = std::max(worst, (cell.robot().tool_state().p_WT_W - p0).norm());
  }
  EXPECT_LT(worst, 1e-8) << "m";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", worst);
  RecordProperty("hold_drift_m", buf);
  // Without it the arm falls: the rotors are pulled round by the springs.
  Cell free(parse_plant_config(kElasticToml, "elastic.toml"));
  for (int k = 0; k < 50; ++k) free.advance_period();  // 0.2 s
  EXPECT_LT(free.robot().tool_state().p_WT_W.y(), p0.y() - 0.01);
}

TEST(ElasticCell, ABrakedArmSagsOntoItsSpringsOnly) {
  Cell cell(parse_plant_config(kElasticToml, "elastic.toml"));
  const std::array<bool, 2> brakes{true, true};
  cell.set_joint_brakes(brakes);
  const Eigen::Vector3d p0 = cell.robot().tool_state().p_WT_W;
  for (int k = 0; k < 250; ++k) cell.advance_period();
  EXPECT_LT((cell.robot().tool_state().p_WT_W - p0).norm(), 1e-8) << "it starts in the springs' equilibrium";
}

TEST(ElasticCell, TheWeldBeadIsTheCellsStock) {
  const PlantConfig c =
      parse_plant_config(std::string(kElasticToml) + "\n[process]\nmodel = \"cutting\"\nbead = \"barasuol\"\n", "e.toml");
  Cell cell(c);
  EXPECT_EQ(cell.profile().size(), 500u);
  EXPECT_DOUBLE_EQ(cell.profile().s0_m(), 0.15);
  EXPECT_NEAR(cell.profile().height_at(0.25), 0.010, 1e-4);
}

}  // namespace
}  // namespace hil::plant
