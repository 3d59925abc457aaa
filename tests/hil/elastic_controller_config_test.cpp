// The controller's reader for the elastic-joint cell (robot.model =
// "elastic2link", Barasuol et al.): every value from the file, the paper's
// defaults, unknown keys and bad values refused naming `section.key`, the
// plant's [process] keys shared, and make_law / require_law_fits_devices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <toml++/toml.h>

#include "control/elastic_impedance_law.hpp"
#include "drivers/cell/device_list.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/elastic_law_config.hpp"

namespace hil::controller {
namespace {

using hil::control::ElasticLawMode;
using hil::control::Vector2;

const std::string kRobot = "[robot]\nmodel = \"elastic2link\"\n";

ElasticCellConfig read(const std::string& text) { return read_elastic_cell_config(toml::parse(text), "elastic.toml"); }

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const ControllerConfigError& e) {
    return e.what();
  }
  return "";
}

// Every key of the cell, none at its default.
const std::string kAll = kRobot + R"(
[process]
model = "cutting"
movement = "discordant"
cutting_coefficient_n_s_per_m2 = 3.0e5
alpha_rad = 0.4
resolution_m = 0.0005   # the plant's key: the controller leaves it alone

[trajectory]
path_start_m = [0.11, 0.02]
path_end_m = [0.41, 0.03]
feed_m_s = 0.025
ramp_s = 0.4
settle_s = 0.3
hold_s = 0.7

[controller]
law = "icrm"
b_m_kg = [11.0, 12.0]
d_m_n_s_m = [2600.0, 2700.0]
k_m_n_m = [21000.0, 22000.0]
k_d_1_s = [410.0, 420.0]
k_p_1_s2 = [41000.0, 42000.0]
cutting_force_n = 45.0
depth_max_m = 0.008
jet_step_s = 2e-4
singularity_margin = 0.15
start_tolerance_m = 0.004
start_speed_limit_m_s = 0.02
tare_samples = 10

[control_model]
link1_length_m = 0.26
link2_length_m = 0.24
link1_com_m = 0.12
link2_com_m = 0.11
link1_mass_kg = 11.0
link2_mass_kg = 19.0
link1_inertia_kgm2 = 0.22
link2_inertia_kgm2 = 0.15
motor2_mass_kg = 1.5
tool_mass_kg = 1.1
tool_inertia_kgm2 = 0.09
reduction = 120.0
rotor_inertia_kgm2 = 0.0005
joint_stiffness_nm_per_rad = [9.0e4, 1.1e5]
gravity_m_s2 = 9.8
sensor_mount_angle_rad = 0.2
)";

