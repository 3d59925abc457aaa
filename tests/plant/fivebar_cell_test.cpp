// The five-bar cell's plant part: a workpiece of any orientation (the wall
// of the five-bar), the CiA 401 sensor module on the bus, the sensor frame
// and the balancer's force in the truth rows.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/cia401/adc_model.hpp"
#include "plant/cell.hpp"
#include "plant/fivebar_arm.hpp"
#include "plant/ground_truth.hpp"
#include "plant/pagilla_arm.hpp"
#include "plant/plant_host.hpp"
#include "plant/plant_error.hpp"
#include "cell_test_support.hpp"

namespace hil::plant {
namespace {

constexpr double kPi = 3.14159265358979323846;

// --- 1. Workpiece geometry -------------------------------------------------

TEST(WorkpieceConfig, DefaultsAreThePagillaEdge) {
  const WorkpieceConfig w;
  EXPECT_EQ(w.unit_normal(), (std::array<double, 2>{0.0, -1.0}));
  EXPECT_EQ(w.feed_direction(), (std::array<double, 2>{1.0, 0.0}));
  WorkpieceConfig z;
  z.zeta_m = 0.0025;
  EXPECT_EQ(z.true_surface_point_m(), (std::array<double, 2>{0.0, 0.55 - 0.0025}));  // bit-exact y_s − ζ
}

TEST(WorkpieceConfig, TheFeedIsTheNormalTurnedByPlus90Degrees) {
  WorkpieceConfig w;
  w.normal = {-1.0, 0.0};
  w.surface_point_m = std::array<double, 2>{0.30, 0.0};
  w.zeta_m = 0.002;
  EXPECT_EQ(w.feed_direction(), (std::array<double, 2>{0.0, -1.0}));
  const auto s0 = w.true_surface_point_m();  // ζ moves the wall towards the robot (−x)
  EXPECT_DOUBLE_EQ(s0[0], 0.298);
  EXPECT_DOUBLE_EQ(s0[1], 0.0);
  w.normal = {-3.0, 4.0};  // normalised on use
  EXPECT_NEAR(w.unit_normal()[0], -0.6, 1e-15);
  EXPECT_NEAR(w.unit_normal()[1], 0.8, 1e-15);
}

// The Pagilla arm lies in the horizontal plane (no gravity): turning the
// whole set-up by −90° about z (q1 − π/2) is an exact symmetry. A wall at
// x = 0.30 with n = (−1, 0) is the horizontal edge y = 0.30, n = (0, −1)
// turned so; the same joint torques must give the same penetration and
// normal force at every step (the contact law sees only x, ẋ, m_eff).
TEST(CellWorkpiece, AWallGivesTheSameContactForceLawAsTheHorizontalEdge) {
  auto horizontal = testing::quiet_config(0.10, 0.0);
  horizontal.workpiece.surface_y_m = 0.30;
  horizontal.process.params.kind = ProcessKind::kNone;
  const auto q = pagilla_inverse_kinematics(0.10, 0.30 - horizontal.tool.radius_m + 10e-6, true, horizontal.robot.pagilla);
  horizontal.robot.q0_rad = {q[0], q[1]};
  horizontal.robot.qd0_rad_s = {0.0, 0.0};
  PlantConfig wall = horizontal;
  wall.workpiece.surface_point_m = std::array<double, 2>{0.30, 0.0};
  wall.workpiece.normal = {-1.0, 0.0};
  wall.robot.q0_rad = {q[0] - kPi / 2.0, q[1]};

  Cell a(horizontal), b(wall);
  EXPECT_NEAR(a.penetration_m(), 10e-6, 1e-12);
  EXPECT_NEAR(b.penetration_m(), 10e-6, 1e-12);
  EXPECT_NEAR(b.feed_direction_W().y(), -1.0, 0.0);
  const auto tau = testing::torque_for_tool_force(a, 0.0, 30.0);  // 30 N along −n of the edge
  a.set_torque_commands(tau);
  b.set_torque_commands(tau);
  double max_fn = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 0.2 s: the touch-down, its rebound and the settled press
    a.advance_steps(1);
    b.advance_steps(1);
    ASSERT_NEAR(b.penetration_m(), a.penetration_m(), 1e-10) << "step " << k;
    ASSERT_NEAR(b.normal_contact_force_n(), a.normal_contact_force_n(), 1e-4 * (1.0 + std::abs(a.normal_contact_force_n())))
        << "step " << k;
    // The friction along t and the edge coordinate turn with the set-up.
    ASSERT_NEAR(b.contact_force_W().dot(b.feed_direction_W()), a.contact_force_W().dot(a.feed_direction_W()),
                1e-4 * (1.0 + std::abs(a.normal_contact_force_n())));
    max_fn = std::max(max_fn, a.normal_contact_force_n());
  }
  EXPECT_GT(max_fn, 10.0);
  EXPECT_NEAR(a.normal_contact_force_n(), 30.0, 1.0) << "settled on the pressing force";
  const Eigen::Vector3d pa = a.robot().tool_state().p_WT_W, pb = b.robot().tool_state().p_WT_W;
  EXPECT_NEAR(pb.x(), pa.y(), 1e-9);  // (x, y) → (y, −x)
  EXPECT_NEAR(pb.y(), -pa.x(), 1e-9);
}

TEST(CellWorkpiece, TheEdgeExtentIsAlongTheFeed) {
  auto c = testing::quiet_config(0.10, 0.0);
  c.process.params.kind = ProcessKind::kNone;
  c.workpiece.surface_point_m = std::array<double, 2>{0.30, 0.0};
  c.workpiece.normal = {-1.0, 0.0};
  // Tool 10 µm into the wall at y = −0.10 (s = pᵀt = 0.10), pressed on with 20 N ...
  const auto q = pagilla_inverse_kinematics(0.30 - c.tool.radius_m + 10e-6, -0.10, true, c.robot.pagilla);
  c.robot.q0_rad = {q[0], q[1]};
  c.robot.qd0_rad_s = {0.0, 0.0};
  auto max_force = [](const PlantConfig& cfg) {
    Cell cell(cfg);
    cell.set_torque_commands(testing::torque_for_tool_force(cell, 20.0, 0.0));
    double f = 0.0;
    for (int k = 0; k < 500; ++k) {
      cell.advance_steps(1);
      f = std::max(f, cell.normal_contact_force_n());
    }
    return f;
  };
  EXPECT_GT(max_force(c), 1.0);
  c.workpiece.x_min_m = 0.12;  // ... but the wall's extent along t starts at s = 0.12: no contact
  EXPECT_EQ(max_force(c), 0.0);
}

// --- the five-bar's configuration -----------------------------------------

const char* kFivebarToml = R"(
[robot]
model = "fivebar"
start_tool_m = [0.292, 0.22]
coulomb_friction_nm = [0.0, 0.0]

[tool]
kind = "cutter"
radius_m = 0.008

[workpiece]
surface_point_m = [0.30, 0.0]
normal = [-1.0, 0.0]
friction_mu = 0.0
x_min_m = -0.40
x_max_m = 0.40

[devices]
sensor_noise_n = 0.0
sensor_noise_nm = 0.0
sensor_volts_per_newton = 0.5097
)";

