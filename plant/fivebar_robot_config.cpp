#include "plant/fivebar_robot_config.hpp"

#include <array>

namespace hil::plant {

namespace {
// The start pose by default: E at the start of the paper's experiment path
// (0.28, 0.22) → (0.28, 0.26) m, link 1 up and link 2 back (sin(q2 − q1) > 0).
constexpr std::array<double, 2> kStartTool_m{0.28, 0.22};
constexpr bool kAssemblyPositive = true;

void read_balancer(const config::TomlSection<PlantConfigError>& s, SpringBalancerParams& b) {
  b.lift_force_n = s.non_negative("lift_force_n", b.lift_force_n);
  b.spring_rate_n_per_m = s.non_negative("balancer_spring_rate_n_per_m", b.spring_rate_n_per_m);
  b.nominal_stroke_m = s.non_negative("balancer_nominal_stroke_m", b.nominal_stroke_m);
  b.max_stroke_m = s.positive("balancer_max_stroke_m", b.max_stroke_m);
  if (b.nominal_stroke_m > b.max_stroke_m)
    s.fail("balancer_nominal_stroke_m", config::toml_detail::fmt(b.nominal_stroke_m) +
                                            " m is beyond balancer_max_stroke_m (" +
                                            config::toml_detail::fmt(b.max_stroke_m) + " m)");
  b.rail_height_m = s.number("rail_height_m", b.rail_height_m);
  b.trolley_mass_kg = s.positive("trolley_mass_kg", b.trolley_mass_kg);
  b.trolley_rolling_friction = s.non_negative("trolley_rolling_friction", b.trolley_rolling_friction);
  b.trolley_damping_n_s_per_m = s.non_negative("trolley_damping_n_s_per_m", b.trolley_damping_n_s_per_m);
}

std::array<double, 2> non_negative_pair(const config::TomlSection<PlantConfigError>& s, const std::string& key,
                                        const std::array<double, 2>& def) {
  const auto v = s.fixed<2>(key, def);
  for (double x : v)
    if (x < 0.0) s.fail(key, "must be >= 0 (got " + config::toml_detail::fmt(x) + ")");
  return v;
}

}  // namespace

RobotConfig fivebar_default_config() {
  RobotConfig c;
  c.model = "fivebar";
  const auto q = fivebar_inverse_kinematics(kStartTool_m[0], kStartTool_m[1], kAssemblyPositive, c.fivebar);
  c.q0_rad = {q[0], q[1]};
  c.qd0_rad_s = {0.0, 0.0};
  return c;
}

const std::set<std::string>& fivebar_robot_keys() {
  static const std::set<std::string> keys{
      "end_mass_kg", "viscous_friction_nm_s_per_rad", "coulomb_friction_nm", "rotor_inertia_kgm2", "lift_force_n",
      "balancer_spring_rate_n_per_m", "balancer_nominal_stroke_m", "balancer_max_stroke_m", "rail_height_m",
      "trolley_mass_kg", "trolley_rolling_friction", "trolley_damping_n_s_per_m", "q0_rad", "qd0_rad_s",
      "start_tool_m", "assembly"};
  return keys;
}

RobotConfig read_fivebar_robot(const config::TomlSection<PlantConfigError>& s) {
  RobotConfig c = fivebar_default_config();
  auto& arm = c.fivebar;
  arm.end_mass_kg = s.non_negative("end_mass_kg", arm.end_mass_kg);
  arm.viscous_friction_nm_s_per_rad =
      non_negative_pair(s, "viscous_friction_nm_s_per_rad", arm.viscous_friction_nm_s_per_rad);
  arm.coulomb_friction_nm = non_negative_pair(s, "coulomb_friction_nm", arm.coulomb_friction_nm);
  arm.rotor_inertia_kgm2 = non_negative_pair(s, "rotor_inertia_kgm2", arm.rotor_inertia_kgm2);
  read_balancer(s, arm.balancer);
  const bool positive =
      s.text("assembly", kAssemblyPositive ? "positive" : "negative", {"positive", "negative"}) == "positive";
  if (s.has("q0_rad") && s.has("start_tool_m")) s.fail("start_tool_m", "give either q0_rad or start_tool_m, not both");
  std::array<double, 2> q0{c.q0_rad[0], c.q0_rad[1]};
  if (s.has("q0_rad")) {
    q0 = s.fixed<2>("q0_rad", q0);
  } else if (s.has("start_tool_m") || positive != kAssemblyPositive) {
    const auto p = s.fixed<2>("start_tool_m", kStartTool_m);
    q0 = fivebar_inverse_kinematics(p[0], p[1], positive, arm);
  }
  c.q0_rad = {q0[0], q0[1]};
  const auto qd0 = s.fixed<2>("qd0_rad_s", {0.0, 0.0});
  c.qd0_rad_s = {qd0[0], qd0[1]};
  return c;
}

}  // namespace hil::plant