TEST(ElasticControllerConfig, EveryValueComesFromTheFile) {
  const auto c = read(kAll);
  const auto& l = c.law;
  EXPECT_EQ(l.mode, ElasticLawMode::kRigidModel);
  EXPECT_EQ(c.movement, hil::control::CuttingMotion::kDiscordant);
  EXPECT_EQ(c.process.c_a_n_s_m2, 3.0e5);
  EXPECT_EQ(c.process.alpha_rad, 0.4);
  EXPECT_EQ(c.process.depth_max_m, 0.008);
  EXPECT_EQ(l.path_start_m, Vector2(0.11, 0.02));
  EXPECT_EQ(l.path_end_m, Vector2(0.41, 0.03));
  EXPECT_EQ(l.cruise_speed_m_s, 0.025);
  EXPECT_EQ(l.ramp_s, 0.4);
  EXPECT_EQ(l.settle_s, 0.3);
  EXPECT_EQ(l.hold_s, 0.7);
  EXPECT_EQ(l.impedance.b_m_kg, Vector2(11.0, 12.0));
  EXPECT_EQ(l.impedance.d_m_n_s_m, Vector2(2600.0, 2700.0));
  EXPECT_EQ(l.impedance.k_m_n_m, Vector2(21000.0, 22000.0));
  EXPECT_EQ(l.rotor.k_d_1_s, Vector2(410.0, 420.0));
  EXPECT_EQ(l.rotor.k_p_1_s2, Vector2(41000.0, 42000.0));
  EXPECT_EQ(c.f_d_n, 45.0);
  EXPECT_DOUBLE_EQ(c.f_td_n, 45.0 * std::cos(0.4));  // Eq. 42 with the file's α
  EXPECT_DOUBLE_EQ(c.f_nd_n, 45.0 * std::sin(0.4));
  EXPECT_EQ(l.jet_step_s, 2e-4);
  EXPECT_EQ(l.singularity_margin, 0.15);
  EXPECT_EQ(l.start_tolerance_m, 0.004);
  EXPECT_EQ(l.start_speed_limit_m_s, 0.02);
  const auto& m = l.model;
  EXPECT_EQ(m.l1_m, 0.26);
  EXPECT_EQ(m.l2_m, 0.24);
  EXPECT_EQ(m.lc1_m, 0.12);
  EXPECT_EQ(m.lc2_m, 0.11);
  EXPECT_EQ(m.m1_kg, 11.0);
  EXPECT_EQ(m.m2_kg, 19.0);
  EXPECT_EQ(m.I1_kgm2, 0.22);
  EXPECT_EQ(m.I2_kgm2, 0.15);
  EXPECT_EQ(m.motor_mass_kg, 1.5);
  EXPECT_EQ(m.tool_mass_kg, 1.1);
  EXPECT_EQ(m.tool_inertia_kgm2, 0.09);
  EXPECT_EQ(m.reduction, 120.0);
  EXPECT_EQ(m.rotor_inertia_kgm2, 0.0005);
  EXPECT_EQ(m.stiffness_nm_rad, Vector2(9.0e4, 1.1e5));
  EXPECT_EQ(m.gravity_m_s2, 9.8);
  EXPECT_EQ(l.sensor_mount_angle_rad, 0.2);
}

TEST(ElasticControllerConfig, DefaultsAreThePapersTask) {
  const auto c = read(kRobot);
  const hil::control::ElasticArmParams table1;
  const auto& l = c.law;
  EXPECT_EQ(l.mode, ElasticLawMode::kElastic);  // I.C.
  EXPECT_EQ(l.model.stiffness_nm_rad, table1.stiffness_nm_rad);
  EXPECT_EQ(l.model.m2_kg, 19.5);
  EXPECT_EQ(l.impedance.b_m_kg, Vector2(10.0, 10.0));  // Table 5
  EXPECT_EQ(l.impedance.d_m_n_s_m, Vector2(2500.0, 2500.0));
  EXPECT_EQ(l.impedance.k_m_n_m, Vector2(20000.0, 20000.0));
  EXPECT_EQ(l.rotor.k_d_1_s, Vector2(400.0, 400.0));  // Table 4, the critically damped pairing
  EXPECT_EQ(l.rotor.k_p_1_s2, Vector2(40000.0, 40000.0));
  EXPECT_EQ(l.cruise_speed_m_s, 0.02);  // 20 mm/s on contact
  EXPECT_EQ(l.path_start_m, Vector2(0.12, 0.0));  // at rest before the bead (x_E0 = 0.15 m), y_d = 0
  EXPECT_EQ(l.path_end_m, Vector2(0.42, 0.0));
  // The ramp ends before the bead: the feed is constant at the contact.
  EXPECT_LT(l.path_start_m[0] + 0.5 * l.cruise_speed_m_s * l.ramp_s, 0.15);
  EXPECT_EQ(c.process.c_a_n_s_m2, 2.2222e5);  // Eq. 41
  EXPECT_NEAR(c.process.alpha_rad * 180.0 / M_PI, 30.0, 1e-12);
  EXPECT_EQ(c.process.depth_max_m, 0.009);  // Eq. 40
  EXPECT_EQ(c.movement, hil::control::CuttingMotion::kConcordant);
  EXPECT_EQ(c.f_d_n, 40.0);                // Table 3
  EXPECT_NEAR(c.f_td_n, 34.64, 0.005);     // Eq. 42
  EXPECT_NEAR(c.f_nd_n, 20.0, 1e-9);
  // F_d = c_A δ̄ v_d (Eq. 41) with the defaults.
  EXPECT_NEAR(c.process.c_a_n_s_m2 * c.process.depth_max_m * l.cruise_speed_m_s, c.f_d_n, 0.001);
  // The struct's defaults are the same (the controller program starts from them).
  const ElasticCellConfig d;
  EXPECT_EQ(d.law.path_start_m, l.path_start_m);
  EXPECT_NEAR(d.f_nd_n, 20.0, 1e-9);
}

