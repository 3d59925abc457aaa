#include "plant/plant_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "plant/plant_error.hpp"
#include "drivers/config/toml_file.hpp"
#include "drivers/config/toml_section.hpp"

namespace hil::plant {
namespace {

using Section = hil::config::TomlSection<PlantConfigError>;
using hil::config::toml_detail::fmt;

}  // namespace

std::array<double, 2> pagilla_inverse_kinematics(double x, double y, bool elbow_positive, const PagillaArmParams& arm) {
  const double l1 = arm.l1_m, l2 = arm.l2_m;
  const double c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(c2 >= -1.0 && c2 <= 1.0))
    throw PlantConfigError("robot.start_tool_m: (" + fmt(x) + ", " + fmt(y) + ") m is outside the reach " +
                           fmt(std::abs(l1 - l2)) + ".." + fmt(l1 + l2) + " m");
  const double q2 = (elbow_positive ? 1.0 : -1.0) * std::acos(c2);
  const double q1 = std::atan2(y, x) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  return {q1, q2};
}

double WorkpieceConfig::workpiece_stiffness_n_per_m() const noexcept {
  if (stiffness_n_per_m > 0.0) return stiffness_n_per_m;
  return rigidity == Rigidity::kHigh ? kHighRigidityStiffness_n_per_m : kNormalRigidityStiffness_n_per_m;
}

PlantConfig::PlantConfig() { q0_rad = pagilla_inverse_kinematics(0.20, 0.35, true, arm); }

ContactLawParams PlantConfig::contact_law() const {
  ContactLawParams p;
  const double kw = workpiece.workpiece_stiffness_n_per_m();
  const double kt = tool.stiffness_n_per_m;
  p.stiffness_n_per_m = kw * kt / (kw + kt);  // workpiece and tool compliance in series
  p.settled_damping_ratio = workpiece.settled_damping_ratio;
  p.set_recovery_time_s = workpiece.set_recovery_time_s;
  p.theta = sim.contact_theta;
  p.restitution.coefficient = workpiece.restitution;
  p.restitution.threshold_m_s = workpiece.restitution_threshold_m_s;
  return p;
}

void PlantConfig::validate() const {
  arm.validate();
  contact_law().validate();
  process.params.validate();
  for (int j = 0; j < 2; ++j) devices.drives[j].validate(j == 0 ? "devices (drive 1):" : "devices (drive 2):");
  devices.sensor.validate();
  if (workpiece.rigidity == Rigidity::kCustom && !(workpiece.stiffness_n_per_m > 0.0))
    throw PlantConfigError("workpiece.stiffness_n_per_m: rigidity = \"custom\" needs a stiffness > 0");
  if (!(workpiece.x_max_m > workpiece.x_min_m))
    throw PlantConfigError("workpiece.x_max_m: must be > x_min_m (" + fmt(workpiece.x_max_m) + " <= " +
                           fmt(workpiece.x_min_m) + ")");
  const double h = sim.step_s;
  auto multiple = [h](double T) {
    const double n = T / h;
    return n >= 1.0 && std::abs(n - std::round(n)) < 1e-6 * n;
  };
  if (!(h > 0.0 && h <= 0.01)) throw PlantConfigError("plant.step_s: must be in (0, 0.01] s (got " + fmt(h) + ")");
  if (!multiple(sim.period_s))
    throw PlantConfigError("pacing.period_s: " + fmt(sim.period_s) + " s is not a whole number of plant.step_s = " + fmt(h) + " s");
  if (!multiple(sim.truth_period_s))
    throw PlantConfigError("plant.truth_period_s: " + fmt(sim.truth_period_s) + " s is not a whole number of plant.step_s = " + fmt(h) + " s");
  if (!multiple(devices.sensor.sample_period_s))
    throw PlantConfigError("devices.sensor_sample_period_s: " + fmt(devices.sensor.sample_period_s) +
                           " s is not a whole number of plant.step_s = " + fmt(h) + " s");
  if (sim.impact_substeps < 1) throw PlantConfigError("plant.impact_substeps: must be >= 1");
  if (!(tool.radius_m > 0.0)) throw PlantConfigError("tool.radius_m: must be > 0");
  if (!(tool.stiffness_n_per_m > 0.0)) throw PlantConfigError("tool.stiffness_n_per_m: must be > 0");
  if (devices.drive_node_ids[0] == devices.drive_node_ids[1])
    throw PlantConfigError("devices.drive2_node_id: must differ from drive1_node_id");
}

