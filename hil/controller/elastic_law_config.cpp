#include "hil/controller/elastic_law_config.hpp"

#include <cmath>
#include <exception>

#include "drivers/config/toml_file.hpp"

namespace hil::controller {
namespace {

using Section = ConfigSection;
using hil::control::Vector2;

/// Both elements > 0 (a gain pair), naming the key.
Vector2 positive_pair(const Section& s, const char* key, const Vector2& def) {
  const Vector2 v = s.vector<2>(key, def);
  for (int i = 0; i < 2; ++i)
    if (!(v[i] > 0.0))
      s.fail(key, "element " + std::to_string(i) + " must be > 0 (got " + hil::config::toml_detail::fmt(v[i]) + ")");
  return v;
}

// [control_model]: what the controller believes of the arm (Table 1
// defaults, ElasticArmParams), never the plant's [robot] truth.
void read_control_model(const toml::table& root, const std::string& source, ElasticCellConfig& c) {
  auto& m = c.law.model;
  Section s(root, "control_model", source,
            {"link1_length_m", "link2_length_m", "link1_com_m", "link2_com_m", "link1_mass_kg", "link2_mass_kg",
             "link1_inertia_kgm2", "link2_inertia_kgm2", "motor2_mass_kg", "tool_mass_kg", "tool_inertia_kgm2",
             "reduction", "rotor_inertia_kgm2", "joint_stiffness_nm_per_rad", "gravity_m_s2",
             "sensor_mount_angle_rad"});
  m.l1_m = s.positive("link1_length_m", m.l1_m);
  m.l2_m = s.positive("link2_length_m", m.l2_m);
  m.lc1_m = s.non_negative("link1_com_m", m.lc1_m);
  m.lc2_m = s.non_negative("link2_com_m", m.lc2_m);
  m.m1_kg = s.positive("link1_mass_kg", m.m1_kg);
  m.m2_kg = s.positive("link2_mass_kg", m.m2_kg);
  m.I1_kgm2 = s.non_negative("link1_inertia_kgm2", m.I1_kgm2);
  m.I2_kgm2 = s.non_negative("link2_inertia_kgm2", m.I2_kgm2);
  m.motor_mass_kg = s.non_negative("motor2_mass_kg", m.motor_mass_kg);
  m.tool_mass_kg = s.non_negative("tool_mass_kg", m.tool_mass_kg);
  m.tool_inertia_kgm2 = s.non_negative("tool_inertia_kgm2", m.tool_inertia_kgm2);
  m.reduction = s.positive("reduction", m.reduction);
  m.rotor_inertia_kgm2 = s.positive("rotor_inertia_kgm2", m.rotor_inertia_kgm2);
  m.stiffness_nm_rad = positive_pair(s, "joint_stiffness_nm_per_rad", m.stiffness_nm_rad);
  m.gravity_m_s2 = s.non_negative("gravity_m_s2", m.gravity_m_s2);
  c.law.sensor_mount_angle_rad = s.number("sensor_mount_angle_rad", c.law.sensor_mount_angle_rad);
  try {
    m.validate();
  } catch (const std::exception& e) {
    throw ControllerConfigError(source + ": [control_model]: " + e.what());
  }
}

// [trajectory]: the smooth line of Hypothesis 2.1 (SmoothTrajectory).
void read_trajectory(const toml::table& root, const std::string& source, ElasticCellConfig& c) {
  Section t(root, "trajectory", source,
            {"path_start_m", "path_end_m", "feed_m_s", "ramp_s", "settle_s", "hold_s"});
  c.law.path_start_m = t.vector<2>("path_start_m", c.law.path_start_m);
  c.law.path_end_m = t.vector<2>("path_end_m", c.law.path_end_m);
  c.law.cruise_speed_m_s = t.positive("feed_m_s", c.law.cruise_speed_m_s);
  c.law.ramp_s = t.positive("ramp_s", c.law.ramp_s);
  c.law.settle_s = t.non_negative("settle_s", c.law.settle_s);
  c.law.hold_s = t.non_negative("hold_s", c.law.hold_s);
  if ((c.law.path_end_m - c.law.path_start_m).norm() < 1e-6) t.fail("path_end_m", "must differ from path_start_m");
  // The ramps (each v t_a / 2 long) must fit the line (SmoothTrajectory).
  const double ramps_m = c.law.cruise_speed_m_s * c.law.ramp_s;
  if ((c.law.path_end_m - c.law.path_start_m).norm() < ramps_m)
    t.fail("ramp_s", "the two ramps (feed_m_s * ramp_s = " + hil::config::toml_detail::fmt(ramps_m) +
                         " m) do not fit the line; shorten ramp_s or lengthen the path");
}

// [process]: the plant's keys (shared section; the plant checks the rest).
void read_process(const toml::table& root, const std::string& source, ElasticCellConfig& c) {
  Section p(root, "process", source, false);
  c.process.c_a_n_s_m2 = p.positive("cutting_coefficient_n_s_per_m2", c.process.c_a_n_s_m2);
  c.process.alpha_rad = p.number("alpha_rad", c.process.alpha_rad);
  if (!(c.process.alpha_rad >= 0.0 && c.process.alpha_rad <= 0.5 * M_PI))
    p.fail("alpha_rad", "must be in [0, pi/2] (got " + hil::config::toml_detail::fmt(c.process.alpha_rad) + ")");
  const bool concordant = c.movement == hil::control::CuttingMotion::kConcordant;
  c.movement = p.text("movement", concordant ? "concordant" : "discordant", {"concordant", "discordant"}) ==
                       "concordant"
                   ? hil::control::CuttingMotion::kConcordant
                   : hil::control::CuttingMotion::kDiscordant;
}

void read_controller(const Section& ctl, ElasticCellConfig& c) {
  auto& l = c.law;
  const bool ic = l.mode == hil::control::ElasticLawMode::kElastic;
  l.mode = ctl.text("law", ic ? "ic" : "icrm", {"ic", "icrm"}) == "ic" ? hil::control::ElasticLawMode::kElastic
                                                                       : hil::control::ElasticLawMode::kRigidModel;
  l.impedance.b_m_kg = positive_pair(ctl, "b_m_kg", l.impedance.b_m_kg);
  l.impedance.d_m_n_s_m = positive_pair(ctl, "d_m_n_s_m", l.impedance.d_m_n_s_m);
  l.impedance.k_m_n_m = positive_pair(ctl, "k_m_n_m", l.impedance.k_m_n_m);
  l.rotor.k_d_1_s = positive_pair(ctl, "k_d_1_s", l.rotor.k_d_1_s);
  l.rotor.k_p_1_s2 = positive_pair(ctl, "k_p_1_s2", l.rotor.k_p_1_s2);
  c.f_d_n = ctl.positive("cutting_force_n", c.f_d_n);
  c.process.depth_max_m = ctl.positive("depth_max_m", c.process.depth_max_m);
  l.jet_step_s = ctl.positive("jet_step_s", l.jet_step_s);
  if (l.jet_step_s > 1e-2) ctl.fail("jet_step_s", "must be <= 0.01 s");
  l.singularity_margin = ctl.positive("singularity_margin", l.singularity_margin);
  if (l.singularity_margin >= 1.0) ctl.fail("singularity_margin", "must be < 1 (it bounds |sin q12|)");
  l.start_tolerance_m = ctl.positive("start_tolerance_m", l.start_tolerance_m);
  l.start_speed_limit_m_s = ctl.positive("start_speed_limit_m_s", l.start_speed_limit_m_s);
  l.predict_delay = ctl.boolean("predict_delay", l.predict_delay);
}

std::string robot_model_of(const toml::table& root, const std::string& source) {
  Section robot(root, "robot", source, false);
  return robot.text("model", hil::cell::kDefaultRobotModel, {});
}

}  // namespace

ElasticCellConfig read_elastic_law_config(const toml::table& root, const std::string& source,
                                          const ConfigSection& ctl) {
  ElasticCellConfig c;
  read_control_model(root, source, c);
  read_trajectory(root, source, c);
  read_process(root, source, c);
  read_controller(ctl, c);
  c.f_td_n = c.f_d_n * std::cos(c.process.alpha_rad);  // Eq. 42
  c.f_nd_n = c.f_d_n * std::sin(c.process.alpha_rad);
  try {
    c.law.validate();
    c.process.validate();
  } catch (const std::exception& e) {
    throw ControllerConfigError(source + ": " + e.what());
  }
  return c;
}

bool is_elastic_scenario(const toml::table& root) {
  const auto* model = root["robot"]["model"].as_string();
  return model && model->get() == "elastic2link";
}

ElasticCellConfig read_elastic_cell_config(const toml::table& root, const std::string& source) {
  const std::string model = robot_model_of(root, source);
  if (model != "elastic2link")
    throw ControllerConfigError(source + ": robot.model: \"" + model + "\" is not the elastic-joint cell (\"elastic2link\")");
  Section ctl(root, "controller", source, true);
  ElasticCellConfig c = read_elastic_law_config(root, source, ctl);
  read_tare_samples(ctl, 0);  // the controller program's own [controller] key
  ctl.finish();
  try {
    const hil::control::ElasticImpedanceLaw law(c.law);  // the path against the arm
  } catch (const std::exception& e) {
    throw ControllerConfigError(source + ": " + e.what());
  }
  return c;
}

ElasticCellConfig load_elastic_cell_config(const std::string& path) {
  return read_elastic_cell_config(hil::config::load_toml<ControllerConfigError>(path), path);
}

}  // namespace hil::controller