TEST(ElasticControllerConfig, UnknownKeysAreRefusedNamingThem) {
  auto e = error_of(kRobot + "[controller]\nd_m = [2500.0, 2500.0]\n");
  EXPECT_NE(e.find("elastic.toml: controller.d_m: unknown key"), std::string::npos) << e;
  e = error_of(kRobot + "[trajectory]\nfeed_mm_s = 20\n");
  EXPECT_NE(e.find("trajectory.feed_mm_s: unknown key; did you mean feed_m_s?"), std::string::npos) << e;
  e = error_of(kRobot + "[control_model]\njoint_stiffness = [1e5, 1e5]\n");
  EXPECT_NE(e.find("control_model.joint_stiffness: unknown key"), std::string::npos) << e;
  // A five-bar key is not this cell's.
  e = error_of(kRobot + "[controller]\nf_d_n = 40.0\n");
  EXPECT_NE(e.find("controller.f_d_n: unknown key"), std::string::npos) << e;
}

TEST(ElasticControllerConfig, BadValuesAreRefusedNamingTheKey) {
  auto e = error_of(kRobot + "[controller]\nlaw = \"pid\"\n");
  EXPECT_NE(e.find("controller.law: \"pid\" is not one of \"ic\", \"icrm\""), std::string::npos) << e;
  e = error_of(kRobot + "[controller]\nd_m_n_s_m = [2500.0, -1.0]\n");
  EXPECT_NE(e.find("controller.d_m_n_s_m: element 1 must be > 0 (got -1)"), std::string::npos) << e;
  e = error_of(kRobot + "[controller]\nk_p_1_s2 = [40000.0]\n");
  EXPECT_NE(e.find("controller.k_p_1_s2: expected 2 numbers, got 1"), std::string::npos) << e;
  e = error_of(kRobot + "[controller]\ndepth_max_m = 0\n");
  EXPECT_NE(e.find("controller.depth_max_m: must be > 0"), std::string::npos) << e;
  e = error_of(kRobot + "[controller]\ncutting_force_n = \"40\"\n");
  EXPECT_NE(e.find("controller.cutting_force_n: expected a number, got a string"), std::string::npos) << e;
  e = error_of(kRobot + "[process]\nalpha_rad = 2.0\n");
  EXPECT_NE(e.find("process.alpha_rad: must be in [0, pi/2] (got 2)"), std::string::npos) << e;
  e = error_of(kRobot + "[process]\ncutting_coefficient_n_s_per_m2 = -5.0\n");
  EXPECT_NE(e.find("process.cutting_coefficient_n_s_per_m2: must be > 0"), std::string::npos) << e;
  e = error_of(kRobot + "[process]\nmovement = \"climb\"\n");
  EXPECT_NE(e.find("process.movement: \"climb\" is not one of"), std::string::npos) << e;
  e = error_of(kRobot + "[control_model]\njoint_stiffness_nm_per_rad = [1e5, 0.0]\n");
  EXPECT_NE(e.find("control_model.joint_stiffness_nm_per_rad: element 1 must be > 0"), std::string::npos) << e;
  e = error_of(kRobot + "[control_model]\nreduction = 0\n");
  EXPECT_NE(e.find("control_model.reduction: must be > 0"), std::string::npos) << e;
  e = error_of(kRobot + "[trajectory]\nfeed_m_s = 0.5\nramp_s = 2.0\n");
  EXPECT_NE(e.find("trajectory.ramp_s: the two ramps"), std::string::npos) << e;
  e = error_of(kRobot + "[trajectory]\npath_end_m = [0.12, 0.0]\n");
  EXPECT_NE(e.find("trajectory.path_end_m: must differ from path_start_m"), std::string::npos) << e;
  // Out of the arm's reach (0.5 m): the law's own check, with the file's name.
  e = error_of(kRobot + "[trajectory]\npath_end_m = [0.60, 0.0]\n");
  EXPECT_NE(e.find("elastic.toml: "), std::string::npos) << e;
  EXPECT_NE(e.find("out of reach"), std::string::npos) << e;
}