PlantConfig parse_plant_config(const std::string& text, const std::string& source) {
  const toml::table root = hil::config::parse_toml<PlantConfigError>(text, source);
  PlantConfig c;

  {  // [robot] (shared with the controller: link lengths)
    Section s(root, "robot", source,
              {"model", "link1_length_m", "link2_length_m", "q0_rad", "qd0_rad_s", "start_tool_m", "elbow",
               "viscous_friction_nm_s_per_rad", "coulomb_friction_nm"});
    c.robot_model = s.text("model", "pagilla", {"pagilla"});
    const double l1 = s.number("link1_length_m", c.arm.l1_m), l2 = s.number("link2_length_m", c.arm.l2_m);
    if (std::abs(l1 - c.arm.l1_m) > 1e-12)
      s.fail("link1_length_m", fmt(l1) + " m: the Pagilla arm's geometry is fixed by CELL.md (0.5 m) so that p = (3.25, 0.12, 0.20)");
    if (std::abs(l2 - c.arm.l2_m) > 1e-12)
      s.fail("link2_length_m", fmt(l2) + " m: the Pagilla arm's geometry is fixed by CELL.md (0.4 m) so that p = (3.25, 0.12, 0.20)");
    c.arm.viscous_friction_nm_s_per_rad = s.fixed<2>("viscous_friction_nm_s_per_rad", c.arm.viscous_friction_nm_s_per_rad);
    c.arm.coulomb_friction_nm = s.fixed<2>("coulomb_friction_nm", c.arm.coulomb_friction_nm);
    const bool elbow_pos = s.text("elbow", "positive", {"positive", "negative"}) == "positive";
    if (s.has("q0_rad") && s.has("start_tool_m"))
      s.fail("start_tool_m", "give either q0_rad or start_tool_m, not both");
    if (s.has("q0_rad")) {
      c.q0_rad = s.fixed<2>("q0_rad", c.q0_rad);
    } else {
      const auto p = s.fixed<2>("start_tool_m", {0.20, 0.35});
      c.q0_rad = pagilla_inverse_kinematics(p[0], p[1], elbow_pos, c.arm);
    }
    c.qd0_rad_s = s.fixed<2>("qd0_rad_s", c.qd0_rad_s);
  }
  {  // [tool]
    Section s(root, "tool", source, {"kind", "radius_m", "stiffness_n_per_m"});
    c.tool.kind = s.text("kind", "probe", {"probe", "cutter"}) == "probe" ? ToolKind::kProbe : ToolKind::kCutter;
    c.tool.radius_m = s.positive("radius_m", c.tool.radius_m);
    c.tool.stiffness_n_per_m = s.positive("stiffness_n_per_m", c.tool.stiffness_n_per_m);
  }
  {  // [workpiece] (shared: surface_y_m)
    Section s(root, "workpiece", source,
              {"surface_y_m", "zeta_m", "rigidity", "stiffness_n_per_m", "restitution", "restitution_threshold_m_s",
               "settled_damping_ratio", "set_recovery_time_s", "friction_mu", "x_min_m", "x_max_m", "thickness_m"});
    auto& w = c.workpiece;
    w.surface_y_m = s.number("surface_y_m", w.surface_y_m);
    w.zeta_m = s.number("zeta_m", w.zeta_m);
    if (std::abs(w.zeta_m) > 0.1) s.fail("zeta_m", fmt(w.zeta_m) + " m is implausible (|ζ| <= 0.1 m; the unit is metres)");
    const std::string rig = s.text("rigidity", "normal", {"normal", "high", "custom"});
    w.rigidity = rig == "normal" ? Rigidity::kNormal : rig == "high" ? Rigidity::kHigh : Rigidity::kCustom;
    w.stiffness_n_per_m = s.non_negative("stiffness_n_per_m", 0.0);
    w.restitution = s.number("restitution", w.restitution);
    w.restitution_threshold_m_s = s.non_negative("restitution_threshold_m_s", w.restitution_threshold_m_s);
    w.settled_damping_ratio = s.non_negative("settled_damping_ratio", w.settled_damping_ratio);
    w.set_recovery_time_s = s.non_negative("set_recovery_time_s", w.set_recovery_time_s);
    w.friction_mu = s.non_negative("friction_mu", w.friction_mu);
    w.x_min_m = s.number("x_min_m", w.x_min_m);
    w.x_max_m = s.number("x_max_m", w.x_max_m);
    w.thickness_m = s.positive("thickness_m", w.thickness_m);
  }
  {  // [process]
    Section s(root, "process", source,
              {"model", "xi", "movement", "cutting_coefficient_n_s_per_m2", "alpha_rad", "allowance_m",
               "allowance_x_start_m", "allowance_x_end_m", "profile_m", "profile_x0_m", "resolution_m",
               "target_height_m"});
    auto& p = c.process;
    const std::string m = s.text("model", "none", {"none", "grinding", "cutting"});
    p.params.kind = m == "none" ? ProcessKind::kNone : m == "grinding" ? ProcessKind::kGrinding : ProcessKind::kCutting;
    p.params.xi = s.number("xi", p.params.xi);
    p.params.movement = s.text("movement", "concordant", {"concordant", "discordant"}) == "concordant"
                            ? CuttingMovement::kConcordant
                            : CuttingMovement::kDiscordant;
    p.params.cutting_coefficient_n_s_per_m2 = s.non_negative("cutting_coefficient_n_s_per_m2", p.params.cutting_coefficient_n_s_per_m2);
    p.params.alpha_rad = s.number("alpha_rad", p.params.alpha_rad);
    p.allowance_m = s.non_negative("allowance_m", p.allowance_m);
    p.allowance_x_start_m = s.number("allowance_x_start_m", p.allowance_x_start_m);
    p.allowance_x_end_m = s.number("allowance_x_end_m", p.allowance_x_end_m);
    p.profile_m = s.list("profile_m", {});
    p.profile_x0_m = s.number("profile_x0_m", p.profile_x0_m);
    p.resolution_m = s.positive("resolution_m", p.resolution_m);
    p.target_height_m = s.non_negative("target_height_m", p.target_height_m);
    if (!p.profile_m.empty() && s.has("allowance_m"))
      s.fail("allowance_m", "give either allowance_m (uniform) or profile_m (explicit), not both");
    if (p.allowance_x_end_m < p.allowance_x_start_m)
      s.fail("allowance_x_end_m", "must be >= allowance_x_start_m");
  }
  {  // [devices] (shared with the controller: node IDs, heartbeats, sensor mount)
    Section s(root, "devices", source,
              {"torque_limit_nm", "torque_time_constant_s", "counts_per_rev", "velocity_filter_time_constant_s",
               "sensor_sample_period_s", "sensor_cutoff_hz", "sensor_noise_n", "sensor_noise_nm", "sensor_offset_n",
               "sensor_offset_nm", "sensor_range_n", "sensor_range_nm", "sensor_seed", "sensor_mount_angle_rad",
               "drive1_node_id", "drive2_node_id", "master_node_id", "sensor_base", "sensor_streaming",
               "master_heartbeat_ms", "drive_heartbeat_ms", "heartbeat_consumer_ms", "drive_heartbeat_timeout_ms", "rated_torque_nm"});
    auto& d = c.devices;
    const auto lim = s.fixed<2>("torque_limit_nm", {245.0, 40.0});
    const double Tt = s.non_negative("torque_time_constant_s", 0.001);
    const double cpr = s.positive("counts_per_rev", 156400.0);
    const double Tv = s.non_negative("velocity_filter_time_constant_s", 0.0);
    for (int j = 0; j < 2; ++j) d.drives[j] = DriveParams{lim[j], Tt, cpr, Tv};
    auto& f = d.sensor;
    f.sample_period_s = s.positive("sensor_sample_period_s", f.sample_period_s);
    f.cutoff_hz = s.non_negative("sensor_cutoff_hz", f.cutoff_hz);
    f.noise_n = s.non_negative("sensor_noise_n", f.noise_n);
    f.noise_nm = s.non_negative("sensor_noise_nm", f.noise_nm);
    f.offset_n = s.fixed<3>("sensor_offset_n", f.offset_n);
    f.offset_nm = s.fixed<3>("sensor_offset_nm", f.offset_nm);
    f.range_n = s.positive("sensor_range_n", f.range_n);
    f.range_nm = s.positive("sensor_range_nm", f.range_nm);
    f.seed = static_cast<std::uint64_t>(s.integer("sensor_seed", 1, 0, INT64_MAX));
    d.sensor_mount_angle_rad = s.number("sensor_mount_angle_rad", 0.0);
    d.drive_node_ids[0] = static_cast<std::uint8_t>(s.integer("drive1_node_id", 1, 1, 127));
    d.drive_node_ids[1] = static_cast<std::uint8_t>(s.integer("drive2_node_id", 2, 1, 127));
    d.master_node_id = static_cast<std::uint8_t>(s.integer("master_node_id", 0x7F, 1, 127));
    d.sensor_base = static_cast<std::uint8_t>(s.integer("sensor_base", 0x01, 0, 0x7F));
    d.sensor_streaming = s.boolean("sensor_streaming", false);
    d.master_heartbeat_ms = static_cast<std::uint16_t>(s.integer("master_heartbeat_ms", 20, 1, 65535));
    d.drive_heartbeat_ms = static_cast<std::uint16_t>(s.integer("drive_heartbeat_ms", 50, 0, 65535));
    d.heartbeat_consumer_ms = static_cast<std::uint16_t>(s.integer("heartbeat_consumer_ms", 500, 0, 65535));
    const auto rated = s.fixed<2>("rated_torque_nm", {245.0, 40.0});
    if (!(rated[0] > 0 && rated[1] > 0)) s.fail("rated_torque_nm", "must be > 0");
    d.rated_torque_nm_base = rated[0];
    d.rated_torque_nm_elbow = rated[1];
  }
  {  // [plant]
    Section s(root, "plant", source,
              {"step_s", "impact_substeps", "contact_theta", "truth_period_s", "sensor_request_wait_s"});
    c.sim.step_s = s.positive("step_s", c.sim.step_s);
    c.sim.impact_substeps = static_cast<int>(s.integer("impact_substeps", c.sim.impact_substeps, 1, 1000));
    c.sim.contact_theta = s.number("contact_theta", c.sim.contact_theta);
    c.sim.truth_period_s = s.positive("truth_period_s", c.sim.truth_period_s);
    c.sim.sensor_request_wait_s = s.number("sensor_request_wait_s", c.sim.sensor_request_wait_s);
    if (!(c.sim.sensor_request_wait_s >= 0.0 && c.sim.sensor_request_wait_s <= 1.0))
      s.fail("sensor_request_wait_s", "must be in [0, 1] s");
  }
  if (const toml::node* pacing = root.get("pacing")) {  // only the period; the controller owns [pacing]
    if (const toml::table* t = pacing->as_table()) {
      if (const toml::node* n = t->get("period_s")) {
        if (!(n->is_floating_point() || n->is_integer()))
          throw PlantConfigError(source + ": pacing.period_s: expected a number");
        c.sim.period_s = n->value<double>().value();
        if (!(c.sim.period_s > 0.0)) throw PlantConfigError(source + ": pacing.period_s: must be > 0");
      }
    }
  }
  try {
    c.validate();
  } catch (const PlantConfigError& e) {
    throw PlantConfigError(source + ": " + e.what());
  }
  return c;
}

PlantConfig load_plant_config(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw PlantConfigError("cannot read the configuration file " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_plant_config(ss.str(), path);
}

}  // namespace hil::plant
