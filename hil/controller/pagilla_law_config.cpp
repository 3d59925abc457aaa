#include "hil/controller/pagilla_law_config.hpp"


namespace hil::controller {
namespace {

using Section = ConfigSection;
using hil::control::Vector2;
using hil::control::Vector3;

// [control_model]: what the controller believes of the arm, tool and
// sensor. Defaults: the nominal cell (docs/cells/pagilla.md), never the
// plant's [robot]/[tool]/[devices] truth.
void read_control_model(const toml::table& root, const std::string& source, hil::control::PagillaLawConfig& p) {
  auto& c = p.controller;
  Section s(root, "control_model", source,
            {"link1_length_m", "link2_length_m", "tool_radius_m", "sensor_mount_angle_rad"});
  c.geometry.l1_m = s.positive("link1_length_m", c.geometry.l1_m);
  c.geometry.l2_m = s.positive("link2_length_m", c.geometry.l2_m);
  p.tool_radius_m = s.non_negative("tool_radius_m", p.tool_radius_m);
  p.sensor_mount_angle_rad = s.number("sensor_mount_angle_rad", p.sensor_mount_angle_rad);
  Section workpiece(root, "workpiece", source, false);
  c.trajectory.surface_y_m = workpiece.number("surface_y_m", c.trajectory.surface_y_m);
}

void read_trajectory(const toml::table& root, const std::string& source, hil::control::ControllerConfig& c) {
  hil::control::TrajectoryParams& t = c.trajectory;
  Section traj(root, "trajectory", source, true);
  c.free_motion_laps = static_cast<int>(traj.integer("free_motion_laps", c.free_motion_laps, 0, 100));
  t.home_C_m = traj.vector<2>("home_m", t.home_C_m);
  t.start_A_x_m = traj.number("start_x_m", t.start_A_x_m);
  t.standoff_D_m = traj.number("standoff_m", t.standoff_D_m);
  t.feed_speed_m_s = traj.number("feed_speed_m_s", t.feed_speed_m_s);
  t.t_CD_s = traj.number("t_cd_s", t.t_CD_s);
  t.t_DA_s = traj.number("t_da_s", t.t_DA_s);
  t.t_AB_s = traj.number("t_ab_s", t.t_AB_s);
  t.t_BC_s = traj.number("t_bc_s", t.t_BC_s);
  const bool positive = t.elbow == hil::control::Elbow::kPositive;
  t.elbow = traj.text("elbow", positive ? "positive" : "negative", {"positive", "negative"}) == "positive"
                ? hil::control::Elbow::kPositive
                : hil::control::Elbow::kNegative;
  traj.finish();
}

// Gains shared by the three laws are read once and set in each.
void read_gains(const Section& ctl, hil::control::ControllerConfig& c) {
  const Vector2 F_v = ctl.vector<2>("f_v_nms_per_rad", c.free_motion.F_v.diagonal());
  const Vector2 Lambda_p = ctl.vector<2>("lambda_p_per_s", c.free_motion.Lambda_p.diagonal());
  c.free_motion.F_v = c.transition.F_v = c.constrained.F_v = F_v.asDiagonal();
  c.free_motion.Lambda_p = c.constrained.Lambda_p = Lambda_p.asDiagonal();
  c.free_motion.Gamma = ctl.vector<3>("gamma", c.free_motion.Gamma.diagonal()).asDiagonal();
  c.free_motion.Gamma_is_rate = ctl.boolean("gamma_is_rate", c.free_motion.Gamma_is_rate);
  c.free_motion.beta_0 = ctl.vector<3>("p_hat0_kgm2", c.free_motion.beta_0);
  c.free_motion.adapt = ctl.boolean("adapt_parameters", c.free_motion.adapt);
  c.transition.lambda_in = ctl.number("lambda_in_nm", c.transition.lambda_in);
  c.transition.lambda_p = ctl.number("lambda_p_transition_per_s", c.transition.lambda_p);
  c.transition.sgn_boundary_rad_s = ctl.number("sgn_boundary_rad_s", c.transition.sgn_boundary_rad_s);
  c.constrained.beta_f = ctl.number("beta_f", c.constrained.beta_f);
  c.constrained.f_nd_n = ctl.number("f_nd_n", c.constrained.f_nd_n);
  if (ctl.has("f_nd_ramp_s")) c.f_nd_ramp_s = ctl.non_negative("f_nd_ramp_s", 0.0);  // unset: the strategy's
  c.constrained.Gamma_f = ctl.number("gamma_f", c.constrained.Gamma_f);
  c.constrained.xi_hat_0 = ctl.number("xi_hat0", c.constrained.xi_hat_0);  // default: process.xi (read_known_xi)
  c.constrained.adapt_xi = ctl.boolean("adapt_xi", c.constrained.adapt_xi);
  c.torque_limit_nm = ctl.vector<2>("torque_limit_nm", c.torque_limit_nm);
}

// The grinding coefficient ξ the controller knows, as the paper's did (a
// constant, Sec. 5.2 and 6): the scenario's process.xi, the default of
// controller.xi_hat0 (0 without a grinding process). A grinding process
// without process.xi (the plant's default then) and without xi_hat0 is
// refused, so the two cannot disagree silently.
void read_known_xi(const toml::table& root, const std::string& source, const Section& ctl,
                   hil::control::ControllerConfig& c) {
  Section process(root, "process", source, false);
  if (process.has("xi")) {
    c.constrained.xi_hat_0 = process.number("xi", c.constrained.xi_hat_0);
  } else if (process.text("model", "", {}) == "grinding" && !ctl.has("xi_hat0")) {
    process.fail("xi", "give the grinding coefficient: the controller takes it as its constant xi_hat "
                       "(or set controller.xi_hat0)");
  }
}

void read_supervisor(const Section& ctl, hil::control::ControllerConfig& c) {
  auto& s = c.supervisor;
  const bool transition = s.strategy == hil::control::SwitchingStrategy::kTransitionControl;
  s.strategy = ctl.text("law", transition ? "transition" : "direct", {"transition", "direct"}) == "transition"
                   ? hil::control::SwitchingStrategy::kTransitionControl
                   : hil::control::SwitchingStrategy::kDirectSwitch;
  s.impact_force_threshold_n = ctl.number("impact_force_threshold_n", s.impact_force_threshold_n);
  s.normal_speed_threshold_m_s = ctl.number("normal_speed_threshold_m_s", s.normal_speed_threshold_m_s);
  s.dwell_s = ctl.number("dwell_s", s.dwell_s);
  s.contact_force_n = ctl.non_negative("contact_force_n", s.contact_force_n);
  s.normal_velocity_filter_s = ctl.number("normal_velocity_filter_s", s.normal_velocity_filter_s);
  s.max_transition_s = ctl.number("max_transition_s", s.max_transition_s);
  c.transition_approach_speed_m_s = ctl.non_negative("transition_approach_speed_m_s", c.transition_approach_speed_m_s);
  // Pagilla & Yu's tangent t_P points against the feed (Sec. 5.2: with
  // ξ = 1.5 the grinding force opposes the motion); docs/control.md.
  c.tangent_sign = ctl.number("tangent_sign", c.tangent_sign);
  if (c.tangent_sign != 1.0 && c.tangent_sign != -1.0) ctl.fail("tangent_sign", "must be 1 or -1");
}

}  // namespace

hil::control::PagillaLawConfig read_pagilla_law_config(const toml::table& root, const std::string& source,
                                                       const ConfigSection& ctl) {
  hil::control::PagillaLawConfig p;
  read_control_model(root, source, p);
  read_trajectory(root, source, p.controller);
  read_supervisor(ctl, p.controller);
  read_known_xi(root, source, ctl, p.controller);
  read_gains(ctl, p.controller);
  return p;
}

}  // namespace hil::controller
