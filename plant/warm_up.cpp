#include "plant/warm_up.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "plant/cell.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {

WarmUpReport warm_up(const PlantConfig& config, int periods) {
  const auto t0 = std::chrono::steady_clock::now();
  WarmUpReport report;
  const double T = config.sim.period_s;
  {
    Cell free_cell(config);  // the task's start, at rest, zero torque
    for (int i = 0; i < periods; ++i, ++report.periods) free_cell.advance_period(T);
  }
  // The tool 20 µm into the true surface above where it starts (the
  // workpiece's outward normal is −y), at zero torque: it is pushed off, so
  // the contact law, its fine steps and the process model run.
  const auto& a = config.arm;
  const double x_m = a.l1_m * std::cos(config.q0_rad[0]) + a.l2_m * std::cos(config.q0_rad[0] + config.q0_rad[1]);
  const double y_m = config.workpiece.true_surface_y_m() - config.tool.radius_m + 20e-6;
  PlantConfig touching = config;
  bool reachable = true;
  try {
    touching.q0_rad = pagilla_inverse_kinematics(x_m, y_m, config.q0_rad[1] >= 0.0, a);
  } catch (const PlantConfigError&) {
    reachable = false;  // the surface is out of reach from this start: free motion was warmed
  }
  if (reachable) {
    touching.qd0_rad_s = {0.0, 0.0};
    Cell contact_cell(touching);
    // τ = Jᵀ f presses the tool on with f = 20 N along −n (+y), so the
    // contact lasts through the periods.
    const double q1 = touching.q0_rad[0], q12 = touching.q0_rad[0] + touching.q0_rad[1];
    const double press_n = 20.0;
    const std::array<double, 2> tau_nm{press_n * (a.l1_m * std::cos(q1) + a.l2_m * std::cos(q12)),
                                       press_n * a.l2_m * std::cos(q12)};
    contact_cell.set_torque_commands(tau_nm);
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
