// robot.model = "elastic2link" builds a Cell (like fivebar_cell_test): the
// drives report the motor encoders, the arm holds still under a gravity-
// compensating torque computed here from the controller's model, and the
// weld bead is the cell's stock.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/elastic_arm_model.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "plant/cell.hpp"
#include "plant/elastic_arm.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"
#include "plant/warm_up.hpp"
#include "scripted_master.hpp"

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

TEST(ElasticCell, ABrakedArmStaysInItsSpringsEquilibrium) {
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

// The warm-up's kinematics in motor angles: the tool is put 20 µm into a
// plane below it and pressed on (Jᵀ f with J = J_A / N, motor torques).
TEST(ElasticCell, TheWarmUpTouchesAPlaneBelowTheTool) {
  PlantConfig c = parse_plant_config(std::string(kElasticToml) +
                                         "\n[workpiece]\nsurface_point_m = [0.30, 0.0]\nnormal = [0.0, 1.0]\n",
                                     "e.toml");
  const WarmUpReport r = warm_up(c, 3);
  EXPECT_TRUE(r.contact);
  EXPECT_GT(r.max_contact_force_n, 1.0);
}

// The cell behind its two drives and the ATI board on a loopback bus.
struct Rig {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create();
  std::unique_ptr<can::LoopbackBus> plant_bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> master_bus = net->endpoint();
  std::unique_ptr<PlantHost> host;
  std::uint64_t t_us = 0;
  std::unique_ptr<testing::ScriptedMaster> master;

  explicit Rig(const PlantConfig& c) {
    host = std::make_unique<PlantHost>(*plant_bus, c);
    host->start(0);
    master =
        std::make_unique<testing::ScriptedMaster>(*master_bus, [this] { pump(); }, std::chrono::milliseconds(2000));
  }
  void pump() {
    while (auto rf = plant_bus->receive_frame(std::chrono::microseconds(0))) {
      if (rf->frame.id == 0x080) t_us += 4000;
      host->handle(rf->frame, t_us);
    }
    host->integrate_pending();
    host->process(t_us);
  }
};

TEST(ElasticPlantHost, BrakesHoldTheArmUntilEnabledAndTheTpdosCarryTheMotorCounts) {
  Rig rig(parse_plant_config(kElasticToml, "elastic.toml"));
  ASSERT_TRUE(rig.master->set_sync_timeout_factor(0));
  rig.master->nmt_start_all();
  const Cell& cell = rig.host->cell();
  const Eigen::Vector3d p0 = cell.robot().tool_state().p_WT_W;
  testing::MasterReading r;
  for (int k = 0; k < 50; ++k) r = rig.master->cycle(0x00, 0, 0);  // 0.2 s, not enabled: braked
  ASSERT_TRUE(r.have_tpdo[0] && r.have_tpdo[1]);
  EXPECT_LT((cell.robot().tool_state().p_WT_W - p0).norm(), 1e-8);
  for (std::size_t j = 0; j < 2; ++j) {
    const double theta = cell.robot().joint_positions()[j];
    EXPECT_EQ(r.position_counts[j], static_cast<std::int32_t>(std::floor(theta * 131072.0 / (2.0 * M_PI))))
        << "0x6064 in motor counts, drive " << j + 1;
  }
  rig.master->enable();  // Operation enabled: the brakes open; no torque, the arm falls
  for (int k = 0; k < 50; ++k) r = rig.master->cycle(0x0F, 0, 0);
  EXPECT_EQ(r.statusword[0] & 0x6F, 0x27);
  EXPECT_LT(cell.robot().tool_state().p_WT_W.y(), p0.y() - 0.01);
}

}  // namespace
}  // namespace hil::plant