TEST(ElasticControllerConfig, AnotherCellIsRefused) {
  const auto e = error_of("[robot]\nmodel = \"fivebar\"\n");
  EXPECT_NE(e.find("robot.model: \"fivebar\" is not the elastic-joint cell"), std::string::npos) << e;
  EXPECT_TRUE(is_elastic_scenario(toml::parse(kRobot)));
  EXPECT_FALSE(is_elastic_scenario(toml::parse("[robot]\nmodel = \"pagilla\"\n")));
  EXPECT_FALSE(is_elastic_scenario(toml::parse("")));
}

TEST(ElasticControllerConfig, MakeLawBuildsTheElasticLawAndChecksTheDrives) {
  ControllerProgramConfig cfg;
  cfg.robot_model = "elastic2link";
  cfg.elastic = read(kRobot + "[controller]\nlaw = \"icrm\"\n");
  // Two drives, as an explicit [[devices.drive]] list would give (the
  // robot's default list is the plant side's).
  cfg.devices.list.drives = {hil::cell::DriveSpec{1, "shoulder", "CiA 402 drive", 100.0, 100.0, 4096.0, {hil::cell::Encoder::kMotor}},
                             hil::cell::DriveSpec{2, "elbow", "CiA 402 drive", 100.0, 100.0, 4096.0, {hil::cell::Encoder::kMotor}}};
  const auto law = make_law(cfg);
  const auto* elastic = dynamic_cast<const hil::control::ElasticImpedanceLaw*>(law.get());
  ASSERT_NE(elastic, nullptr);
  EXPECT_EQ(elastic->config().mode, ElasticLawMode::kRigidModel);
  EXPECT_EQ(law->joint_count(), 2u);
  EXPECT_NO_THROW(require_law_fits_devices(*law, cfg));
  cfg.devices.list.drives.pop_back();
  try {
    require_law_fits_devices(*law, cfg);
    ADD_FAILURE() << "one drive for two joints accepted";
  } catch (const ControllerConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the elastic2link law commands 2 joints but the device list has 1"),
              std::string::npos)
        << e.what();
  }
}

TEST(ElasticControllerConfig, TheControllerProgramReadsTheCellOnceTheRobotIsKnown) {
  const auto models = hil::cell::known_robot_models();
  if (std::find(models.begin(), models.end(), "elastic2link") == models.end())
    GTEST_SKIP() << "robot.model \"elastic2link\" has no device list yet (the plant side adds it)";
  const auto c = parse_controller_config(kRobot + "[controller]\nd_m_n_s_m = [2600.0, 2600.0]\n", "elastic.toml");
  EXPECT_EQ(c.elastic.law.impedance.d_m_n_s_m, Vector2(2600.0, 2600.0));
  EXPECT_NE(dynamic_cast<hil::control::ElasticImpedanceLaw*>(make_law(c).get()), nullptr);
}

}  // namespace
}  // namespace hil::controller
