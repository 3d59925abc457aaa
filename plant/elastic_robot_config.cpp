#include "plant/elastic_robot_config.hpp"

#include <array>
#include <cmath>

#include "plant/elastic_arm.hpp"

namespace hil::plant {

namespace {
using config::toml_detail::fmt;

// The start pose by default: the tool tip at the start of the controller's
// free-space path (docs/elastic.md), elbow q12 > 0.
constexpr std::array<double, 2> kStartTool_m{0.25, 0.20};
constexpr bool kElbowPositive = true;

std::array<double, 2> pair(const config::TomlSection<PlantConfigError>& s, const std::string& key,
                           const std::array<double, 2>& def, bool allow_zero) {
  const auto v = s.fixed<2>(key, def);
  for (double x : v)
    if (!(std::isfinite(x) && (allow_zero ? x >= 0.0 : x > 0.0)))
      s.fail(key, std::string("must be finite and ") + (allow_zero ? ">= 0" : "> 0") + " (got " + fmt(x) + ")");
  return v;
}

void set_start(RobotConfig& c, const Eigen::Vector2d& q1, const Eigen::Vector2d& q1d) {
  const Eigen::Vector2d theta = ElasticKinematics(c.elastic).motor_angles_for_links(q1);
  c.q0_rad = {theta(0), theta(1)};
  c.qd0_rad_s = {c.elastic.reduction * q1d(0), c.elastic.reduction * q1d(1)};
}

}  // namespace

RobotConfig elastic2link_default_config() {
  RobotConfig c;
  c.model = "elastic2link";
  const auto q = elastic_inverse_kinematics(kStartTool_m[0], kStartTool_m[1], kElbowPositive, c.elastic);
  set_start(c, {q[0], q[1]}, Eigen::Vector2d::Zero());
  return c;
}

const std::set<std::string>& elastic2link_robot_keys() {
  static const std::set<std::string> keys{"stiffness_nm_per_rad", "spring_damping_nm_s_per_rad", "gravity_m_s2",
                                          "viscous_friction_nm_s_per_rad", "coulomb_friction_nm", "brake_torque_nm",
                                          "q0_link_rad", "qd0_link_rad_s", "start_tool_m", "elbow"};
  return keys;
}

RobotConfig read_elastic2link_robot(const config::TomlSection<PlantConfigError>& s) {
  RobotConfig c = elastic2link_default_config();
  auto& arm = c.elastic;
  arm.stiffness_nm_per_rad = pair(s, "stiffness_nm_per_rad", arm.stiffness_nm_per_rad, false);
  arm.spring_damping_nm_s_per_rad = pair(s, "spring_damping_nm_s_per_rad", arm.spring_damping_nm_s_per_rad, true);
  arm.gravity_m_s2 = s.non_negative("gravity_m_s2", arm.gravity_m_s2);
  if (arm.gravity_m_s2 > 100.0) s.fail("gravity_m_s2", fmt(arm.gravity_m_s2) + " m/s² is implausible (the unit is m/s²)");
  arm.viscous_friction_nm_s_per_rad = pair(s, "viscous_friction_nm_s_per_rad", arm.viscous_friction_nm_s_per_rad, true);
  arm.coulomb_friction_nm = pair(s, "coulomb_friction_nm", arm.coulomb_friction_nm, true);
  arm.brake_torque_nm = s.non_negative("brake_torque_nm", arm.brake_torque_nm);
  const bool elbow_positive =
      s.text("elbow", kElbowPositive ? "positive" : "negative", {"positive", "negative"}) == "positive";
  if (s.has("q0_link_rad") && s.has("start_tool_m"))
    s.fail("start_tool_m", "give either q0_link_rad or start_tool_m, not both");
  std::array<double, 2> q1 = elastic_inverse_kinematics(kStartTool_m[0], kStartTool_m[1], kElbowPositive, arm);
  if (s.has("q0_link_rad")) {
    q1 = s.fixed<2>("q0_link_rad", q1);
  } else if (s.has("start_tool_m") || elbow_positive != kElbowPositive) {
    const auto p = s.fixed<2>("start_tool_m", kStartTool_m);
    q1 = elastic_inverse_kinematics(p[0], p[1], elbow_positive, arm);
  }
  const auto q1d = s.fixed<2>("qd0_link_rad_s", {0.0, 0.0});
  if (!(std::isfinite(q1[0]) && std::isfinite(q1[1]))) s.fail("q0_link_rad", "must be finite");
  if (!(std::isfinite(q1d[0]) && std::isfinite(q1d[1]))) s.fail("qd0_link_rad_s", "must be finite");
  set_start(c, {q1[0], q1[1]}, {q1d[0], q1d[1]});
  try {
    arm.validate();
  } catch (const PlantError& e) {
    s.fail("model", e.what());
  }
  return c;
}

}  // namespace hil::plant
