// The controller's scenario reader for the five-bar cell (robot.model =
// "fivebar"): its device list (CiA 401 module at node 3), the module's
// scaling (required, no default), the five-bar law's keys, and make_law.
#include <gtest/gtest.h>

#include <string>

#include "control/fivebar_law.hpp"
#include "hil/controller/controller_config.hpp"

namespace hil::controller {
namespace {

const std::string kScaling =
    "[devices]\nsensor_n_per_count = [0.01, -0.02, 0.005]\nsensor_offset_counts = [10, -5, 0]\n";

std::string error_of(const std::string& text) {
  try {
    parse_controller_config(text, "fivebar.toml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(FivebarControllerConfig, TheCellsDevicesAndTheScalingComeFromTheScenario) {
  const auto c = parse_controller_config("[robot]\nmodel = \"fivebar\"\n" + kScaling, "fivebar.toml");
  EXPECT_EQ(c.robot_model, "fivebar");
  ASSERT_EQ(c.devices.list.drives.size(), 2u);
  EXPECT_EQ(c.devices.list.drives[0].node_id, 1);
  EXPECT_EQ(c.devices.list.drives[1].node_id, 2);
  EXPECT_EQ(c.devices.list.sensor.kind, hil::cell::ForceSensorKind::kCia401AnalogInput);
  EXPECT_EQ(c.devices.list.sensor.node_id, 3);
  ASSERT_TRUE(c.devices.sensor_scaling);
  EXPECT_EQ(c.devices.sensor_scaling->newton_per_count, (std::array<double, 3>{0.01, -0.02, 0.005}));
  EXPECT_EQ(c.devices.sensor_scaling->offset_counts, (std::array<double, 3>{10, -5, 0}));
  // Every law default is the struct's.
  const hil::control::FivebarLawConfig d;
  EXPECT_EQ(c.fivebar.path_start_m, d.path_start_m);
  EXPECT_EQ(c.fivebar.lift_n, d.lift_n);
  EXPECT_EQ(c.fivebar.model.end_mass_kg, d.model.end_mass_kg);
  EXPECT_EQ(c.fivebar.torque_limit_nm, d.torque_limit_nm);
  auto law = make_law(c);
  EXPECT_NE(dynamic_cast<hil::control::FivebarLaw*>(law.get()), nullptr);
  EXPECT_EQ(law->joint_count(), 2u);
}

TEST(FivebarControllerConfig, ACia401CellWithoutItsScalingIsRefusedNamingTheKeys) {
  const auto e = error_of("[robot]\nmodel = \"fivebar\"\n");
  EXPECT_NE(e.find("devices.sensor_n_per_count, devices.sensor_offset_counts"), std::string::npos) << e;
  EXPECT_NE(e.find("node 3"), std::string::npos) << e;
  EXPECT_NE(e.find("missing: both"), std::string::npos) << e;
  const auto half = error_of("[robot]\nmodel = \"fivebar\"\n[devices]\nsensor_n_per_count = [1, 1, 1]\n");
  EXPECT_NE(half.find("missing: sensor_offset_counts"), std::string::npos) << half;
  const auto zero = error_of("[robot]\nmodel = \"fivebar\"\n[devices]\nsensor_n_per_count = [1, 0, 1]\n"
                             "sensor_offset_counts = [0, 0, 0]\n");
  EXPECT_NE(zero.find("devices.sensor_n_per_count: force scaling y"), std::string::npos) << zero;
  // The keys are the CiA 401 sensor's: refused for the ATI board.
  const auto ati = error_of("[devices]\nsensor_n_per_count = [1, 1, 1]\n");
  EXPECT_NE(ati.find("devices.sensor_n_per_count: only for a cia401_analog sensor"), std::string::npos) << ati;
}

TEST(FivebarControllerConfig, TheLawsValuesComeFromTheScenario) {
  const auto c = parse_controller_config("[robot]\nmodel = \"fivebar\"\n" + kScaling +
                                             "[trajectory]\npath_start_m = [0.28, 0.22]\npath_end_m = [0.28, 0.26]\n"
                                             "t_f_s = 8.5\nt_b_s = 0.4\napproach_s = 0.8\nhold_s = 0.3\n"
                                             "[controller]\nf_d_n = 2.0\nlift_force_n = 11.5\nk_p_1_s2 = 800\n"
                                             "k_v_1_s = 55\nk_vn_1_s = 35\nk_fp = 0.4\nk_f_1_s = 8\n"
                                             "force_integral_limit_n = 4\ntorque_limit_nm = [1.8, 3.5]\n"
                                             "saturation_stop_cycles = 100\nsingularity_margin_rad = 0.15\n"
                                             "tare_samples = 10\n"
                                             "[control_model]\nlink1_length_m = 0.261\nlink4_length_m = 0.379\n"
                                             "link4_mass_kg = 1.4\nend_mass_kg = 0.4\ncoulomb_friction_nm = [0.03, 0.04]\n"
                                             "sensor_mount_angle_rad = 0.05\n"
                                             "[workpiece]\nsurface_point_m = [0.28, 0.0]\nnormal = [-2, 0]\n",
                                         "fivebar.toml");
  const auto& f = c.fivebar;
  EXPECT_EQ(f.path_start_m, hil::control::Vector2(0.28, 0.22));
  EXPECT_EQ(f.path_end_m, hil::control::Vector2(0.28, 0.26));
  EXPECT_DOUBLE_EQ(f.t_f_s, 8.5);
  EXPECT_DOUBLE_EQ(f.t_b_s, 0.4);
  EXPECT_DOUBLE_EQ(f.approach_s, 0.8);
  EXPECT_DOUBLE_EQ(f.hold_s, 0.3);
  EXPECT_DOUBLE_EQ(f.f_d_n, 2.0);
  EXPECT_DOUBLE_EQ(f.lift_n, 11.5);
  EXPECT_DOUBLE_EQ(f.k_p_1_s2, 800);
  EXPECT_DOUBLE_EQ(f.k_v_1_s, 55);
  EXPECT_DOUBLE_EQ(f.k_vn_1_s, 35);
  EXPECT_DOUBLE_EQ(f.k_fp, 0.4);
  EXPECT_DOUBLE_EQ(f.k_f_1_s, 8);
  EXPECT_DOUBLE_EQ(f.force_integral_limit_n, 4);
  EXPECT_EQ(f.torque_limit_nm, hil::control::Vector2(1.8, 3.5));
  EXPECT_EQ(f.saturation_stop_cycles, 100);
  EXPECT_DOUBLE_EQ(f.singularity_margin_rad, 0.15);
  EXPECT_EQ(c.devices.tare_samples, 10);
  EXPECT_DOUBLE_EQ(f.model.geometry.l1_m, 0.261);
  EXPECT_DOUBLE_EQ(f.model.geometry.l4_m, 0.379);
  EXPECT_DOUBLE_EQ(f.model.m4_kg, 1.4);
  EXPECT_DOUBLE_EQ(f.model.end_mass_kg, 0.4);
  EXPECT_EQ(f.model.coulomb_nm, hil::control::Vector2(0.03, 0.04));
  EXPECT_DOUBLE_EQ(f.sensor_mount_angle_rad, 0.05);
  EXPECT_EQ(f.surface_point_m, hil::control::Vector2(0.28, 0.0));
  EXPECT_EQ(f.surface_normal, hil::control::Vector2(-2.0, 0.0));
  EXPECT_NO_THROW(make_law(c));
}

TEST(FivebarControllerConfig, OnlyTheConfiguredModelsLawIsRead) {
  // The Pagilla law's keys are unknown to the five-bar cell, and the reverse.
  const auto e = error_of("[robot]\nmodel = \"fivebar\"\n" + kScaling + "[controller]\nf_nd_n = 3\n");
  EXPECT_NE(e.find("controller.f_nd_n: unknown key; did you mean f_d_n?"), std::string::npos) << e;
  const auto p = error_of("[controller]\nlift_force_n = 3\n");
  EXPECT_NE(p.find("controller.lift_force_n: unknown key"), std::string::npos) << p;
  const auto t = error_of("[robot]\nmodel = \"fivebar\"\n" + kScaling + "[trajectory]\nstart_x_m = 0.3\n");
  EXPECT_NE(t.find("trajectory.start_x_m: unknown key"), std::string::npos) << t;
  // The law's own checks come back naming the file.
  const auto off = error_of("[robot]\nmodel = \"fivebar\"\n" + kScaling + "[trajectory]\npath_end_m = [0.31, 0.1]\n");
  EXPECT_NE(off.find("fivebar.toml: FivebarLawConfig.path_end_m is 10 mm off the surface"), std::string::npos) << off;
}

}  // namespace
}  // namespace hil::controller
