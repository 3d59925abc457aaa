// Helpers shared by the Cell tests: a quiet cell with the tool placed near
// the true surface, and a joint torque that pushes the tool along −n.
#pragma once

#include <array>

#include <Eigen/Dense>

#include "plant/cell.hpp"
#include "plant/plant_config.hpp"

namespace hil::plant::testing {

/// No joint friction, no sensor noise/offset; the tool centre at (x, y_true −
/// r − gap) with elbow q2 > 0, moving with normal speed v_in (into the surface).
inline PlantConfig quiet_config(double x_m, double gap_m, double v_in_m_s = 0.0) {
  PlantConfig c;
  c.arm.coulomb_friction_nm = {0.0, 0.0};
  c.arm.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  c.devices.sensor.noise_n = 0.0;
  c.devices.sensor.noise_nm = 0.0;
  const double y = c.workpiece.true_surface_y_m() - c.tool.radius_m - gap_m;
  c.q0_rad = pagilla_inverse_kinematics(x_m, y, true, c.arm);
  const double q1 = c.q0_rad[0], q2 = c.q0_rad[1];
  Eigen::Matrix2d J;
  J << -0.5 * std::sin(q1) - 0.4 * std::sin(q1 + q2), -0.4 * std::sin(q1 + q2),
      0.5 * std::cos(q1) + 0.4 * std::cos(q1 + q2), 0.4 * std::cos(q1 + q2);
  const Eigen::Vector2d qd = J.inverse() * Eigen::Vector2d(0.0, v_in_m_s);
  c.qd0_rad_s = {qd(0), qd(1)};
  return c;
}

/// τ = Jᵀ f for a tool force f = (fx, fy) at the current state.
inline std::array<double, 2> torque_for_tool_force(const Cell& cell, double fx, double fy) {
  const auto q = cell.robot().joint_positions();
  const double q1 = q[0], q2 = q[1];
  Eigen::Matrix2d J;
  J << -0.5 * std::sin(q1) - 0.4 * std::sin(q1 + q2), -0.4 * std::sin(q1 + q2),
      0.5 * std::cos(q1) + 0.4 * std::cos(q1 + q2), 0.4 * std::cos(q1 + q2);
  const Eigen::Vector2d tau = J.transpose() * Eigen::Vector2d(fx, fy);
  return {tau(0), tau(1)};
}

}  // namespace hil::plant::testing
