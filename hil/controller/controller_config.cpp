#include "hil/controller/controller_config.hpp"

#include <set>
#include <stdexcept>

#include <toml++/toml.h>

#include "drivers/config/toml_file.hpp"
#include "drivers/config/toml_section.hpp"

namespace hil::controller {
namespace {

// Strict TOML sections (drivers/config/toml_section.hpp): a key no one reads in a
// strict section is an error naming it, with the nearest known key.
using Section = hil::config::TomlSection<std::runtime_error>;

hil::control::Matrix2 diag(const hil::control::Vector2& v) { return v.asDiagonal(); }

}  // namespace

ControllerProgramConfig load_controller_config(const std::string& path) {
  const toml::table root = hil::config::load_toml<std::runtime_error>(path);
  ControllerProgramConfig cfg;
  auto& c = cfg.control;
  using hil::control::Vector2;
  using hil::control::Vector3;

  Section robot(root, "robot", path, false);
  c.geometry.l1_m = robot.number("link1_length_m", c.geometry.l1_m);
  c.geometry.l2_m = robot.number("link2_length_m", c.geometry.l2_m);

  // The controlled point x(q) is the tool centre (TCP at the end of link 2);
  // a probe tip or cutter of radius r touches the nominal surface y_s when
  // the centre is at y_s − r, so that is the surface the centre follows.
  Section tool(root, "tool", path, false);
  const double tool_radius_m = tool.number("radius_m", 0.005);
  if (!(tool_radius_m >= 0.0)) tool.fail("radius_m", "must be >= 0");
  Section workpiece(root, "workpiece", path, false);
  c.trajectory.surface_y_m = workpiece.number("surface_y_m", 0.55) - tool_radius_m;

  Section traj(root, "trajectory", path, true);
  auto& t = c.trajectory;
  t.home_C_m = traj.vector<2>("home_m", t.home_C_m);
  t.start_A_x_m = traj.number("start_x_m", t.start_A_x_m);
  t.standoff_D_m = traj.number("standoff_m", t.standoff_D_m);
  t.feed_speed_m_s = traj.number("feed_speed_m_s", t.feed_speed_m_s);
  t.t_CD_s = traj.number("t_cd_s", t.t_CD_s);
  t.t_DA_s = traj.number("t_da_s", t.t_DA_s);
  t.t_AB_s = traj.number("t_ab_s", t.t_AB_s);
  t.t_BC_s = traj.number("t_bc_s", t.t_BC_s);
  t.elbow = traj.text("elbow", "positive", {"positive", "negative"}) == "positive"
                ? hil::control::Elbow::kPositive
                : hil::control::Elbow::kNegative;
  traj.finish();

  Section ctl(root, "controller", path, true);
  const std::string law = ctl.text("law", "transition", {"transition", "direct"});
  c.supervisor.strategy = law == "transition" ? hil::control::SwitchingStrategy::kTransitionControl
                                              : hil::control::SwitchingStrategy::kDirectSwitch;
  const Vector2 F_v = ctl.vector<2>("f_v_nms_per_rad", Vector2(10, 10));
  const Vector2 Lambda_p = ctl.vector<2>("lambda_p_per_s", Vector2(20, 15));
  c.free_motion.F_v = c.transition.F_v = c.constrained.F_v = diag(F_v);
  c.free_motion.Lambda_p = c.constrained.Lambda_p = diag(Lambda_p);
  c.free_motion.Gamma = ctl.vector<3>("gamma", Vector3(2.0, 0.2, 0.2)).asDiagonal();
  c.free_motion.beta_0 = ctl.vector<3>("p_hat0_kgm2", c.free_motion.beta_0);
  c.free_motion.adapt = ctl.boolean("adapt_parameters", true);
  c.transition.lambda_in = ctl.number("lambda_in_nm", c.transition.lambda_in);
  c.transition.lambda_p = ctl.number("lambda_p_transition_per_s", c.transition.lambda_p);
  c.transition.sgn_boundary_rad_s = ctl.number("sgn_boundary_rad_s", c.transition.sgn_boundary_rad_s);
  c.constrained.beta_f = ctl.number("beta_f", c.constrained.beta_f);
  c.constrained.f_nd_n = ctl.number("f_nd_n", c.constrained.f_nd_n);
  c.f_nd_ramp_s = ctl.number("f_nd_ramp_s", c.f_nd_ramp_s);
  c.constrained.Gamma_f = ctl.number("gamma_f", c.constrained.Gamma_f);
  c.constrained.xi_hat_0 = ctl.number("xi_hat0", c.constrained.xi_hat_0);
  c.constrained.adapt_xi = ctl.boolean("adapt_xi", true);
  c.supervisor.impact_force_threshold_n =
      ctl.number("impact_force_threshold_n", c.supervisor.impact_force_threshold_n);
  c.supervisor.normal_speed_threshold_m_s =
      ctl.number("normal_speed_threshold_m_s", c.supervisor.normal_speed_threshold_m_s);
  c.supervisor.dwell_s = ctl.number("dwell_s", c.supervisor.dwell_s);
  c.supervisor.contact_force_n = ctl.non_negative("contact_force_n", c.supervisor.contact_force_n);
  c.transition_approach_speed_m_s =
      ctl.non_negative("transition_approach_speed_m_s", c.transition_approach_speed_m_s);
  c.supervisor.normal_velocity_filter_s =
      ctl.number("normal_velocity_filter_s", c.supervisor.normal_velocity_filter_s);
  c.supervisor.max_transition_s = ctl.number("max_transition_s", c.supervisor.max_transition_s);
  c.torque_limit_nm = ctl.vector<2>("torque_limit_nm", c.torque_limit_nm);
  c.tangent_sign = ctl.number("tangent_sign", c.tangent_sign);
  if (c.tangent_sign != 1.0 && c.tangent_sign != -1.0) ctl.fail("tangent_sign", "must be 1 or -1");
  cfg.devices.tare_samples = static_cast<int>(ctl.integer("tare_samples", cfg.devices.tare_samples, 0, 10000));
  ctl.finish();

  Section pacing(root, "pacing", path, true);
  cfg.pacing.realtime = pacing.text("mode", "lockstep", {"lockstep", "realtime"}) == "realtime";
  cfg.pacing.period_s = pacing.positive("period_s", cfg.pacing.period_s);
  cfg.pacing.deadline_fraction = pacing.number("deadline_fraction", cfg.pacing.deadline_fraction);
  if (!(cfg.pacing.deadline_fraction > 0.0 && cfg.pacing.deadline_fraction <= 1.0))
    pacing.fail("deadline_fraction", "must be in (0, 1]");
  cfg.pacing.lockstep_timeout_s = pacing.positive("lockstep_timeout_s", cfg.pacing.lockstep_timeout_s);
  cfg.pacing.extra_time_s = pacing.number("extra_time_s", cfg.pacing.extra_time_s);
  cfg.pacing.enable_step_timeout_s =
      pacing.positive("enable_step_timeout_s", cfg.pacing.realtime ? 0.4 : 2.0);
  cfg.pacing.max_late_cycles = static_cast<int>(pacing.integer("max_late_cycles", 2, 0, 100));
  cfg.pacing.drive_sync_timeout_periods =
      static_cast<int>(pacing.integer("drive_sync_timeout_periods", 0, 0, 255));
  cfg.pacing.lockstep_start_sync =
      static_cast<int>(pacing.integer("lockstep_start_sync", cfg.pacing.lockstep_start_sync, 1, 100000));
  pacing.finish();

  Section dev(root, "devices", path, false);
  cfg.devices.drive_node_ids[0] = static_cast<std::uint8_t>(dev.integer("drive1_node_id", 1, 1, 127));
  cfg.devices.drive_node_ids[1] = static_cast<std::uint8_t>(dev.integer("drive2_node_id", 2, 1, 127));
  if (cfg.devices.drive_node_ids[0] == cfg.devices.drive_node_ids[1])
    dev.fail("drive2_node_id", "must differ from drive1_node_id");
  cfg.devices.master_node_id = static_cast<std::uint8_t>(dev.integer("master_node_id", 0x7F, 1, 127));
  cfg.devices.sensor_base = static_cast<std::uint8_t>(dev.integer("sensor_base", 0x01, 0, 0x7F));
  cfg.devices.sensor_streaming = dev.boolean("sensor_streaming", false);
  cfg.devices.sensor_mount_angle_rad = dev.number("sensor_mount_angle_rad", 0.0);
  cfg.devices.master_heartbeat_ms = static_cast<std::uint16_t>(dev.integer("master_heartbeat_ms", 20, 1, 65535));
  cfg.devices.drive_heartbeat_ms = static_cast<std::uint16_t>(dev.integer("drive_heartbeat_ms", 50, 0, 65535));
  cfg.devices.heartbeat_consumer_ms =
      static_cast<std::uint16_t>(dev.integer("heartbeat_consumer_ms", cfg.devices.heartbeat_consumer_ms, 0, 65535));
  cfg.devices.drive_heartbeat_timeout_ms = static_cast<std::uint16_t>(
      dev.integer("drive_heartbeat_timeout_ms", cfg.pacing.realtime ? 150 : 1000, 0, 65535));

  try {
    c.validate();
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return cfg;
}

}  // namespace hil::controller
