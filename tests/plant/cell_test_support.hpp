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
  c.robot.pagilla.coulomb_friction_nm = {0.0, 0.0};
  c.robot.pagilla.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  c.devices.sensor.noise_n = 0.0;
  c.devices.sensor.noise_nm = 0.0;
  const double y = c.workpiece.true_surface_y_m() - c.tool.radius_m - gap_m;
  const auto q0 = pagilla_inverse_kinematics(x_m, y, true, c.robot.pagilla);
  c.robot.q0_rad = {q0[0], q0[1]};
  const double q1 = q0[0], q2 = q0[1];
  Eigen::Matrix2d J;
  J << -0.5 * std::sin(q1) - 0.4 * std::sin(q1 + q2), -0.4 * std::sin(q1 + q2),
      0.5 * std::cos(q1) + 0.4 * std::cos(q1 + q2), 0.4 * std::cos(q1 + q2);
  const Eigen::Vector2d qd = J.inverse() * Eigen::Vector2d(0.0, v_in_m_s);
  c.robot.qd0_rad_s = {qd(0), qd(1)};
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

/// A stand-in controller for one period: presses with f_press [N] along −n
/// and tracks the feed speed v_feed [m/s] along +x with a velocity loop,
/// cancelling the process force; some joint damping.
inline void feed_period(Cell& cell, double f_press, double v_feed) {
  const double vx = cell.robot().tool_state().v_WT_W.x();
  const double ft = 400.0 * (v_feed - vx) - cell.process_force_W().x();
  auto tau = torque_for_tool_force(cell, ft, f_press);
  const auto qd = cell.robot().joint_velocities();
  tau[0] -= 1.0 * qd[0];
  tau[1] -= 0.5 * qd[1];
  cell.set_torque_commands(tau);
  cell.advance_period();
}

}  // namespace hil::plant::testing