TEST(FivebarPlantConfig, AFullFivebarConfigParsesWithTheWallKeys) {
  const PlantConfig c = parse_plant_config(kFivebarToml, "fivebar.toml");
  EXPECT_EQ(c.robot.model, "fivebar");
  ASSERT_TRUE(c.workpiece.surface_point_m.has_value());
  EXPECT_EQ(*c.workpiece.surface_point_m, (std::array<double, 2>{0.30, 0.0}));
  EXPECT_EQ(c.workpiece.unit_normal(), (std::array<double, 2>{-1.0, 0.0}));
  EXPECT_EQ(c.workpiece.feed_direction(), (std::array<double, 2>{0.0, -1.0}));
  EXPECT_EQ(c.devices.list.sensor.kind, hil::cell::ForceSensorKind::kCia401AnalogInput);
  EXPECT_EQ(c.devices.list.sensor.node_id, 3);
  ASSERT_EQ(c.devices.list.drives.size(), 2u);
  EXPECT_DOUBLE_EQ(c.devices.sensor_volts_per_newton, 0.5097);
  EXPECT_DOUBLE_EQ(c.tool.radius_m, 0.008);
}

TEST(FivebarPlantConfig, TheScenarioShapedFileIsAccepted) {
  const PlantConfig c = load_plant_config(std::string(HIL_SOURCE_DIR) + "/tests/plant/fivebar_plant.toml");
  EXPECT_EQ(c.robot.model, "fivebar");
  EXPECT_EQ(c.workpiece.unit_normal(), (std::array<double, 2>{-1.0, 0.0}));
  EXPECT_DOUBLE_EQ((*c.workpiece.surface_point_m)[0], 0.30);
  EXPECT_DOUBLE_EQ(c.tool.radius_m, 0.008);
  EXPECT_EQ(c.devices.list.sensor.kind, hil::cell::ForceSensorKind::kCia401AnalogInput);
}

