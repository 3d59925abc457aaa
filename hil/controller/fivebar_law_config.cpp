#include "hil/controller/fivebar_law_config.hpp"

namespace hil::controller {
namespace {

using Section = ConfigSection;
using hil::control::Vector2;

// [control_model]: what the controller believes of the arm, the tool and
// the sensor mount. Defaults: Uddin & Nasu Tables 1-2 (FivebarMassParams),
// never the plant's [robot] truth.
void read_control_model(const toml::table& root, const std::string& source, hil::control::FivebarLawConfig& c) {
  auto& m = c.model;
  Section s(root, "control_model", source,
            {"link1_length_m", "link2_length_m", "link3_length_m", "link4_length_m", "link1_mass_kg",
             "link2_mass_kg", "link3_mass_kg", "link4_mass_kg", "link1_com_m", "link2_com_m", "link3_com_m",
             "link4_com_m", "link1_inertia_kgm2", "link2_inertia_kgm2", "link3_inertia_kgm2", "link4_inertia_kgm2",
             "rotor1_inertia_kgm2", "rotor2_inertia_kgm2", "end_mass_kg", "gravity_m_s2", "coulomb_friction_nm",
             "viscous_friction_nms_per_rad", "coulomb_smoothing_rad_s", "sensor_mount_angle_rad"});
  m.geometry.l1_m = s.positive("link1_length_m", m.geometry.l1_m);
  m.geometry.l2_m = s.positive("link2_length_m", m.geometry.l2_m);
  m.geometry.l3_m = s.positive("link3_length_m", m.geometry.l3_m);
  m.geometry.l4_m = s.positive("link4_length_m", m.geometry.l4_m);
  m.m1_kg = s.non_negative("link1_mass_kg", m.m1_kg);
  m.m2_kg = s.non_negative("link2_mass_kg", m.m2_kg);
  m.m3_kg = s.non_negative("link3_mass_kg", m.m3_kg);
  m.m4_kg = s.non_negative("link4_mass_kg", m.m4_kg);
  m.lc1_m = s.number("link1_com_m", m.lc1_m);
  m.lc2_m = s.number("link2_com_m", m.lc2_m);
  m.lc3_m = s.number("link3_com_m", m.lc3_m);
  m.lc4_m = s.number("link4_com_m", m.lc4_m);
  m.I1_kgm2 = s.non_negative("link1_inertia_kgm2", m.I1_kgm2);
  m.I2_kgm2 = s.non_negative("link2_inertia_kgm2", m.I2_kgm2);
  m.I3_kgm2 = s.non_negative("link3_inertia_kgm2", m.I3_kgm2);
  m.I4_kgm2 = s.non_negative("link4_inertia_kgm2", m.I4_kgm2);
  m.rotor1_kgm2 = s.non_negative("rotor1_inertia_kgm2", m.rotor1_kgm2);
  m.rotor2_kgm2 = s.non_negative("rotor2_inertia_kgm2", m.rotor2_kgm2);
  m.end_mass_kg = s.non_negative("end_mass_kg", m.end_mass_kg);
  m.g_m_s2 = s.non_negative("gravity_m_s2", m.g_m_s2);
  m.coulomb_nm = s.vector<2>("coulomb_friction_nm", m.coulomb_nm);
  m.viscous_nms = s.vector<2>("viscous_friction_nms_per_rad", m.viscous_nms);
  m.coulomb_smoothing_rad_s = s.positive("coulomb_smoothing_rad_s", m.coulomb_smoothing_rad_s);
  c.sensor_mount_angle_rad = s.number("sensor_mount_angle_rad", c.sensor_mount_angle_rad);
  // The nominal wall (the plant's true one may differ): shared section.
  Section workpiece(root, "workpiece", source, false);
  c.surface_point_m = workpiece.vector<2>("surface_point_m", c.surface_point_m);
  c.surface_normal = workpiece.vector<2>("normal", c.surface_normal);
}

void read_trajectory(const toml::table& root, const std::string& source, hil::control::FivebarLawConfig& c) {
  Section t(root, "trajectory", source, true);
  c.path_start_m = t.vector<2>("path_start_m", c.path_start_m);
  c.path_end_m = t.vector<2>("path_end_m", c.path_end_m);
  c.t_f_s = t.positive("t_f_s", c.t_f_s);
  c.t_b_s = t.positive("t_b_s", c.t_b_s);
  c.approach_s = t.non_negative("approach_s", c.approach_s);
  c.hold_s = t.non_negative("hold_s", c.hold_s);
  t.finish();
}

void read_controller(const Section& ctl, hil::control::FivebarLawConfig& c) {
  c.f_d_n = ctl.positive("f_d_n", c.f_d_n);
  c.lift_n = ctl.non_negative("lift_force_n", c.lift_n);
  c.k_p_1_s2 = ctl.positive("k_p_1_s2", c.k_p_1_s2);
  c.k_v_1_s = ctl.positive("k_v_1_s", c.k_v_1_s);
  c.k_vn_1_s = ctl.non_negative("k_vn_1_s", c.k_vn_1_s);
  c.approach_speed_m_s = ctl.non_negative("approach_speed_m_s", c.approach_speed_m_s);
  c.contact_force_n = ctl.non_negative("contact_force_n", c.contact_force_n);
  c.hold_k_i_1_s3 = ctl.non_negative("hold_k_i_1_s3", c.hold_k_i_1_s3);
  c.hold_integral_limit_m_s2 = ctl.non_negative("hold_integral_limit_m_s2", c.hold_integral_limit_m_s2);
  c.k_fp = ctl.non_negative("k_fp", c.k_fp);
  c.k_f_1_s = ctl.non_negative("k_f_1_s", c.k_f_1_s);
  c.force_integral_limit_n = ctl.non_negative("force_integral_limit_n", c.force_integral_limit_n);
  c.torque_limit_nm = ctl.vector<2>("torque_limit_nm", c.torque_limit_nm);
  c.saturation_stop_cycles =
      static_cast<int>(ctl.integer("saturation_stop_cycles", c.saturation_stop_cycles, 1, 1'000'000));
  c.singularity_margin_rad = ctl.non_negative("singularity_margin_rad", c.singularity_margin_rad);
  c.start_tolerance_m = ctl.non_negative("start_tolerance_m", c.start_tolerance_m);
  c.start_speed_limit_m_s = ctl.non_negative("start_speed_limit_m_s", c.start_speed_limit_m_s);
}

}  // namespace

hil::control::FivebarLawConfig read_fivebar_law_config(const toml::table& root, const std::string& source,
                                                       const ConfigSection& ctl) {
  hil::control::FivebarLawConfig c;
  read_control_model(root, source, c);
  read_trajectory(root, source, c);
  read_controller(ctl, c);
  return c;
}

}  // namespace hil::controller
