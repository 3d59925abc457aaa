#include "plant/warm_up.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "plant/cell.hpp"
#include "plant/plant_error.hpp"
#include "plant/robot_catalog.hpp"

namespace hil::plant {

WarmUpReport warm_up(const PlantConfig& config, int periods) {
  const auto t0 = std::chrono::steady_clock::now();
  WarmUpReport report;
  const double T = config.sim.period_s;
  {
    Cell free_cell(config);  // the task's start, at rest, zero torque
    for (int i = 0; i < periods; ++i, ++report.periods) free_cell.advance_period(T);
  }
  // The tool 20 µm into the true surface from where it starts, at zero
  // torque: it is pushed off, so the contact law, its fine steps and the
  // process model run. Penetration x = r − (p − s0)·n with n the outward
  // normal (docs/plant.md), so the tool centre goes to
  // p = p0 + (r − 20 µm − (p0 − s0)·n) n.
  const auto kin = make_kinematics(config.robot);
  const auto n = config.workpiece.unit_normal(), s0_m = config.workpiece.true_surface_point_m();
  const Eigen::Vector3d n_W(n[0], n[1], 0.0);  // as Cell's n_W_
  const Eigen::Vector3d s0(s0_m[0], s0_m[1], 0.0);
  const Eigen::Vector3d p0 = kin->tool_position_W(config.robot.q0_rad);
  const Eigen::Vector3d p_touch = p0 + (config.tool.radius_m - 20e-6 - (p0 - s0).dot(n_W)) * n_W;
  PlantConfig touching = config;
  bool reachable = true;
  try {
    touching.robot.q0_rad = kin->joints_for_tool(p_touch, config.robot.q0_rad);
  } catch (const PlantConfigError&) {
    reachable = false;  // the surface is out of reach from this start: free motion was warmed
  }
  if (reachable) {
    touching.robot.qd0_rad_s.assign(touching.robot.q0_rad.size(), 0.0);
    Cell contact_cell(touching);
    // τ = Jᵀ f presses the tool on with f = 20 N along −n, so the contact
    // lasts through the periods.
    const double press_n = 20.0;
    const Eigen::VectorXd tau = kin->tool_jacobian_W(touching.robot.q0_rad).transpose() * (-press_n * n_W);
    contact_cell.set_torque_commands(std::span<const double>(tau.data(), static_cast<std::size_t>(tau.size())));
    for (int i = 0; i < periods; ++i, ++report.periods) {
      contact_cell.advance_period(T);
      report.max_contact_force_n = std::max(report.max_contact_force_n, contact_cell.normal_contact_force_n());
    }
    report.contact = true;
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace hil::plant