TEST(FivebarPlantConfig, ABadNormalOrVoltsPerNewtonIsRefusedByName) {
  auto fails_with = [](const std::string& toml, const std::string& key) {
    try {
      parse_plant_config(toml, "x.toml");
      ADD_FAILURE() << "accepted: " << toml;
    } catch (const PlantConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with("[workpiece]\nnormal = [0.0, 0.0]\n", "workpiece.normal");
  fails_with("[workpiece]\nnormal = [1.0]\n", "workpiece.normal");
  fails_with("[workpiece]\nsurface_point_m = [0.3, 0.0, 1.0]\n", "workpiece.surface_point_m");
  fails_with("[devices]\nsensor_volts_per_newton = -1.0\n", "devices.sensor_volts_per_newton");
}

// --- 2. The sensor frame and 3. the lift in the truth ----------------------

TEST(FivebarCell, TheSensorFrameXAxisRunsAlongLink4FromAToE) {
  PlantConfig c = parse_plant_config(kFivebarToml);
  c.robot.q0_rad = {2.0, 3.1};
  Cell cell(c);
  const auto& p = c.robot.fivebar;
  const ToolState ts = cell.robot().tool_state();
  const Eigen::Vector3d A(p.l1_m * std::cos(2.0), p.l1_m * std::sin(2.0), 0.0);
  const Eigen::Vector3d x_S = (ts.p_WT_W - A).normalized();
  EXPECT_NEAR((ts.R_WS.col(0) - x_S).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::atan2(ts.R_WS(1, 0), ts.R_WS(0, 0)), std::remainder(3.1 + kPi, 2.0 * kPi), 1e-9) << "angle q2 + π";
  EXPECT_NEAR((ts.R_WS.col(2) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(FivebarCell, TruthRowsCarryTheBalancersForceAsTheLastColumns) {
  const PlantConfig c = parse_plant_config(kFivebarToml);
  Cell cell(c);
  cell.advance_steps(10);
  const TruthSample s = cell.truth_now();
  ASSERT_TRUE(s.has_lift);
  const auto& arm = dynamic_cast<const FivebarArm&>(cell.robot());
  EXPECT_EQ(s.lift_x_n, arm.balancer_force_W().x());
  EXPECT_EQ(s.lift_y_n, arm.balancer_force_W().y());
  EXPECT_NEAR(s.lift_y_n, c.robot.fivebar.balancer.lift_force_n, 2.0);  // about F_b, straight up
  const std::string h = TruthCsvWriter::header(2, true);
  EXPECT_EQ(h.substr(h.size() - 18), ",lift_x_n,lift_y_n");
  EXPECT_EQ(h.rfind(TruthCsvWriter::header(2), 0), 0u) << "the Pagilla columns first, unchanged";
  const std::string row = TruthCsvWriter::format(s, 2, true), base = TruthCsvWriter::format(s, 2);
  EXPECT_EQ(row.rfind(base + ",", 0), 0u);
  // The Pagilla arm has no balancer: no lift columns.
  Cell pagilla(PlantConfig{});
  EXPECT_FALSE(pagilla.truth_now().has_lift);
  EXPECT_FALSE(pagilla.robot().has_external_lift());
}

// --- 4. PlantHost with the five-bar's devices on a loopback bus ------------

struct FivebarRig {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create();
  std::unique_ptr<can::LoopbackBus> plant_bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> master_bus = net->endpoint();
  std::unique_ptr<PlantHost> host;
  std::uint64_t t_us = 0;
  std::vector<can::CanFrame> received;  // the master's side, in order

  explicit FivebarRig(const PlantConfig& c) {
    host = std::make_unique<PlantHost>(*plant_bus, c);
    host->start(0);
    pump();
  }
  void send(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
    master_bus->send(can::CanFrame::classic(id, data));
  }
  void pump() {
    while (auto rf = plant_bus->receive_frame(std::chrono::microseconds(0))) {
      if (rf->frame.id == 0x080) t_us += 4000;
      host->handle(rf->frame, t_us);
    }
    host->integrate_pending();
    host->process(t_us);
    while (auto rf = master_bus->receive_frame(std::chrono::microseconds(0))) received.push_back(rf->frame);
  }
  /// RPDO1 (controlword, torque ‰) to nodes 1 and 2, SYNC; returns the
  /// module's TPDO1 (0x183) of this SYNC, if it came.
  std::optional<can::CanFrame> cycle(std::uint16_t cw, std::int16_t t1, std::int16_t t2) {
    for (int n = 1; n <= 2; ++n) {
      const std::int16_t t = n == 1 ? t1 : t2;
      send(0x200 + n, {static_cast<std::uint8_t>(cw & 0xFF), static_cast<std::uint8_t>(cw >> 8),
                       static_cast<std::uint8_t>(t & 0xFF), static_cast<std::uint8_t>((t >> 8) & 0xFF)});
    }
    send(0x080, {});
    const std::size_t from = received.size();
    pump();
    std::optional<can::CanFrame> tpdo;
    for (std::size_t i = from; i < received.size(); ++i)
      if (received[i].id == 0x183) tpdo = received[i];
    return tpdo;
  }
};

std::array<std::int16_t, 3> codes_of(const can::CanFrame& f) {
  std::array<std::int16_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = cia401::code_from_object_value(static_cast<std::int16_t>(f.data[2 * k] | (f.data[2 * k + 1] << 8)));
  return c;
}

TEST(FivebarPlantHost, NodesOneTwoAndThreeBootUp) {
  PlantConfig c = parse_plant_config("[robot]\nmodel = \"fivebar\"\n");
  FivebarRig rig(c);
  ASSERT_NE(rig.host->analog_module(), nullptr);
  std::vector<std::uint32_t> boot;
  for (const auto& f : rig.received)
    if (f.id >= 0x701 && f.id <= 0x77F && f.length == 1 && f.data[0] == 0x00) boot.push_back(f.id);
  EXPECT_EQ(boot, (std::vector<std::uint32_t>{0x701, 0x702, 0x703}));
  EXPECT_EQ(rig.host->analog_module()->nmt_state(), canopen::NmtState::kPreOperational);
  // No PDOs before NMT start; after it, every SYNC brings the module's TPDO1.
  EXPECT_FALSE(rig.cycle(0, 0, 0).has_value());
  rig.send(0x000, {0x01, 0x00});
  rig.pump();
  EXPECT_EQ(rig.host->analog_module()->nmt_state(), canopen::NmtState::kOperational);
  const auto tpdo = rig.cycle(0, 0, 0);
  ASSERT_TRUE(tpdo.has_value());
  EXPECT_EQ(tpdo->length, 6);
  EXPECT_FALSE(rig.host->awaiting_sensor_request()) << "nothing to poll: the period is due at once";
}

// The tool pressed on the wall with a known force f n (f = 10 N, n = (−1, 0))
// by τ = G(q) − Jᵀ (F_b + f n) (Eq. 8; balancer force from the truth): the
// module's counts are that force in S (x along link 4 at q2 + π) times
// 0.5097 V/N, 204.8 counts/V. At E = (0.292, −0.10) m (q ≈ (64°, 118°))
// the torques stay within the motors' 2.0 / 3.9 N·m.
TEST(FivebarPlantHost, TheModulesTpdoCarriesTheForceOnTheToolInCounts) {
  PlantConfig c = parse_plant_config(kFivebarToml);
  const auto q0 = fivebar_inverse_kinematics(0.30 - c.tool.radius_m, -0.10, true, c.robot.fivebar);
  c.robot.q0_rad = {q0[0], q0[1]};
  FivebarRig rig(c);
  rig.send(0x000, {0x01, 0x00});
  rig.pump();
  for (std::uint16_t cw : {0x06, 0x07, 0x0F}) rig.cycle(cw, 0, 0);
  const auto& p = c.robot.fivebar;
  const Eigen::Vector2d f_n(-10.0, 0.0);  // the wall's push on the tool
  std::optional<can::CanFrame> tpdo;
  for (int k = 0; k < 150; ++k) {
    const auto q = rig.host->cell().robot().joint_positions();
    const Eigen::Vector2d qv(q[0], q[1]);
    const Eigen::Vector3d Fb = rig.host->cell().robot().external_lift_W();
    const Eigen::Vector2d tau = fivebar_gravity_torque(p, qv) -
                                fivebar_jacobian(p, qv).transpose() * (Eigen::Vector2d(Fb.x(), Fb.y()) + f_n);
    ASSERT_LT(std::abs(tau(0)), 2.0);
    ASSERT_LT(std::abs(tau(1)), 3.9);
    const FtSample at_sync = rig.host->cell().ft_sample();  // the sample of the coming SYNC
    tpdo = rig.cycle(0x0F, static_cast<std::int16_t>(std::lround(tau(0) / 2.0 * 1000.0)),
                     static_cast<std::int16_t>(std::lround(tau(1) / 3.9 * 1000.0)));
    ASSERT_TRUE(tpdo.has_value()) << "cycle " << k;
    const cia401::AdcModel adc;
    const auto codes = codes_of(*tpdo);
    for (int a = 0; a < 3; ++a) ASSERT_EQ(codes[a], adc.code(at_sync.wrench[a] * 0.5097)) << "axis " << a;
  }
  const auto q = rig.host->cell().robot().joint_positions();
  const double a = q[1] + kPi;  // S: x along link 4 (A → E)
  const Eigen::Vector2d f_S(std::cos(a) * f_n.x() + std::sin(a) * f_n.y(), -std::sin(a) * f_n.x() + std::cos(a) * f_n.y());
  const double counts_per_n = 0.5097 * 2048.0 / 10.0;  // 104.4
  const auto codes = codes_of(*tpdo);
  EXPECT_NEAR(codes[0], f_S.x() * counts_per_n, 0.3 * counts_per_n);
  EXPECT_NEAR(codes[1], f_S.y() * counts_per_n, 0.3 * counts_per_n);
  EXPECT_NEAR(codes[2], 0.0, 1.0);
  EXPECT_NEAR(rig.host->cell().normal_contact_force_n(), 10.0, 0.3);
  EXPECT_EQ(rig.host->analog_module()->over_range_mask(), 0);
}

TEST(FivebarPlantHost, AForceBeyondTheRatingClampsAtTheRailAndRaisesEmcy) {
  PlantConfig c = parse_plant_config(kFivebarToml);
  c.devices.sensor.offset_n = {30.0, 0.0, 0.0};  // 30 N > 19.62 N rated: 15.3 V on channel 1
  FivebarRig rig(c);
  rig.send(0x000, {0x01, 0x00});
  rig.pump();
  const std::size_t from = rig.received.size();
  const auto tpdo = rig.cycle(0, 0, 0);
  ASSERT_TRUE(tpdo.has_value());
  EXPECT_EQ(codes_of(*tpdo)[0], cia401::kAdcCodeMax);
  EXPECT_EQ(rig.host->analog_module()->over_range_mask() & 1, 1);
  bool emcy = false;
  for (const auto& f : rig.received) emcy = emcy || (f.id == 0x083 && f.data[0] == 0x00 && f.data[1] == 0x30);
  EXPECT_TRUE(emcy) << "EMCY 0x3000 from node 3 (" << rig.received.size() - from << " frames in the last cycle)";
}

}  // namespace
}  // namespace hil::plant
